#pragma once
// Tick values and their labels for the colour legend.
#include <string>
#include <vector>

namespace ugvr {

// "Nice" values inside [lo, hi]: multiples of the step 1, 2 or 5 times a power of ten nearest to
// (hi - lo) / (count - 1), so about `count` of them (Heckbert's "nice numbers");
// values within a millionth of a step of zero are exactly 0 (no "-1.4e-17").
std::vector<double> niceTicks(double lo, double hi, int count);

// The value through a format that checkLabelFormat accepted (one conversion of a double).
std::string formatLabel(const std::string& format, double value);

} // namespace ugvr
