// See cgns_writer.h.
#include "cgns_writer.h"

#include <cgnslib.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>

namespace ugvr::test {

namespace {

void ok(int status, const char* what) {
    if (status != CG_OK) throw std::runtime_error(std::string("writing CGNS: ") + what + ": " + cg_get_error());
}

// The CGNS element of a VTK cell (0: not written) and the order of its nodes.
CGNS_ENUMT(ElementType_t) cgnsType(int vtk, std::vector<int>& order) {
    switch (vtk) {
    case kVtkTetra: order = {0, 1, 2, 3}; return CGNS_ENUMV(TETRA_4);
    case kVtkPyramid: order = {0, 1, 2, 3, 4}; return CGNS_ENUMV(PYRA_5);
    case kVtkWedge: order = {0, 2, 1, 3, 5, 4}; return CGNS_ENUMV(PENTA_6);
    case kVtkHexahedron: order = {0, 1, 2, 3, 4, 5, 6, 7}; return CGNS_ENUMV(HEXA_8);
    case kVtkVoxel: order = {0, 1, 3, 2, 4, 5, 7, 6}; return CGNS_ENUMV(HEXA_8);
    case kVtkTriangle: order = {0, 1, 2}; return CGNS_ENUMV(TRI_3);
    case kVtkQuad: order = {0, 1, 2, 3}; return CGNS_ENUMV(QUAD_4);
    default: return CGNS_ENUMV(ElementTypeNull);
    }
}

bool isVolume(CGNS_ENUMT(ElementType_t) t) { return t != CGNS_ENUMV(TRI_3) && t != CGNS_ENUMV(QUAD_4); }

// One zone: its points (the grid's, renumbered from 1 in order of first use) and its elements.
struct Zone {
    std::vector<std::int64_t> points;  // grid point of each zone node
    std::vector<double> extra;         // x y z of added mid-edge nodes
    struct Element {
        CGNS_ENUMT(ElementType_t) type;
        std::vector<cgsize_t> nodes;
        std::size_t cell;
    };
    std::vector<Element> elements;
};

Zone makeZone(const RawGrid& g, std::size_t first, std::size_t last, bool higherOrder) {
    Zone z;
    std::map<std::int64_t, cgsize_t> id;
    auto node = [&](std::int64_t p) {
        auto [it, added] = id.emplace(p, static_cast<cgsize_t>(z.points.size() + 1));
        if (added) z.points.push_back(p);
        return it->second;
    };
    for (std::size_t c = first; c < last; ++c) {
        std::vector<int> order;
        CGNS_ENUMT(ElementType_t) t = cgnsType(g.types[c], order);
        if (t == CGNS_ENUMV(ElementTypeNull)) continue;
        Zone::Element e{t, {}, c};
        for (int k : order) e.nodes.push_back(node(g.connectivity[static_cast<std::size_t>(g.offsets[c]) + static_cast<std::size_t>(k)]));
        z.elements.push_back(std::move(e));
    }
    if (higherOrder) {  // mid-edge nodes after all corner nodes (numbered once the corners are known)
        for (auto& e : z.elements) {
            if (e.type != CGNS_ENUMV(TETRA_4)) continue;
            static const int edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
            const auto corners = e.nodes;
            for (const auto& ed : edges) {
                const std::int64_t a = z.points[static_cast<std::size_t>(corners[ed[0]] - 1)], b = z.points[static_cast<std::size_t>(corners[ed[1]] - 1)];
                for (int d = 0; d < 3; ++d) z.extra.push_back((g.points[3 * a + d] + g.points[3 * b + d]) / 2);
                e.nodes.push_back(static_cast<cgsize_t>(z.points.size() + z.extra.size() / 3));
            }
            e.type = CGNS_ENUMV(TETRA_10);
        }
    }
    return z;
}

void writeSections(int fn, int B, int Z, const Zone& z, const CgnsWriteOptions& o) {
    int S = 0;
    cgsize_t number = 1;
    if (o.mixed) {
        std::vector<cgsize_t> conn, offsets{0};
        for (const auto& e : z.elements) {
            conn.push_back(e.type);
            conn.insert(conn.end(), e.nodes.begin(), e.nodes.end());
            offsets.push_back(static_cast<cgsize_t>(conn.size()));
        }
        ok(cg_poly_section_write(fn, B, Z, "Mixed", CGNS_ENUMV(MIXED), 1, static_cast<cgsize_t>(z.elements.size()), 0, conn.data(),
                                 offsets.data(), &S), "MIXED section");
        return;
    }
    // One section per type, boundary types first when asked (their numbers come before the volume elements').
    std::vector<CGNS_ENUMT(ElementType_t)> types;
    for (const auto& e : z.elements)
        if (std::find(types.begin(), types.end(), e.type) == types.end()) types.push_back(e.type);
    if (o.boundaryFirst) std::stable_partition(types.begin(), types.end(), [](auto t) { return !isVolume(t); });
    for (const auto t : types) {
        std::vector<cgsize_t> conn;
        cgsize_t n = 0;
        for (const auto& e : z.elements) {
            if (e.type != t) continue;
            conn.insert(conn.end(), e.nodes.begin(), e.nodes.end());
            ++n;
        }
        const std::string name = std::string("Elements_") + cg_ElementTypeName(t);
        ok(cg_section_write(fn, B, Z, name.c_str(), t, number, number + n - 1, 0, conn.data(), &S), "section");
        number += n;
    }
}

// The order in which the zone's volume elements are numbered (the cell-centred values' order).
std::vector<std::size_t> volumeOrder(const Zone& z, const CgnsWriteOptions& o) {
    std::vector<std::size_t> cells;
    if (o.mixed) {
        for (const auto& e : z.elements)
            if (isVolume(e.type)) cells.push_back(e.cell);
        return cells;
    }
    std::vector<CGNS_ENUMT(ElementType_t)> types;
    for (const auto& e : z.elements)
        if (isVolume(e.type) && std::find(types.begin(), types.end(), e.type) == types.end()) types.push_back(e.type);
    for (const auto t : types)
        for (const auto& e : z.elements)
            if (e.type == t) cells.push_back(e.cell);
    return cells;
}

void writeFields(int fn, int B, int Z, int S, const std::vector<DataArray>& arrays, const std::vector<std::int64_t>& tuples,
                 std::size_t extra, double scale, double shift) {
    for (const DataArray& a : arrays) {
        if (a.components != 1 && a.components != 3) continue;
        for (int c = 0; c < a.components; ++c) {
            std::vector<double> v;
            for (const std::int64_t t : tuples) v.push_back(a.values[static_cast<std::size_t>(t) * a.components + c] * scale + shift);
            v.resize(v.size() + extra, 0.0);
            const std::string name = a.components == 1 ? a.name : a.name + "XYZ"[c];
            int F = 0;
            ok(cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), name.c_str(), v.data(), &F), "field");
        }
    }
}

