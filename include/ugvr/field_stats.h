#pragma once
// A field's distribution: a histogram over its range and its quantiles, optionally weighted (by the volume each
// value stands for). `ugvr info` prints them; the automatic scene (auto_scene.h) reads its opacity ramp off them.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ugvr/tet_mesh.h"

namespace ugvr {

struct FieldHistogram {
    double lo = 0, hi = 0;        // the bins cover [lo, hi] in equal widths; the last bin holds hi
    std::vector<double> weights;  // per bin: the summed weights (counts when unweighted)
    double total = 0;             // sum over the bins (non-finite values and those outside [lo, hi] left out)

    [[nodiscard]] int bins() const { return static_cast<int>(weights.size()); }
    [[nodiscard]] double binWidth() const { return weights.empty() ? 0 : (hi - lo) / bins(); }
    [[nodiscard]] double binCenter(int k) const { return lo + (k + 0.5) * binWidth(); }
    // The bin holding the most weight (the lowest of ties): the field's dominant value, the freestream in a flow.
    [[nodiscard]] int modeBin() const;
};

// The histogram of `values` in `bins` equal bins over [lo, hi] (lo == hi: one bin). `weights`, when not empty,
// holds one weight per value.
FieldHistogram fieldHistogram(std::span<const double> values, int bins, double lo, double hi,
                              std::span<const double> weights = {});
// The same over the finite values' own range.
FieldHistogram fieldHistogram(std::span<const double> values, int bins, std::span<const double> weights = {});

// The p-quantiles (each p in [0, 1]) of the finite values: the smallest value v with at least a fraction p of the
// values <= v (p = 0: the minimum). Empty input: NaN each.
std::vector<double> fieldQuantiles(std::span<const double> values, std::span<const double> probabilities);

// The weight each of the mesh's field values stands for: for point data a quarter of the volume of every
// tetrahedron that uses the point, for cell data the tetrahedron's volume.
std::vector<double> fieldVolumeWeights(const TetMesh& mesh);

// A text bar chart of the histogram, one line a bin: the bin's range, a bar of '#' up to `barWidth` long scaled to
// the fullest bin, and its share of the total in percent. Each line starts with `indent`.
std::string histogramText(const FieldHistogram& histogram, int barWidth, const std::string& indent);

} // namespace ugvr
