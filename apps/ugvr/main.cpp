// ugvr: direct volume rendering of unstructured (tetrahedral and mixed-cell) grids.
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "commands.h"
#include "mpi_render.h"
#include "ugvr/error.h"
#include "ugvr/isa.h"

int main(int argc, char** argv) {
    using namespace ugvr;
    const cli::MpiSession mpi(argc, argv);  // MPI only when started by mpirun
    CLI::App app{"ugvr " UGVR_VERSION " (" UGVR_GIT_REVISION "): direct volume renderer for unstructured grids"};
    app.require_subcommand(1);
    app.set_version_flag("--version", cli::versionText);
    cli::RenderArgs render, scene;
    cli::InfoArgs info;
    cli::BenchArgs bench;
    cli::ServeArgs serve;
    cli::addRenderCommand(app, render);
    cli::addSceneCommand(app, scene);
    cli::addInfoCommand(app, info);
    cli::addBenchCommand(app, bench);
    cli::addServeCommand(app, serve);
    // CLI11 reports "ugvr draw" as "A subcommand is required"; name the word instead.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
            known = known || sub->check_name(argv[1]);
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!known) {
            std::fprintf(stderr, "ugvr: unknown command '%s': expected one of %s\nRun 'ugvr --help' for the commands.\n",
                         argv[1], names.c_str());
            return 1;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "ugvr: %s\nRun 'ugvr --help' or 'ugvr render --help' for the options.\n", e.what());
        return 1;
    }
    try {
        (void)activeIsa();  // a bad UGVR_ISA is reported here, before any work
        if (app.got_subcommand("render")) return cli::runRender(render);
        if (app.got_subcommand("scene")) return cli::runScene(scene);
        if (app.got_subcommand("info")) return cli::runInfo(info);
        if (app.got_subcommand("bench")) return cli::runBench(bench);
        if (app.got_subcommand("serve")) return cli::runServe(serve);
    } catch (const InputError& e) {
        std::fprintf(stderr, "ugvr: error: %s\n", e.what());
        return 1;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "ugvr: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "ugvr: error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ugvr: error: %s\n", e.what());
        return 1;
    }
    return 1;
}
