#pragma once
// The annotation options of `ugvr render` (--legend, --legend-position, --title, --axes, --font) and their
// effect on the scene's "legend" and "title".
#include <string>

#include <CLI/CLI.hpp>

#include "ugvr/scene.h"

namespace ugvr::cli {

struct AnnotationArgs {
    bool legend = false, axes = false;
    std::string legendPosition, title, font;
};

void addAnnotationOptions(CLI::App& command, AnnotationArgs& args);
// Over the scene's own: --legend and --legend-position turn the legend on, --title and --axes add theirs.
void applyAnnotationOptions(const AnnotationArgs& args, Scene& scene);

} // namespace ugvr::cli
