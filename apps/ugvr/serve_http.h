#pragma once
// The HTTP side of `ugvr serve` (docs/viewer.md, "API"): the viewer page's files, GET /api/info and
// POST /api/render, with the safety rules: bodies capped (413), only JSON posted (a cross-site form cannot), no
// CORS headers, unknown paths 404, and, when listening on the loopback address only, requests for another host
// name refused (403: a DNS-rebinding page cannot reach the server through its own name).
#include <httplib.h>

#include "serve_gate.h"
#include "serve_session.h"

namespace ugvr::cli {

void addServeRoutes(httplib::Server& server, ServeSession& session, RenderGate& gate, bool loopbackOnly);

// Whether `host` (--host) is a loopback address or name: 127.x.x.x, ::1, localhost.
bool isLoopbackHost(const std::string& host);

} // namespace ugvr::cli
