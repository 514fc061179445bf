// Radix-k compositing (Peterka et al. 2009) of the ranks' region images, in the regions' visibility order.
//
// Positions 0..P-1 are the ranks in front-to-back order for this view, P = k_1 x k_2 x ... (its prime
// factors). In round i the positions that differ only in their i-th mixed-radix digit (weight k_1...k_{i-1})
// form a group of k_i; each holds the same part of the image, a composite of a contiguous run of positions,
// and the runs of the group's members are consecutive in digit order. Each member takes one k_i-th of the
// part and receives that piece from the others, and compositing them in digit order (the over operator is
// associative, not commutative) leaves a composite of a k_i times longer run. After the last round each rank
// holds 1/P of the image composited over all positions. Powers of two make this binary swap; a prime P is a
// single direct-send round.
#include "distributed/sort_last.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "distributed/distribution.h"
#include "distributed/mpi_comm.h"

namespace ugvr::dist {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

PixelRange part(PixelRange r, int k, int j) {
    const std::size_t n = r.end - r.begin;
    return {r.begin + n * static_cast<std::size_t>(j) / static_cast<std::size_t>(k),
            r.begin + n * static_cast<std::size_t>(j + 1) / static_cast<std::size_t>(k)};
}

} // namespace

std::vector<int> radixFactors(int ranks) {
    std::vector<int> f;
    int n = std::max(1, ranks);
    for (int p = 2; p * p <= n; ++p)
        while (n % p == 0) {
            f.push_back(p);
            n /= p;
        }
    if (n > 1) f.push_back(n);
    return f;
}

PixelRange radixFinalRange(int ranks, int position, std::size_t pixels) {
    PixelRange r{0, pixels};
    int stride = 1;
    for (const int k : radixFactors(ranks)) {
        r = part(r, k, (position / stride) % k);
        stride *= k;
    }
    return r;
}

RadixKCompositor::RadixKCompositor(MPI_Comm comm) : comm_(comm) {
    MPI_Comm_rank(comm_, &me_);
    MPI_Comm_size(comm_, &ranks_);
}

void RadixKCompositor::composite(Image& image, const std::vector<int>& order, RankFrameStats& st) {
    const auto position = static_cast<int>(std::find(order.begin(), order.end(), me_) - order.begin());
    if (position >= ranks_ || static_cast<int>(order.size()) != ranks_)
        throw std::logic_error("radix-k: the visibility order does not list every rank once");
    const std::size_t pixels = image.pixels.size();
    Rgba* img = image.pixels.data();
    PixelRange held{0, pixels};
    int stride = 1, round = 0;
    std::vector<MPI_Request> requests;
    double mpiMs = 0, compositeMs = 0;
    for (const int k : radixFactors(ranks_)) {
        const int digit = (position / stride) % k, base = position - digit * stride;
        const PixelRange mine = part(held, k, digit);
        const std::size_t len = mine.end - mine.begin;
        const int tag = kTagComposite + round;
        incoming_.resize(static_cast<std::size_t>(k));
        requests.clear();
        auto t0 = Clock::now();
        for (int j = 0; j < k; ++j) {
            if (j == digit) continue;
            const int partner = order[static_cast<std::size_t>(base + j * stride)];
            auto& in = incoming_[static_cast<std::size_t>(j)];
            in.resize(len);
            requests.emplace_back();
            MPI_Irecv(in.data(), static_cast<int>(len * sizeof(Rgba)), MPI_BYTE, partner, tag, comm_, &requests.back());
        }
        for (int j = 0; j < k; ++j) {
            if (j == digit) continue;
            const int partner = order[static_cast<std::size_t>(base + j * stride)];
            const PixelRange theirs = part(held, k, j);
            const std::size_t bytes = (theirs.end - theirs.begin) * sizeof(Rgba);
            requests.emplace_back();
            MPI_Isend(img + theirs.begin, static_cast<int>(bytes), MPI_BYTE, partner, tag, comm_, &requests.back());
            st.bytesSent += bytes;
            ++st.messagesSent;
        }
        MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
        mpiMs += msSince(t0);

        t0 = Clock::now();
        // Front to back in digit order, one source at a time (streams through memory).
        auto source = [&](int j) -> const Rgba* { return j == digit ? img + mine.begin : incoming_[static_cast<std::size_t>(j)].data(); };
        accumulated_.assign(source(0), source(0) + len);
        for (int j = 1; j < k; ++j) {
            const Rgba* s = source(j);
            for (std::size_t i = 0; i < len; ++i) accumulated_[i] = over(accumulated_[i], s[i]);
        }
        std::copy(accumulated_.begin(), accumulated_.end(), img + mine.begin);
        compositeMs += msSince(t0);
        held = mine;
        stride *= k;
        ++round;
    }

    // Every rank's final piece to rank 0, straight into place.
    const auto t0 = Clock::now();
    std::vector<int> counts, displs;
    if (me_ == 0) {
        counts.resize(static_cast<std::size_t>(ranks_));
        displs.resize(static_cast<std::size_t>(ranks_));
        for (int p = 0; p < ranks_; ++p) {
            const PixelRange r = radixFinalRange(ranks_, p, pixels);
            const auto rank = static_cast<std::size_t>(order[static_cast<std::size_t>(p)]);
            counts[rank] = static_cast<int>((r.end - r.begin) * sizeof(Rgba));
            displs[rank] = static_cast<int>(r.begin * sizeof(Rgba));
        }
        MPI_Gatherv(MPI_IN_PLACE, 0, MPI_BYTE, img, counts.data(), displs.data(), MPI_BYTE, 0, comm_);
    } else {
        const std::size_t bytes = (held.end - held.begin) * sizeof(Rgba);
        MPI_Gatherv(img + held.begin, static_cast<int>(bytes), MPI_BYTE, nullptr, nullptr, nullptr, MPI_BYTE, 0, comm_);
        st.bytesSent += bytes;
        ++st.messagesSent;
    }
    mpiMs += msSince(t0);
    st.commMs += mpiMs;
    st.compositeMs += compositeMs;
}

} // namespace ugvr::dist
