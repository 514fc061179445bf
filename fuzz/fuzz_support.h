#pragma once
// Shared by the libFuzzer targets: what a reader must do with any bytes. Either throw ugvr::InputError, or
// return a grid that keeps the promises of grid.h (so that the later stages can trust it), and then the mesh
// stage must either throw InputError or return a mesh that keeps the promises of tet_mesh.h; a surface reader
// must throw InputError or return a surface that keeps the promises of surface.h. Anything else (another
// exception, a crash, a sanitizer report, a broken promise) is a finding: __builtin_trap().
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "ugvr/error.h"
#include "ugvr/grid.h"
#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::fuzz {

[[noreturn]] inline void broken(const char* what) {
    std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
    __builtin_trap();
}
#define UGVR_FUZZ_CHECK(cond) \
    do {                      \
        if (!(cond)) ::ugvr::fuzz::broken(#cond); \
    } while (0)

inline void checkGrid(const RawGrid& g) {
    UGVR_FUZZ_CHECK(g.points.size() % 3 == 0);
    for (double v : g.points) UGVR_FUZZ_CHECK(std::isfinite(v));
    const std::size_t nc = g.cellCount(), np = g.pointCount();
    if (nc > 0) {
        UGVR_FUZZ_CHECK(g.offsets.size() == nc + 1);
        UGVR_FUZZ_CHECK(g.offsets[0] == 0);
        for (std::size_t c = 0; c < nc; ++c) UGVR_FUZZ_CHECK(g.offsets[c] <= g.offsets[c + 1]);
        UGVR_FUZZ_CHECK(static_cast<std::uint64_t>(g.offsets[nc]) == g.connectivity.size());
    } else {
        UGVR_FUZZ_CHECK(g.offsets.size() <= 1);
    }
    for (const VertexIndex i : g.connectivity) UGVR_FUZZ_CHECK(i >= 0 && static_cast<std::uint64_t>(i) < np);
    for (const DataArray& a : g.pointData) {
        UGVR_FUZZ_CHECK(a.components >= 1);
        UGVR_FUZZ_CHECK(a.values.size() == np * static_cast<std::size_t>(a.components));
    }
    for (const DataArray& a : g.cellData) {
        UGVR_FUZZ_CHECK(a.components >= 1);
        UGVR_FUZZ_CHECK(a.values.size() == nc * static_cast<std::size_t>(a.components));
    }
    for (const SideSet& s : g.sideSets) {
        for (const SideSet::Face& f : s.faces) {
            UGVR_FUZZ_CHECK(f.cell < nc);
            for (std::size_t k = 0; k < 4; ++k) {
                if (k == 3 && f.corners[k] == -1) break;
                UGVR_FUZZ_CHECK(f.corners[k] >= 0 && static_cast<std::size_t>(f.corners[k]) < np);
            }
        }
    }
}

inline void checkMesh(const TetMesh& m) {
    const std::size_t np = m.pointCount();
    UGVR_FUZZ_CHECK(m.y.size() == np && m.z.size() == np);
    for (const auto& t : m.tets)
        for (std::int32_t v : t) UGVR_FUZZ_CHECK(v >= 0 && static_cast<std::size_t>(v) < np);
    const bool point = m.association == FieldAssociation::Point;
    UGVR_FUZZ_CHECK(m.scalars.size() == (point ? np : m.tetCount()));
    // The scalars the renderer reads are finite: those of the points that tetrahedra use (a point no cell
    // uses may hold anything), or every cell's.
    for (std::size_t t = 0; t < m.tetCount(); ++t) {
        if (point) {
            for (std::int32_t v : m.tets[t]) UGVR_FUZZ_CHECK(std::isfinite(m.scalars[static_cast<std::size_t>(v)]));
        } else {
            UGVR_FUZZ_CHECK(std::isfinite(m.scalars[t]));
        }
        for (std::int32_t v : m.tets[t]) {
            const auto i = static_cast<std::size_t>(v);
            UGVR_FUZZ_CHECK(std::isfinite(m.x[i]) && std::isfinite(m.y[i]) && std::isfinite(m.z[i]));
        }
    }
    UGVR_FUZZ_CHECK(m.report.tetsOut == m.tetCount());
}

// What a surface reader promises (surface.h): matching coordinate arrays, finite coordinates, at least one
// triangle, every triangle of three distinct valid ids, and a field that is empty or one finite value per point
// that a triangle uses.
inline void checkSurface(const SurfaceMesh& m) {
    const std::size_t np = m.pointCount();
    UGVR_FUZZ_CHECK(m.y.size() == np && m.z.size() == np);
    for (std::size_t i = 0; i < np; ++i) UGVR_FUZZ_CHECK(std::isfinite(m.x[i]) && std::isfinite(m.y[i]) && std::isfinite(m.z[i]));
    UGVR_FUZZ_CHECK(m.triangleCount() > 0);
    UGVR_FUZZ_CHECK(m.pointScalars.empty() || m.pointScalars.size() == np);
    UGVR_FUZZ_CHECK(m.triangleScalars.empty());
    UGVR_FUZZ_CHECK(m.hasField() == !m.fieldName.empty());
    for (const auto& t : m.triangles) {
        for (const std::int32_t v : t) {
            UGVR_FUZZ_CHECK(v >= 0 && static_cast<std::size_t>(v) < np);
            if (!m.pointScalars.empty()) UGVR_FUZZ_CHECK(std::isfinite(m.pointScalars[static_cast<std::size_t>(v)]));
        }
        UGVR_FUZZ_CHECK(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
}

// Reads a surface with `read`, which may only throw InputError, and checks what it returns.
template <class Read>
void exerciseSurfaceReader(Read read) {
    try {
        checkSurface(read());
    } catch (const InputError&) {
    }
}

// Everything a user can do with a grid read from a file: `ugvr info`, and the mesh for every array (and for
// none, which picks the file's default or reports that a field is needed).
inline void exerciseGrid(const RawGrid& g) {
    checkGrid(g);
    (void)describeGrid(g);
    auto mesh = [&](const std::string& name, int component) {
        try {
            checkMesh(buildTetMesh(g, FieldSelection{name, component}));
        } catch (const InputError&) {
        }
    };
    mesh("", -1);
    if (!g.pointData.empty()) mesh(g.pointData.front().name, g.pointData.front().components > 1 ? 1 : -1);
    if (!g.cellData.empty()) mesh(g.cellData.front().name, -1);
}

} // namespace ugvr::fuzz
