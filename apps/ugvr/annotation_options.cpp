#include "annotation_options.h"

#include "ugvr/error.h"

namespace ugvr::cli {

void addAnnotationOptions(CLI::App& cmd, AnnotationArgs& a) {
    cmd.add_flag("--legend", a.legend,
                 "draw a colour legend: the transfer function's colours with its opacity curve, ticks and the field's "
                 "name, at the side where it does not cover the mesh (scene key \"legend\" for more)");
    cmd.add_option("--legend-position", a.legendPosition, "where the legend goes: auto (default), right, left, top, bottom; implies --legend")
        ->check(CLI::IsMember({"auto", "right", "left", "top", "bottom"}));
    cmd.add_option("--title", a.title, "a title drawn at the top of the image (over the scene's \"title\")");
    cmd.add_flag("--axes", a.axes, "draw the x, y, z axes triad in the lower left corner");
    cmd.add_option("--font", a.font,
                   "TrueType/OpenType font for the legend and labels (default: $UGVR_FONT, else DejaVu Sans, Debian "
                   "package fonts-dejavu-core)");
}

void applyAnnotationOptions(const AnnotationArgs& a, Scene& scene) {
    AnnotationSpec& spec = scene.annotations;
    if (a.legend) spec.legend.enabled = true;
    if (!a.legendPosition.empty()) {
        spec.legend.enabled = true;
        if (!parseLegendPosition(a.legendPosition, spec.legend.position))
            throw UsageError("--legend-position " + a.legendPosition + ": expected auto, right, left, top or bottom");
    }
    if (!a.title.empty()) spec.title = a.title;
    if (a.axes) spec.axes = true;
    if (!a.font.empty()) spec.font = a.font;
}

} // namespace ugvr::cli
