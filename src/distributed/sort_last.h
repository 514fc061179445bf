#pragma once
// The `composite` strategy's last step: region images composited in visibility order by radix-k, then the
// pieces gathered at rank 0.
#include <mpi.h>

#include <vector>

#include "ugvr/distributed.h"

namespace ugvr::dist {

class RadixKCompositor {
public:
    explicit RadixKCompositor(MPI_Comm comm);

    // Collective. `image`: this rank's region image (premultiplied, the same size on every rank). `order`:
    // the ranks front to back. Afterwards rank 0's `image` is the composite of all; elsewhere scratch.
    void composite(Image& image, const std::vector<int>& order, RankFrameStats& stats);

private:
    MPI_Comm comm_;
    int me_ = 0, ranks_ = 1;
    std::vector<std::vector<Rgba>> incoming_;
    std::vector<Rgba> accumulated_;
};

} // namespace ugvr::dist
