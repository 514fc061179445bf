#pragma once
// A preset's nodes, interpolated the way VTK does (colour in the preset's colour space, opacity with
// vtkPiecewiseFunction's midpoint and sharpness), turned into the piecewise-linear functions the renderer
// takes: extra nodes where the curve bends, until the linear interpolation between them is within
// kSampleTolerance of VTK's curve everywhere.
#include <vector>

#include "color_spaces.h"
#include "ugvr/scene.h"

namespace ugvr {

// Largest allowed difference (per channel, on [0, 1]) between the sampled and the exact curve, measured at
// probes inside each sampled interval; a quarter of an 8-bit step, so that the sampled curve stays within
// 1/255 of VTK's between the probes too.
inline constexpr double kSampleTolerance = 0.25 / 255;

struct OpacityNode {
    double x, alpha;
    double midpoint = 0.5, sharpness = 0;  // of the interval that starts at this node
};

// `nodes` sorted by s with distinct s, at least one. A map that needs more than about a million nodes is an
// InputError (without a file name: the caller adds it).
std::vector<ColorPoint> sampleColorNodes(const std::vector<ColorPoint>& nodes, colorspace::Space space, bool hsvWrap);
std::vector<OpacityPoint> sampleOpacityNodes(const std::vector<OpacityNode>& nodes);

// vtkPiecewiseFunction's value between two nodes at fraction t of the way (for the sampler and its tests).
double interpolateOpacity(const OpacityNode& a, const OpacityNode& b, double t);

} // namespace ugvr
