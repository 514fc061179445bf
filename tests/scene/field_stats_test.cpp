// Field histograms, quantiles and volume weights (include/ugvr/field_stats.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_meshes.h"
#include "ugvr/field_stats.h"

namespace ugvr {
namespace {

TEST(FieldStats, HistogramCountsEachValueInItsBinAndSkipsNonFinite) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> v{0, 0.1, 0.26, 0.5, 0.5, 0.5, 0.99, 1, nan, 2};
    const FieldHistogram h = fieldHistogram(v, 4, 0, 1);
    EXPECT_EQ(h.weights, (std::vector<double>{2, 1, 3, 2})) << "1 lies in the last bin; 2 and NaN nowhere";
    EXPECT_EQ(h.total, 8);
    EXPECT_EQ(h.modeBin(), 2);
    EXPECT_DOUBLE_EQ(h.binCenter(2), 0.625);
    const FieldHistogram own = fieldHistogram(v, 2);
    EXPECT_EQ(own.lo, 0);
    EXPECT_EQ(own.hi, 2);
    EXPECT_EQ(own.total, 9);
    const std::vector<double> w{1, 1, 1, 0.1, 0.1, 0.1, 5, 5, 1, 1};
    EXPECT_EQ(fieldHistogram(v, 4, 0, 1, w).modeBin(), 3) << "weights, not counts";
    const FieldHistogram constant = fieldHistogram(std::vector<double>{3, 3}, 10);
    EXPECT_EQ(constant.bins(), 1);
    EXPECT_EQ(constant.total, 2);
}

// A span wider than the largest double (hi - lo overflows): every value still in its bin (found by fuzz_exodus).
TEST(FieldStats, HistogramOfASpanWiderThanTheLargestDouble) {
    const FieldHistogram h = fieldHistogram(std::vector<double>{-1e308, 0, 1e308, 0.6e308}, 4);
    EXPECT_EQ(h.weights, (std::vector<double>{1, 0, 1, 2}));
    EXPECT_EQ(h.total, 4);
    const FieldHistogram tiny = fieldHistogram(std::vector<double>{0, 5e-324}, 4);  // a subnormal span: bins / span is infinite
    EXPECT_EQ(tiny.weights, (std::vector<double>{1, 0, 0, 1}));
}

TEST(FieldStats, QuantilesAreOrderStatistics) {
    std::vector<double> v;
    for (int i = 100; i >= 1; --i) v.push_back(i);
    v.push_back(std::numeric_limits<double>::infinity());
    const std::vector<double> p{0, 0.01, 0.25, 0.5, 0.995, 1};
    EXPECT_EQ(fieldQuantiles(v, p), (std::vector<double>{1, 1, 25, 50, 100, 100}));
    EXPECT_TRUE(std::isnan(fieldQuantiles(std::vector<double>{}, p)[0]));
}

TEST(FieldStats, VolumeWeightsAddUpToTheMeshVolume) {
    test::BoxGridSpec spec;
    spec.hi = {1, 2, 3};
    spec.jitter = 0.2;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    const std::vector<double> w = fieldVolumeWeights(mesh);
    double sum = 0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 2 * 3 * 4, 1e-9);
    EXPECT_EQ(w.size(), mesh.pointCount());
}

TEST(FieldStats, HistogramTextScalesBarsToTheFullestBin) {
    const FieldHistogram h = fieldHistogram(std::vector<double>{0, 1, 1, 1, 1}, 2, 0, 1);
    const std::string text = histogramText(h, 8, "  ");
    EXPECT_NE(text.find("|##      |  20.00 %"), std::string::npos) << text;
    EXPECT_NE(text.find("|########|  80.00 %"), std::string::npos) << text;
}

} // namespace
} // namespace ugvr
