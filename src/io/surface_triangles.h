#pragma once
// How the surface readers (.stl, .obj, .vtp) turn what a file holds into a SurfaceMesh's triangles: polygons as
// fans, triangle strips as VTK decomposes them, and triangles with a repeated vertex id left out (they have no
// area and draw nothing). The same rules for every format, so that a surface reads the same whatever file it
// came in.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr::io {

// A SurfaceMesh's triangles hold int32 point ids.
constexpr std::uint64_t kMaxSurfacePoints = 0x7fffffff;

inline void addTriangle(SurfaceMesh& mesh, std::int64_t a, std::int64_t b, std::int64_t c) {
    if (a == b || b == c || a == c) return;
    mesh.triangles.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), static_cast<std::int32_t>(c)});
}

// A polygon v0 .. v(n-1) (n >= 3, ids + `base` valid point ids) as the fan (v0, vi, vi+1).
template <class Index>
void addPolygonFan(SurfaceMesh& mesh, const Index* ids, std::size_t n, std::int64_t base) {
    for (std::size_t i = 1; i + 1 < n; ++i) addTriangle(mesh, base + ids[0], base + ids[i], base + ids[i + 1]);
}

// A triangle strip v0 .. v(n-1) (n >= 3) as vtkTriangleStrip::DecomposeStrip does it: triangle i is
// (vi, vi+1, vi+2), the first two swapped for odd i, so that every triangle keeps the strip's orientation.
template <class Index>
void addTriangleStrip(SurfaceMesh& mesh, const Index* ids, std::size_t n, std::int64_t base) {
    for (std::size_t i = 0; i + 2 < n; ++i) {
        if (i % 2 == 0) addTriangle(mesh, base + ids[i], base + ids[i + 1], base + ids[i + 2]);
        else addTriangle(mesh, base + ids[i + 1], base + ids[i], base + ids[i + 2]);
    }
}

// A surface must have something to draw; `why` says where triangles would have come from.
inline void requireTriangles(const SurfaceMesh& mesh, const std::string& file, const std::string& why) {
    if (mesh.triangles.empty()) throw errorInFile(file, "no triangles: " + why);
}

} // namespace ugvr::io
