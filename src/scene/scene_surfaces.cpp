// See ugvr/scene_surfaces.h.
#include "ugvr/scene_surfaces.h"

namespace ugvr {

SurfaceMesh sceneSurfaces(const SurfacesSpec& spec, const TetMesh& mesh) {
    using Source = SurfacesSpec::Source;
    SurfaceMesh surface = spec.source == Source::File
                              ? readSurface(spec.file, FieldSelection{mesh.fieldName, -1})
                              : extractBoundary(mesh, spec.source == Source::Walls ? BoundaryFaces::Walls : BoundaryFaces::All);
    // A file without the field: the volume's, where the surface lies in the mesh.
    if (spec.colorByField && !surface.hasField()) sampleVolumeField(mesh, surface);
    return surface;
}

} // namespace ugvr
