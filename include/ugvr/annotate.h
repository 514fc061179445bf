#pragma once
// Annotations drawn into the finished 8-bit frame (docs/scene-format.md, "legend", "title"): the colour legend
// (the transfer function's colours and opacity curve, ticks, labels, a title), a title at the top and the axes
// triad, with antialiased text through FreeType. Without any of them asked for, nothing is touched and no
// font is needed.
#include <memory>

#include "ugvr/image.h"
#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/view.h"

namespace ugvr {

class Annotator {
public:
    // Finds and opens the font when `spec` asks for an annotation (AnnotationSpec::font, else $UGVR_FONT, else
    // DejaVu Sans): an InputError saying where it looked when there is none. Made before the mesh is read, so
    // that a missing font stops the command at once.
    explicit Annotator(const AnnotationSpec& spec);
    ~Annotator();
    Annotator(const Annotator&) = delete;
    Annotator& operator=(const Annotator&) = delete;

    // Draws `scene.annotations` into `frame`, rendered with `view`: the legend of the scene's transfer function
    // and field (as they are at the first frame, which may come after the mesh chose them), keeping clear of
    // `meshBounds` on screen where it can. Its place is chosen on the first frame and kept for the others, so
    // that it stays put through an orbit.
    void annotate(Image8& frame, const Scene& scene, const View& view, const Bounds& meshBounds);
    // Whether the font is open (an annotation was asked for).
    [[nodiscard]] bool active() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ugvr
