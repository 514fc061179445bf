// ugvr serve: load and preprocess a mesh once, then answer the viewer page and its API until SIGINT or SIGTERM.
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <httplib.h>

#include "commands.h"
#include "input_checks.h"
#include "render_args.h"
#include "render_frame.h"
#include "scene_setup.h"
#include "serve_gate.h"
#include "serve_http.h"
#include "serve_request.h"
#include "serve_session.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"

namespace ugvr::cli {
namespace {

// Connections served at once (each keep-alive connection holds one worker), requests waiting for the renderer at
// most, and how long one waits at most.
constexpr int kServerThreads = 32;
constexpr int kMaxWaitingRenders = 24;
constexpr std::chrono::seconds kMaxRenderWait{30};

// SIGINT and SIGTERM blocked in this thread and in every thread it starts: only the stopper thread takes them
// (sigwait), and it may then call what a signal handler could not.
sigset_t blockStopSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    return set;
}

int bindServer(httplib::Server& server, const std::string& host, int port) {
    // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server would share a port in use
    // without a word.
    server.set_socket_options([](socket_t sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    const int bound = port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : -1);
    if (bound <= 0)
        throw UsageError("--host " + host + " --port " + std::to_string(port) +
                         ": cannot listen there (the port is in use, or the host is not an address of this machine)");
    return bound;
}

// Runs the server until SIGINT or SIGTERM; false when it stopped for another reason.
bool serveUntilStopped(httplib::Server& server, const sigset_t& stopSignals) {
    std::atomic<bool> listening{true}, signalled{false};
    std::thread stopper([&] {
        int sig = 0;
        sigwait(&stopSignals, &sig);
        signalled = listening.load();
        // stop() does nothing before listen_after_bind has started: repeated until it has returned.
        while (listening) {
            server.stop();
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    });
    server.listen_after_bind();
    listening = false;
    if (!signalled) pthread_kill(stopper.native_handle(), SIGTERM);  // wakes its sigwait
    stopper.join();
    return signalled;
}

} // namespace

void addServeCommand(CLI::App& app, ServeArgs& a) {
    CLI::App* cmd = app.add_subcommand("serve", "Explore a mesh in the browser: a viewer page and an HTTP API (docs/viewer.md)");
    addInputOptions(cmd, a.render.in, a.render.input);
    cmd->add_option("--scene", a.render.scene, "the scene the viewer starts from (default: the automatic scene)");
    cmd->add_option("--field", a.render.field, "point or cell array to start with (overrides the scene's field)");
    cmd->add_option("--threads", a.render.threads, "hardware threads to render with (default: all)")->check(CLI::Range(1, 1024));
    cmd->add_option("--host", a.host,
                    "address to listen on (default 127.0.0.1: this machine only; any other lets other machines in, "
                    "without authentication)");
    cmd->add_option("--port", a.port, "TCP port (default 8080; 0: a free port, printed)")->check(CLI::Range(0, 65535));
}

int runServe(const ServeArgs& a) {
    const RenderArgs& r = a.render;
    if (allTimeSteps(r.in)) throw UsageError("--time all: ugvr serve shows one time step; give --time T or --time-index K");
    checkInputs(r.in);
    checkSceneInput(r.scene);
    const sigset_t stopSignals = blockStopSignals();  // before any thread is started
    Scene scene = sceneBeforeMesh(r);
    const RenderOptions options = renderOptionsFromArgs(r);
    httplib::Server server;
    const int port = bindServer(server, a.host, a.port);  // a port in use fails before the mesh is read
    const bool loopback = isLoopbackHost(a.host);
    if (!loopback)
        std::fprintf(stderr, "ugvr: warning: --host %s: anyone who can reach this machine can use the viewer (no authentication)\n",
                     a.host.c_str());

    std::fprintf(stderr, "ugvr serve: loading %s\n", r.input.c_str());
    RawGrid grid = readInput(r.in);
    TetMesh mesh = meshAndScene(r, grid, scene);
    for (const std::string& w : mesh.report.warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
    // The viewer shows one frame: the first of an orbit or a camera path.
    scene.camera = frameCamera(scene, 0);
    scene.cameraPath.clear();
    scene.orbit = OrbitSpec{};
    withoutFiles(scene);
    const std::size_t tets = mesh.tetCount();
    ServeSession session(std::move(grid), std::move(mesh), scene, options, r.kdLevels);

    RenderGate gate(kMaxWaitingRenders, kMaxRenderWait);
    server.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
    server.set_keep_alive_timeout(2);  // also how long a stop waits for idle connections
    addServeRoutes(server, session, gate, loopback);
    const std::string shown = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
    std::printf("ugvr serve: %s (%zu tets): open http://%s:%d/ (Ctrl-C stops)\n", r.input.c_str(), tets, shown.c_str(), port);
    std::fflush(stdout);
    if (!serveUntilStopped(server, stopSignals)) throw InputError("the server stopped listening on " + shown + ":" + std::to_string(port));
    std::fprintf(stderr, "ugvr serve: stopped\n");
    return 0;
}

} // namespace ugvr::cli
