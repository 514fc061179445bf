#pragma once
// The transfer function's pieces as tables for the vector integration kernels (integrate_kernel.inl), built once
// per transfer function in baseline code (IntegrationTables).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "merging/integrate.h"

namespace ugvr {
namespace detail {

// The transfer function's pieces as tables for the vector kernels: up to 16 pieces. Transfer functions with more
// pieces take the portable path.
struct PieceCoefficients {
    static constexpr int kMaxPieces = 16;
    int breakpoints = 0;
    double breakpoint[kMaxPieces - 1];
    // s0, tau0, dtau, rgb0[3], drgb[3] of each piece (the last repeated to kMaxPieces).
    alignas(64) double coefficient[9][kMaxPieces];
    // Piece k holds the scalars in [lower[k], upper[k]).
    double lower[kMaxPieces], upper[kMaxPieces];
    PlateauPiece plateau[kMaxPieces];  // each piece's numbers in float (used where its extinction is constant)
    // The same by field (plateauField[f][k]: float f of piece k's PlateauPiece), one 16-lane table a field: with
    // AVX-512 a lane's number is then one permute of the table, where a gather loads lane by lane.
    alignas(64) float plateauField[8][kMaxPieces];
    alignas(64) std::int32_t constantExtinction[kMaxPieces];  // 1 where dtau == 0
    // Each piece's RampPiece extinction numbers in float (tauOrigin, tauLeast, dtau; its colour's are
    // plateauField's 1 .. 7).
    alignas(64) float rampField[3][kMaxPieces];
    // The smallest float at or above each breakpoint: for a float scalar s, s >= breakpoint[j] exactly when
    // s >= breakpointCeiling[j].
    float breakpointCeiling[kMaxPieces - 1];
    alignas(64) float breakpointFloat[kMaxPieces];  // each breakpoint rounded to float (integrateAcrossPlateaus' split)
    // The same for piece k's bounds: a float scalar s lies in piece k (lower[k] <= s < upper[k]) exactly when
    // lowerCeiling[k] <= s and not upperCeiling[k] <= s.
    float lowerCeiling[kMaxPieces], upperCeiling[kMaxPieces];
    explicit PieceCoefficients(const TransferFunction& tf) : breakpoints(tf.breakpointCount()) {
        for (int k = 0; k < breakpoints; ++k) {
            breakpoint[k] = tf.breakpoint(k);
            breakpointCeiling[k] = floatCeiling(breakpoint[k]);
        }
        for (int k = 0; k < kMaxPieces; ++k)  // (the last repeated; no breakpoint: never read)
            breakpointFloat[k] = breakpoints > 0 ? static_cast<float>(breakpoint[std::min(k, breakpoints - 1)]) : 0.0f;
        for (int k = 0; k <= breakpoints; ++k) {
            lower[k] = k > 0 ? breakpoint[k - 1] : -INFINITY;
            upper[k] = k < breakpoints ? breakpoint[k] : INFINITY;
            lowerCeiling[k] = k > 0 ? breakpointCeiling[k - 1] : -INFINITY;
            upperCeiling[k] = k < breakpoints ? breakpointCeiling[k] : INFINITY;
        }
        for (int k = 0; k < kMaxPieces; ++k) {
            const TransferFunction::Linear& p = tf.piece(std::min(k, breakpoints));
            const double c[9] = {p.s0, p.tau0, p.dtau, p.rgb0[0], p.rgb0[1], p.rgb0[2], p.drgb[0], p.drgb[1], p.drgb[2]};
            for (int j = 0; j < 9; ++j) coefficient[j][k] = c[j];
            plateau[k] = plateauPiece(p);
            for (int f = 0; f < 8; ++f) plateauField[f][k] = (&plateau[k].tau)[f];
            constantExtinction[k] = p.dtau == 0 ? 1 : 0;
            const RampPiece ramp = rampPiece(tf, std::min(k, breakpoints));
            rampField[0][k] = ramp.tauOrigin;
            rampField[1][k] = ramp.tauLeast;
            rampField[2][k] = ramp.dtau;
        }
    }
};

} // namespace detail

} // namespace ugvr
