#pragma once
// What is drawn into the finished image besides the rendering (docs/scene-format.md, "legend" and "title"):
// the colour legend, a title and the axes triad. Part of the Scene; drawn by ugvr/annotate.h.
#include <string>

namespace ugvr {

struct LegendSpec {
    // Auto: at the side (right, then left, bottom, top) where it does not cover the mesh's bounding box on screen.
    enum class Position { Auto, Right, Left, Top, Bottom };
    bool enabled = false;
    Position position = Position::Auto;
    std::string title;           // empty: the field's name
    std::string format = "%.3g"; // printf conversion of one double for the tick labels (checkLabelFormat)
    int ticks = 5;               // about this many labelled ticks, at "nice" numbers
};

struct AnnotationSpec {
    LegendSpec legend;
    std::string title;  // drawn centred at the top of the image; empty: none
    bool axes = false;  // the x, y, z triad in the lower left corner
    std::string font;   // a TrueType/OpenType file; empty: $UGVR_FONT, else DejaVu Sans from the usual folders

    [[nodiscard]] bool any() const { return legend.enabled || !title.empty() || axes; }
};

// Parses "auto", "right", "left", "top", "bottom"; false for anything else.
bool parseLegendPosition(const std::string& text, LegendSpec::Position& out);

// Checks a tick label format: exactly one conversion of a double (%e, %f, %g, %E, %G or %a with optional flags,
// width and precision) and otherwise plain text or %%. Returns an empty string when good, else what is wrong.
std::string checkLabelFormat(const std::string& format);

} // namespace ugvr
