// See ugvr/scene_surfaces.h.
#include "ugvr/scene_surfaces.h"

namespace ugvr {

namespace {

SurfaceMesh meshSurface(const SurfacesSpec& spec, const TetMesh& mesh, const SurfaceMesh* boundary) {
    const bool walls = spec.source == SurfacesSpec::Source::Walls;
    if (!boundary) return extractBoundary(mesh, walls ? BoundaryFaces::Walls : BoundaryFaces::All);
    return walls ? wallsOf(*boundary, mesh.bounds) : *boundary;
}

} // namespace

SurfaceMesh sceneSurfaces(const SurfacesSpec& spec, const TetMesh& mesh, const SurfaceMesh* boundary) {
    using Source = SurfacesSpec::Source;
    SurfaceMesh surface = spec.source == Source::File      ? readSurface(spec.file, FieldSelection{mesh.fieldName, -1})
                          : spec.source == Source::SideSet ? sideSetSurface(mesh, spec.file)
                                                           : meshSurface(spec, mesh, boundary);
    // A file without the field: the volume's, where the surface lies in the mesh.
    if (spec.colorByField && !surface.hasField()) sampleVolumeField(mesh, surface);
    return surface;
}

} // namespace ugvr
