// MPI start-up and shut-down, and the agreement on failures that keeps one bad rank from hanging the job.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "distributed/mpi_comm.h"

namespace ugvr::dist {

bool launchedByMpi() {
    // Open MPI's mpirun, MPICH/Hydra's mpiexec and PMI-based launchers (srun) set these in every rank.
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
        const char* v = std::getenv(name);
        if (v && *v) return true;
    }
    return false;
}

Session::Session(int& argc, char**& argv) {
    if (!launchedByMpi()) return;
    int provided = MPI_THREAD_SINGLE;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw std::runtime_error("MPI_Init_thread failed");
    active_ = true;
    // Worker threads exist in every rank but only the main thread calls MPI: FUNNELED is all that is needed.
    if (provided < MPI_THREAD_FUNNELED) {
        std::fprintf(stderr, "ugvr: error: the MPI library does not support MPI_THREAD_FUNNELED\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

Session::~Session() {
    if (!active_) return;
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
}

Communicator::Impl::~Impl() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized && comm != MPI_COMM_NULL) MPI_Comm_free(&comm);
}

Communicator Communicator::world() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) throw std::logic_error("ugvr::dist::Communicator::world: MPI is not initialised");
    Communicator c;
    c.impl_ = std::make_shared<Impl>();
    MPI_Comm_dup(MPI_COMM_WORLD, &c.impl_->comm);
    MPI_Comm_rank(c.impl_->comm, &c.impl_->rank);
    MPI_Comm_size(c.impl_->comm, &c.impl_->size);
    return c;
}

int Communicator::rank() const { return impl_->rank; }
int Communicator::size() const { return impl_->size; }

void checkMpi(int rc, const char* what) {
    if (rc == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, static_cast<std::size_t>(len)));
}

namespace {
constexpr std::size_t kChunk = std::size_t{1} << 30;
}

void sendBytes(MPI_Comm comm, const void* data, std::size_t bytes, int dest, int tag) {
    const char* p = static_cast<const char*>(data);
    do {
        const std::size_t n = std::min(bytes, kChunk);
        checkMpi(MPI_Send(p, static_cast<int>(n), MPI_BYTE, dest, tag, comm), "MPI_Send");
        p += n;
        bytes -= n;
    } while (bytes > 0);
}

void recvBytes(MPI_Comm comm, void* data, std::size_t bytes, int source, int tag) {
    char* p = static_cast<char*>(data);
    do {
        const std::size_t n = std::min(bytes, kChunk);
        checkMpi(MPI_Recv(p, static_cast<int>(n), MPI_BYTE, source, tag, comm, MPI_STATUS_IGNORE), "MPI_Recv");
        p += n;
        bytes -= n;
    } while (bytes > 0);
}

void collectively(const Communicator& c, const std::function<void()>& step) {
    bool failed = false;
    std::string message;
    try {
        step();
    } catch (const RankFailure&) {
        throw;  // already agreed on by everyone (a nested collective step)
    } catch (const std::bad_alloc&) {
        failed = true;
        message = "out of memory";
    } catch (const std::exception& e) {
        failed = true;
        message = e.what();
    }
    const MPI_Comm comm = mpiComm(c);
    const int me = c.rank();
    int first = failed ? me : INT_MAX, count = failed ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm);
    MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_INT, MPI_SUM, comm);
    if (count == 0) return;
    // Only rank 0 speaks to the user, so the first failing rank's own words travel to it.
    if (first != 0) {
        if (me == first) {
            sendBytes(comm, message.data(), message.size(), 0, kTagFailure);
        } else if (me == 0) {
            MPI_Status st;
            MPI_Probe(first, kTagFailure, comm, &st);
            int len = 0;
            MPI_Get_count(&st, MPI_BYTE, &len);
            message.assign(static_cast<std::size_t>(len), '\0');
            MPI_Recv(message.data(), len, MPI_BYTE, first, kTagFailure, comm, MPI_STATUS_IGNORE);
        }
    }
    std::string text = "rank " + std::to_string(first) + ": " + message;
    if (count > 1) text += " (" + std::to_string(count) + " of " + std::to_string(c.size()) + " ranks failed)";
    if (me != 0) text = "rank " + std::to_string(first) + " failed";
    throw RankFailure(text, first, count);
}

void abortJob(const Communicator& c, const std::string& message) {
    std::fprintf(stderr, "ugvr: error: rank %d: %s (ending the job)\n", c.rank(), message.c_str());
    std::fflush(stderr);
    MPI_Abort(mpiComm(c), 1);
    std::abort();  // MPI_Abort does not return; this is for the compiler
}

std::vector<double> shareNumbers(const Communicator& c, const std::function<std::vector<double>()>& compute) {
    std::vector<double> v;
    collectively(c, [&] {
        if (c.rank() == 0) v = compute();
    });
    std::uint64_t n = v.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, mpiComm(c));
    v.resize(n);
    MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, 0, mpiComm(c));
    return v;
}

} // namespace ugvr::dist
