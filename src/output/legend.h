#pragma once
// The colour legend: a bar of the transfer function's colours with its opacity curve beside it (as ParaView's
// colour map editor shows it: the colours filled in under the curve), a thin border, ticks at nice values and
// the range's ends, their labels and a title. Sizes scale with the image (legendStyle).
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "output/draw.h"
#include "output/text_renderer.h"
#include "ugvr/annotation_spec.h"
#include "ugvr/image.h"
#include "ugvr/transfer_function.h"

namespace ugvr {

// Pixel sizes for a W x H image: proportional to min(W, H), so that the legend is the same part of the picture
// at every size, and never below what stays legible (labels at least 11 pixels).
struct LegendStyle {
    int labelPx = 0, titlePx = 0;  // font sizes (pixels per em)
    int bar = 0, panel = 0;        // thickness of the colour bar and of the opacity panel beside it
    int margin = 0;                // from the image's edges
    int tick = 0, line = 0;        // tick length, border and tick width
    int gap = 0;                   // between ticks and labels, title and bar
    double length = 0;             // the bar's length as a fraction of the image's height (vertical) or width
};
LegendStyle legendStyle(int width, int height);

// Where a legend goes along its side.
enum class LegendAlign { Center, Start, End };  // Start: top (vertical) or left (horizontal)

struct LegendLabel {
    std::string text;
    double value = 0;
    int x = 0, baseline = 0;  // where the text is drawn
    draw::Rect box;           // the pixels it may touch
};

struct LegendLayout {
    LegendSpec::Position side = LegendSpec::Position::Right;  // never Auto
    LegendAlign align = LegendAlign::Center;
    bool vertical = true;
    double lo = 0, hi = 1;  // the scalar range along the bar: lo at the bottom (vertical) or the left
    draw::Rect bar, panel;  // interiors of the colour bar and the opacity panel
    std::vector<LegendLabel> ticks;
    LegendLabel title;
    draw::Rect box;  // everything the legend draws lies in here
    LegendStyle style;

    // The scalar value that bar pixel `k` along the bar stands for (k from the bottom or the left).
    [[nodiscard]] double valueAt(int k) const;
};

// The legend on one side of a W x H image. `title` is drawn as given (the caller picks the default).
LegendLayout layoutLegend(const LegendSpec& spec, const TransferFunction& tf, const std::string& title, int width,
                          int height, LegendSpec::Position side, LegendAlign align, TextRenderer& text);

// What the legend should keep clear of.
struct LegendAvoid {
    std::vector<draw::Rect> keepOff;  // other annotations (the title, the triad)
    draw::Rect meshBox;               // the mesh's box on screen
    // How many rendered pixels a box would hide; for a close-up, where the mesh's box fills the view.
    std::function<long long(const draw::Rect&)> rendered;
};

// The spec's side (or, for Auto, right, left, bottom, top in that order) at an alignment along it (centre, start,
// end): the first candidate that overlaps neither the other annotations nor the mesh's box; where every one
// overlaps the box, the one that hides the fewest rendered pixels (those hiding at most 1 % of their box count as
// none, in the order above), never the other annotations where it can be helped.
LegendLayout placeLegend(const LegendSpec& spec, const TransferFunction& tf, const std::string& title, int width,
                         int height, const LegendAvoid& avoid, TextRenderer& text);

// Draws the legend; `ink` for the border, ticks, curve and text, `background` under the opacity curve's empty
// part (made a little lighter or darker so that the panel shows).
void drawLegend(Image8& image, const LegendLayout& layout, const TransferFunction& tf, double unitDistance,
                const draw::Color& ink, const draw::Color& background, TextRenderer& text);

} // namespace ugvr
