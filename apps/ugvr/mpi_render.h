#pragma once
// The distributed path of `ugvr render` (docs/distributed.md). Built without MPI these do nothing but keep
// the --mpi-* options accepted, so that scripts run anywhere.
#include <memory>

#include "commands.h"

namespace ugvr::cli {

// MPI for main's lifetime when the process was started by mpirun (MPI_Init_thread, MPI_Finalize); nothing
// otherwise, so a plain run never touches MPI. Exits with status 1 if MPI cannot start.
class MpiSession {
public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

void addDistributedOptions(CLI::App& render, RenderArgs& args);
// True when this render runs under mpirun, and runRenderDistributed must do it. Otherwise warns about
// --mpi-* options given (they only matter under mpirun) and returns false.
bool distributedRender(const RenderArgs& args);
int runRenderDistributed(const RenderArgs& args);

} // namespace ugvr::cli
