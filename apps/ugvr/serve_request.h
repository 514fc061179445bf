#pragma once
// What a POST /api/render of `ugvr serve` asks for: the scene in its body (scene-file JSON, docs/scene-format.md)
// and, from its query or headers, the image format and the client it comes from. A request never names a file:
// the keys that would make the server read one (a preset file as colormap, a surface file as surfaces.source)
// are refused, as is anything the scene file format refuses, with the same messages.
#include <string>

#include "serve_session.h"
#include "ugvr/scene.h"

namespace ugvr::cli {

// The scene of a request body; InputError (answered 400) for what `ugvr render --scene` would refuse, and for files.
Scene parseRequestScene(const std::string& body);

// The starting scene (--scene FILE may name files) made fit to be posted back: a preset file's colours kept as
// colour points, a surface file replaced by the walls (with a warning on stderr).
void withoutFiles(Scene& scene);

struct RenderRequestOptions {
    ImageFormat format = ImageFormat::Png;
    int quality = 85;    // JPEG
    std::string client;  // empty: none given; else 1..64 of A-Z a-z 0-9 _ -
};
// `format` png|jpeg (else the Accept header: image/jpeg alone picks JPEG), `quality` 1..100, and the client id
// (the X-Ugvr-Client header, else the `client` query parameter). UsageError for a bad value.
RenderRequestOptions parseRenderOptions(const std::string& format, const std::string& quality, const std::string& accept,
                                        const std::string& client);

} // namespace ugvr::cli