void writeTimeSteps(int fn, int B, int Z, const Zone& z, const RawGrid& g, const CgnsWriteOptions& o) {
    std::vector<char> pointers(32 * o.times.size(), ' ');
    for (std::size_t k = 0; k < o.times.size(); ++k) {
        const std::string name = "FlowSolution" + std::to_string(k + 1);
        int S = 0;
        ok(cg_sol_write(fn, B, Z, name.c_str(), CGNS_ENUMV(Vertex), &S), "time step solution");
        writeFields(fn, B, Z, S, g.pointData, z.points, z.extra.size() / 3, 1.0, 0.5 * static_cast<double>(k));
        std::memcpy(pointers.data() + 32 * k, name.data(), name.size());
    }
    ok(cg_ziter_write(fn, B, Z, "ZoneIterativeData"), "ZoneIterativeData");
    ok(cg_goto(fn, B, "Zone_t", Z, "ZoneIterativeData_t", 1, "end"), "goto ZoneIterativeData");
    const cgsize_t dims[2] = {32, static_cast<cgsize_t>(o.times.size())};
    ok(cg_array_write("FlowSolutionPointers", CGNS_ENUMV(Character), 2, dims, pointers.data()), "FlowSolutionPointers");
}

} // namespace

void writeCgns(const RawGrid& g, const std::string& path, const CgnsWriteOptions& o) {
    ok(cg_set_file_type(o.adf ? CG_FILE_ADF : CG_FILE_HDF5), "file type");
    int fn = 0, B = 0;
    ok(cg_open(path.c_str(), CG_MODE_WRITE, &fn), "open");
    ok(cg_base_write(fn, "Base", 3, 3, &B), "base");
    if (!o.times.empty()) {
        ok(cg_simulation_type_write(fn, B, CGNS_ENUMV(TimeAccurate)), "simulation type");
        ok(cg_biter_write(fn, B, "TimeIterValues", static_cast<int>(o.times.size())), "BaseIterativeData");
        ok(cg_goto(fn, B, "BaseIterativeData_t", 1, "end"), "goto BaseIterativeData");
        const cgsize_t n = static_cast<cgsize_t>(o.times.size());
        ok(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &n, o.times.data()), "TimeValues");
    }
    const std::size_t cells = g.cellCount();
    for (int zi = 0; zi < o.zones; ++zi) {
        const Zone z = makeZone(g, cells * zi / o.zones, cells * (zi + 1) / o.zones, o.higherOrder);
        const std::vector<std::size_t> volume = volumeOrder(z, o);
        const std::size_t nodes = z.points.size() + z.extra.size() / 3;
        cgsize_t size[3] = {static_cast<cgsize_t>(nodes), static_cast<cgsize_t>(volume.size()), 0};
        int Z = 0, C = 0;
        ok(cg_zone_write(fn, B, ("Zone" + std::to_string(zi + 1)).c_str(), size, CGNS_ENUMV(Unstructured), &Z), "zone");
        for (int d = 0; d < 3; ++d) {
            std::vector<double> x;
            for (const std::int64_t p : z.points) x.push_back(g.points[3 * static_cast<std::size_t>(p) + d]);
            for (std::size_t e = 0; e < z.extra.size() / 3; ++e) x.push_back(z.extra[3 * e + d]);
            const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
            ok(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), names[d], x.data(), &C), "coordinates");
        }
        writeSections(fn, B, Z, z, o);
        if (!o.times.empty()) {
            writeTimeSteps(fn, B, Z, z, g, o);
            continue;
        }
        int S = 0;
        if (!g.pointData.empty()) {
            ok(cg_sol_write(fn, B, Z, "FlowSolution", CGNS_ENUMV(Vertex), &S), "solution");
            writeFields(fn, B, Z, S, g.pointData, z.points, z.extra.size() / 3, 1.0, 0.0);
        }
        if (!g.cellData.empty()) {
            ok(cg_sol_write(fn, B, Z, "FlowSolutionCC", CGNS_ENUMV(CellCenter), &S), "cell-centred solution");
            std::vector<std::int64_t> tuples(volume.begin(), volume.end());
            writeFields(fn, B, Z, S, g.cellData, tuples, 0, 1.0, 0.0);
        }
        if (o.secondSolution) {
            ok(cg_sol_write(fn, B, Z, "Doubled", CGNS_ENUMV(Vertex), &S), "second solution");
            writeFields(fn, B, Z, S, g.pointData, z.points, z.extra.size() / 3, 2.0, 0.0);
        }
    }
    ok(cg_close(fn), "close");
}

} // namespace ugvr::test
