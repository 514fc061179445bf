#pragma once
// The transfer function in the form the integrator wants: the colour and extinction functions merged onto one
// sorted list of breakpoints, so that between two breakpoints both are linear in the scalar.
#include <algorithm>
#include <array>
#include <vector>

#include "ugvr/scene.h"

namespace ugvr {

class TransferFunction {
public:
    TransferFunction() = default;
    explicit TransferFunction(const TransferFunctionSpec& spec);

    // Breakpoints s_0 < ... < s_{n-1}. Piece k (0 <= k <= n) is the scalar range between s_{k-1} and s_k:
    // piece 0 lies below s_0 and piece n above s_{n-1}, where both functions are constant.
    [[nodiscard]] int breakpointCount() const { return static_cast<int>(s_.size()); }
    [[nodiscard]] double breakpoint(int k) const { return s_[k]; }

    // Index of the piece holding s (a breakpoint itself belongs to the piece above it).
    [[nodiscard]] int pieceOf(double s) const {
        if (!(s >= s_.front())) return 0;  // also NaN
        if (s >= s_.back()) return static_cast<int>(s_.size());
        // A uniform grid over the breakpoints' range gives a piece at or below the answer; step up from it.
        const double f = (s - s_.front()) * gridScale_;
        int k = gridStart_[std::min(static_cast<std::size_t>(f), gridStart_.size() - 1)];
        while (s >= s_[k]) ++k;
        return k;
    }

    // Whether s lies in piece k: for finite s the same answer as pieceOf(s) == k, in two predictable comparisons
    // (false for NaN and +inf, which the caller then looks up). Consecutive segments usually stay in one piece,
    // so the integrator checks the last piece before searching.
    [[nodiscard]] bool inPiece(int piece, double s) const { return s >= pieceLo_[piece] && s < pieceHi_[piece]; }

    // Colour and extinction (opacity / unit_distance, per world unit) at s, evaluated with piece k's linear
    // functions (so that a value exactly on a breakpoint can be taken from either side).
    void evaluate(int piece, double s, std::array<double, 3>& rgb, double& tau) const {
        const Linear& p = pieces_[piece];
        const double d = s - p.s0;
        rgb = {p.rgb0[0] + d * p.drgb[0], p.rgb0[1] + d * p.drgb[1], p.rgb0[2] + d * p.drgb[2]};
        tau = p.tau0 + d * p.dtau;
        if (tau < 0) tau = 0;  // rounding on a slope to zero must not create negative extinction
    }

    // Piece k's linear functions, value(s) = value0 + (s - s0) * slope as evaluate() computes them, for the
    // batched integrator, which takes one piece's coefficients as constants over a run of segments.
    struct Linear {
        double s0 = 0;
        std::array<double, 3> rgb0{}, drgb{};
        double tau0 = 0, dtau = 0;
    };
    [[nodiscard]] const Linear& piece(int k) const { return pieces_[k]; }

    // Largest extinction over the scalar range [lo, hi] (for skipping blocks that would be invisible).
    [[nodiscard]] double maxTau(double lo, double hi) const;

private:
    std::vector<double> s_;
    std::vector<Linear> pieces_;  // n + 1
    std::vector<double> pieceLo_, pieceHi_;  // piece k is [pieceLo_[k], pieceHi_[k]), -inf and +inf at the ends
    std::vector<int> gridStart_;  // per grid cell: the piece at (a little left of) its left end
    double gridScale_ = 0;
};

} // namespace ugvr
