#pragma once
// The opaque surfaces a scene's "surfaces" key asks for (docs/scene-format.md, "surfaces"), built for a mesh.
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// The mesh's walls, boundary or side sets (sideSetSurface), or the surface file (its field the mesh's field, when it has that array); coloured
// by field, a file without the field takes the volume's (sampleVolumeField). spec.source must not be None.
// Throws InputError for a surface file that cannot be read or lies outside the mesh. `boundary`, when given, is the
// mesh's boundary (extractBoundary(mesh, BoundaryFaces::All)) extracted already: walls and boundary are then taken
// from it instead of matching the mesh's faces again.
SurfaceMesh sceneSurfaces(const SurfacesSpec& spec, const TetMesh& mesh, const SurfaceMesh* boundary = nullptr);

} // namespace ugvr
