#pragma once
// The MPI side of Communicator, and the few helpers every distributed step uses. Only src/distributed/
// includes this header.
#include <mpi.h>

#include <cstddef>
#include <string>

#include "ugvr/distributed.h"

namespace ugvr::dist {

struct Communicator::Impl {
    MPI_Comm comm = MPI_COMM_NULL;
    int rank = 0, size = 1;
    ~Impl();
};

inline MPI_Comm mpiComm(const Communicator& c) { return c.impl().comm; }

// Message tags. The segment exchange alternates two tag sets by frame parity, so that a message of the next
// frame can never be taken for one of this frame even if the frames' boundaries ever stop being collective.
enum Tag : int {
    kTagSegments = 100,  // + frame parity
    kTagDone = 110,      // + frame parity: "I sent you n segment buffers this frame"
    kTagComposite = 200, // + round
    kTagShareHeader = 300,
    kTagShareReply = 301,
    kTagShareData = 302,
    kTagFailure = 400,
};

// Blocking point-to-point transfers of any size: MPI counts are ints, so big arrays go in pieces.
void sendBytes(MPI_Comm comm, const void* data, std::size_t bytes, int dest, int tag);
void recvBytes(MPI_Comm comm, void* data, std::size_t bytes, int source, int tag);

// Throws std::runtime_error("<what>: <MPI's error string>") unless rc is MPI_SUCCESS.
void checkMpi(int rc, const char* what);

} // namespace ugvr::dist
