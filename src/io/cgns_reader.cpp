// CGNS reader (CFD General Notation System, SIDS 3.4) through the CGNS mid-level library (Debian libcgns-dev:
// HDF5 files, and ADF files, which the library also reads). One base (the first 3-D one, or --base), every
// unstructured zone joined into one grid (the zones' points kept apart: their cells are disjoint), the volume
// elements of every Elements_t section (TETRA, PYRA, PENTA, HEXA, higher-order ones by their corners, MIXED),
// and the FlowSolution_t data at Vertex (point data) and CellCenter (cell data) of one time step or solution.
#include <cgnslib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "io/cgns_element_types.h"
#include "io/cgns_file.h"
#include "io/file_time_steps.h"
#include "io/grid_join.h"
#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using namespace io;

// A name or an index (from 0) among `names`: the name first; -1 when neither matches.
int pick(const std::string& wanted, const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == wanted) return static_cast<int>(i);
    std::uint64_t k = 0;
    if (!wanted.empty() && wanted.find_first_not_of("0123456789") == std::string::npos && parseUInt64(wanted, k) &&
        k < names.size())
        return static_cast<int>(k);
    return -1;
}

std::string quotedList(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", '" : "'") + names[i] + "' (" + std::to_string(i) + ")";
    return s.empty() ? "none" : s;
}

// The volume elements of one zone: its cells, and for each the position of its cell-centred value (the volume
// elements in element-number order, those not read included).
struct ZoneCells {
    std::vector<std::size_t> slot;
    std::uint64_t volumeElements = 0;
};

struct Section {
    int index = 0;
    std::string name;
    int type = 0;
    cgsize_t start = 0, end = 0;
};

struct Solution {
    int index = 0;
    std::string name;
    int location = 0;
};

class CgnsReader {
public:
    CgnsReader(const std::string& path, const ReadOptions& options) : f_(path), options_(options) {}
    RawGrid read();
    std::vector<double> stepTimes();

private:
    void chooseBase();
    void readTimeSteps();
    RawGrid readZone(int z);
    void readCoordinates(int z, const std::string& node, cgsize_t vertices, RawGrid& g);
    std::vector<Section> sections(int z, const std::string& node);
    ZoneCells readSections(int z, const std::string& node, cgsize_t vertices, RawGrid& g);
    void checkStored(const std::string& node, std::uint64_t want) const;
    void addElement(int type, const cgsize_t* nodes, cgsize_t vertices, cgsize_t number, const std::string& node,
                    RawGrid& g, ZoneCells& cells);
    std::vector<Solution> chooseSolutions(int z, const std::string& node);
    std::optional<std::string> stepSolution(int z, const std::string& node);
    void readSolution(int z, const std::string& zoneNode, const Solution& s, std::size_t vertices, const ZoneCells& cells, RawGrid& g);
    std::vector<double> readArrayValues(int a, const std::string& node, const std::string& name, std::uint64_t count);
    void noteSkipped(RawGrid& g) const;

    CgnsFile f_;
    const ReadOptions& options_;
    int base_ = 0;
    std::string baseNode_;
    std::vector<double> times_;  // BaseIterativeData's steps (empty: none)
    std::size_t step_ = 0;
    bool stepsUsed_ = false;     // a zone's FlowSolutionPointers chose its solution by the step
    std::map<int, std::uint64_t> skipped_, higherOrder_;  // by element type
    std::vector<std::string> warnings_;
};

void CgnsReader::chooseBase() {
    int n = 0;
    f_.check(cg_nbases(f_.fn(), &n), "/", "reading the number of bases");
    if (n < 1) throw errorInFile(f_.path(), "the file holds no CGNSBase_t");
    std::vector<std::string> names;
    std::vector<int> cellDim(static_cast<std::size_t>(n)), physDim(static_cast<std::size_t>(n));
    for (int b = 1; b <= n; ++b) {
        char name[33] = {};
        f_.check(cg_base_read(f_.fn(), b, name, &cellDim[b - 1], &physDim[b - 1]), "/", "reading base " + std::to_string(b - 1));
        names.push_back(cgnsName(name));
    }
    int k = -1;
    if (!options_.cgnsBase.empty()) {
        k = pick(options_.cgnsBase, names);
        if (k < 0) throw errorInFile(f_.path(), "--base " + options_.cgnsBase + ": no such base; the file has " + quotedList(names));
    } else {
        for (int b = 0; b < n && k < 0; ++b)
            if (cellDim[b] == 3) k = b;
        if (k < 0) k = 0;
    }
    base_ = k + 1;
    baseNode_ = "/" + names[k];
    if (physDim[k] != 3 || cellDim[k] != 3) {
        throw errorInFile(f_.path(), baseNode_ + ": cell dimension " + std::to_string(cellDim[k]) + ", physical dimension " +
                                         std::to_string(physDim[k]) + ": ugvr reads 3-D volume grids (both 3)" +
                                         (n > 1 ? "; the file's bases: " + quotedList(names) + " (--base chooses)" : ""));
    }
    if (n > 1 && options_.cgnsBase.empty()) {
        warnings_.push_back(f_.path() + ": the file has " + std::to_string(n) + " bases; read '" + names[k] + "' (--base chooses another)");
    }
}

std::vector<double> CgnsReader::readArrayValues(int a, const std::string& node, const std::string& name, std::uint64_t count) {
    std::vector<double> v(static_cast<std::size_t>(count));
    f_.check(cg_array_read_as(a, CGNS_ENUMV(RealDouble), v.data()), node + "/" + name, "reading the values");
    return v;
}

// BaseIterativeData_t: the steps' times (TimeValues, else IterationValues, else 0, 1, ...) and the step the
// options choose.
void CgnsReader::readTimeSteps() {
    char name[33] = {};
    int steps = 0;
    const int status = cg_biter_read(f_.fn(), base_, name, &steps);
    if (status == CG_NODE_NOT_FOUND) return;
    f_.check(status, baseNode_, "reading BaseIterativeData");
    const std::string node = baseNode_ + "/" + cgnsName(name);
    if (steps < 1) throw errorInFile(f_.path(), node + ": NumberOfSteps " + std::to_string(steps) + ": expected at least 1");
    f_.checkCount(static_cast<std::uint64_t>(steps), 1, node, "NumberOfSteps");
    f_.check(cg_goto(f_.fn(), base_, "BaseIterativeData_t", 1, "end"), node, "opening the node");
    int arrays = 0;
    f_.check(cg_narrays(&arrays), node, "reading the number of arrays");
    std::vector<double> times, iterations;
    for (int a = 1; a <= arrays; ++a) {
        char an[33] = {};
        CGNS_ENUMT(DataType_t) type;
        int dims = 0;
        cgsize_t dim[12] = {};
        f_.check(cg_array_info(a, an, &type, &dims, dim), node, "reading array " + std::to_string(a));
        const std::string arrayName = cgnsName(an);
        if (arrayName != "TimeValues" && arrayName != "IterationValues") continue;
        if (dims != 1 || dim[0] != steps || type == CGNS_ENUMV(Character)) {
            throw errorInFile(f_.path(), node + "/" + arrayName + ": expected " + std::to_string(steps) + " numbers (NumberOfSteps)");
        }
        (arrayName == "TimeValues" ? times : iterations) = readArrayValues(a, node, arrayName, static_cast<std::uint64_t>(steps));
    }
    if (times.empty()) times = iterations;
    if (times.empty()) {
        for (int k = 0; k < steps; ++k) times.push_back(k);
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k])) throw errorInFile(f_.path(), node + ": the time of step " + std::to_string(k) + " is not finite");
    }
    times_ = std::move(times);
    if (options_.timeIndex) {
        if (*options_.timeIndex >= times_.size()) {
            throw errorInFile(f_.path(), "--time-index " + std::to_string(*options_.timeIndex) + ": the file has " +
                                             std::to_string(times_.size()) + " time steps (0 to " + std::to_string(times_.size() - 1) + ")");
        }
        step_ = *options_.timeIndex;
    } else if (options_.time) {
        for (std::size_t k = 1; k < times_.size(); ++k)
            if (std::abs(times_[k] - *options_.time) < std::abs(times_[step_] - *options_.time)) step_ = k;
    }
}

void CgnsReader::readCoordinates(int z, const std::string& node, cgsize_t vertices, RawGrid& g) {
    int n = 0;
    f_.check(cg_ncoords(f_.fn(), base_, z, &n), node, "reading the number of coordinates");
    std::vector<std::string> names;
    for (int c = 1; c <= n; ++c) {
        char name[33] = {};
        CGNS_ENUMT(DataType_t) type;
        f_.check(cg_coord_info(f_.fn(), base_, z, c, &type, name), node + "/GridCoordinates", "reading coordinate " + std::to_string(c));
        names.push_back(cgnsName(name));
    }
    const char* const axes[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (const char* axis : axes) {
        if (std::find(names.begin(), names.end(), axis) == names.end()) {
            throw errorInFile(f_.path(), node + "/GridCoordinates: no " + axis + " (the zone has " + quotedList(names) +
                                             "): ugvr reads Cartesian coordinates");
        }
    }
    resizeLarge(g.points, 3 * static_cast<std::size_t>(vertices));
    std::vector<double> axis(static_cast<std::size_t>(vertices));
    const cgsize_t first = 1;
    for (int a = 0; a < 3; ++a) {
        f_.check(cg_coord_read(f_.fn(), base_, z, axes[a], CGNS_ENUMV(RealDouble), &first, &vertices, axis.data()),
                 node + "/GridCoordinates/" + axes[a], "reading the coordinates");
        for (std::size_t i = 0; i < axis.size(); ++i) {
            if (!std::isfinite(axis[i])) {
                throw errorInFile(f_.path(), node + "/GridCoordinates/" + axes[a] + ": the coordinate of node " +
                                                 std::to_string(i + 1) + " is not finite");
            }
            g.points[3 * i + static_cast<std::size_t>(a)] = axis[i];
        }
    }
}

std::vector<Section> CgnsReader::sections(int z, const std::string& node) {
    int n = 0;
    f_.check(cg_nsections(f_.fn(), base_, z, &n), node, "reading the number of Elements_t sections");
    std::vector<Section> list;
    for (int s = 1; s <= n; ++s) {
        char name[33] = {};
        CGNS_ENUMT(ElementType_t) type;
        Section sec;
        int boundary = 0, parents = 0;
        f_.check(cg_section_read(f_.fn(), base_, z, s, name, &type, &sec.start, &sec.end, &boundary, &parents), node,
                 "reading Elements_t section " + std::to_string(s));
        sec.index = s;
        sec.name = cgnsName(name);
        sec.type = static_cast<int>(type);
        const std::string at = node + "/" + sec.name;
        if (sec.start < 1 || sec.end < sec.start) {
            throw errorInFile(f_.path(), at + ": ElementRange " + std::to_string(sec.start) + " to " + std::to_string(sec.end) +
                                             ": expected 1 <= start <= end");
        }
        list.push_back(sec);
    }
    std::sort(list.begin(), list.end(), [](const Section& a, const Section& b) { return a.start < b.start; });
    for (std::size_t i = 1; i < list.size(); ++i) {
        if (list[i].start <= list[i - 1].end) {
            throw errorInFile(f_.path(), node + ": the ElementRanges of '" + list[i - 1].name + "' and '" + list[i].name +
                                             "' overlap: every element needs a number of its own");
        }
    }
    return list;
}

void CgnsReader::addElement(int type, const cgsize_t* nodes, cgsize_t vertices, cgsize_t number, const std::string& node,
                            RawGrid& g, ZoneCells& cells) {
    const CgnsElementKind kind = cgnsElementKind(type);
    if (!kind.volume) {
        ++skipped_[type];
        return;
    }
    const std::uint64_t slot = cells.volumeElements++;
    if (kind.vtk == 0) {
        ++skipped_[type];
        return;
    }
    if (kind.higherOrder) ++higherOrder_[type];
    for (int k = 0; k < kind.corners; ++k) {
        const cgsize_t v = nodes[kind.vtk == kVtkWedge ? kPentaToWedge[k] : k];
        if (v < 1 || v > vertices) {
            throw errorInFile(f_.path(), node + ": element " + std::to_string(number) + " (" + cg_ElementTypeName(static_cast<CGNS_ENUMT(ElementType_t)>(type)) +
                                             ") uses node " + std::to_string(v) + ", but the zone has " + withCommas(static_cast<std::uint64_t>(vertices)) +
                                             " nodes (numbered from 1)");
        }
    }
    for (int k = 0; k < kind.corners; ++k) g.connectivity.push_back(static_cast<VertexIndex>(nodes[kind.vtk == kVtkWedge ? kPentaToWedge[k] : k] - 1));
    g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
    g.types.push_back(kind.vtk);
    cells.slot.push_back(static_cast<std::size_t>(slot));
}

// The library fills the connectivity buffers with what the file holds: it must be what the section declares.
void CgnsReader::checkStored(const std::string& node, std::uint64_t want) const {
    const auto n = f_.storedValues(node);
    if (n && *n != want) {
        throw errorInFile(f_.path(), node + ": " + withCommas(*n) + " values stored, the section needs " + withCommas(want));
    }
}

ZoneCells CgnsReader::readSections(int z, const std::string& node, cgsize_t vertices, RawGrid& g) {
    ZoneCells cells;
    g.offsets.assign(1, 0);
    for (const Section& s : sections(z, node)) {
        const std::string at = node + "/" + s.name;
        const auto count = static_cast<std::uint64_t>(s.end - s.start) + 1;
        if (s.type == CGNS_ENUMV(NGON_n) || (s.type != CGNS_ENUMV(MIXED) && !cgnsElementKind(s.type).volume)) {
            skipped_[s.type] += count;  // faces, edges, nodes: boundary patches (and elements of unknown type)
            continue;
        }
        if (s.type == CGNS_ENUMV(NFACE_n)) {
            skipped_[s.type] += count;
            cells.volumeElements += count;
            continue;
        }
        f_.checkCount(count, 4, at, "elements");
        cgsize_t size = 0;
        f_.check(cg_ElementDataSize(f_.fn(), base_, z, s.index, &size), at, "reading the connectivity's size");
        const bool mixed = s.type == CGNS_ENUMV(MIXED);
        int npe = 0;
        if (!mixed) f_.check(cg_npe(static_cast<CGNS_ENUMT(ElementType_t)>(s.type), &npe), at, "the element type");
        if (size < 0 || (mixed ? static_cast<std::uint64_t>(size) < 2 * count : static_cast<std::uint64_t>(size) != count * static_cast<std::uint64_t>(npe))) {
            throw errorInFile(f_.path(), at + ": the connectivity has " + std::to_string(size) + " entries for " + withCommas(count) +
                                             " elements" + (mixed ? "" : " of " + std::to_string(npe) + " nodes"));
        }
        f_.checkCount(static_cast<std::uint64_t>(size), 4, at, "connectivity entries");
        checkStored(at + "/ElementConnectivity", static_cast<std::uint64_t>(size));
        if (mixed) checkStored(at + "/ElementStartOffset", count + 1);
        std::vector<cgsize_t> conn(static_cast<std::size_t>(size));
        if (!mixed) {
            f_.check(cg_elements_read(f_.fn(), base_, z, s.index, conn.data(), nullptr), at, "reading the connectivity");
            for (std::uint64_t e = 0; e < count; ++e)
                addElement(s.type, conn.data() + e * static_cast<std::uint64_t>(npe), vertices, s.start + static_cast<cgsize_t>(e), at, g, cells);
            continue;
        }
        std::vector<cgsize_t> offsets(static_cast<std::size_t>(count) + 1);
        f_.check(cg_poly_elements_read(f_.fn(), base_, z, s.index, conn.data(), offsets.data(), nullptr), at, "reading the connectivity");
        if (offsets[0] != 0 || offsets[count] != size) {
            throw errorInFile(f_.path(), at + ": ElementStartOffset runs from " + std::to_string(offsets[0]) + " to " +
                                             std::to_string(offsets[count]) + ", expected 0 to " + std::to_string(size));
        }
        for (std::uint64_t e = 0; e < count; ++e) {
            const cgsize_t number = s.start + static_cast<cgsize_t>(e);
            const cgsize_t begin = offsets[e], end = offsets[e + 1];
            int code = -1, n = -1;
            if (begin >= 0 && begin < end && end <= size) {
                code = static_cast<int>(conn[static_cast<std::size_t>(begin)]);
                if (code <= CGNS_ENUMV(NODE) - 1 || code >= NofValidElementTypes || code == CGNS_ENUMV(MIXED) || code == CGNS_ENUMV(NGON_n) ||
                    code == CGNS_ENUMV(NFACE_n) || cg_npe(static_cast<CGNS_ENUMT(ElementType_t)>(code), &n) != CG_OK) {
                    n = -1;
                }
            }
            if (n < 0 || end - begin != 1 + n) {
                throw errorInFile(f_.path(), at + ": element " + std::to_string(number) + ": its entries " + std::to_string(begin) + " to " +
                                                 std::to_string(end) + " do not hold an element type and its nodes" +
                                                 (code >= 0 ? " (type code " + std::to_string(code) + ")" : ""));
            }
            addElement(code, conn.data() + begin + 1, vertices, number, at, g, cells);
        }
    }
    return cells;
}

// The solution of step `step_` named by ZoneIterativeData's FlowSolutionPointers; nullopt without them.
std::optional<std::string> CgnsReader::stepSolution(int z, const std::string& node) {
    if (times_.empty()) return std::nullopt;
    char name[33] = {};
    const int status = cg_ziter_read(f_.fn(), base_, z, name);
    if (status == CG_NODE_NOT_FOUND) return std::nullopt;
    f_.check(status, node, "reading ZoneIterativeData");
    const std::string at = node + "/" + cgnsName(name);
    f_.check(cg_goto(f_.fn(), base_, "Zone_t", z, "ZoneIterativeData_t", 1, "end"), at, "opening the node");
    int arrays = 0;
    f_.check(cg_narrays(&arrays), at, "reading the number of arrays");
    for (int a = 1; a <= arrays; ++a) {
        char an[33] = {};
        CGNS_ENUMT(DataType_t) type;
        int dims = 0;
        cgsize_t dim[12] = {};
        f_.check(cg_array_info(a, an, &type, &dims, dim), at, "reading array " + std::to_string(a));
        if (cgnsName(an) != "FlowSolutionPointers") continue;
        if (type != CGNS_ENUMV(Character) || dims != 2 || dim[0] != 32 || dim[1] != static_cast<cgsize_t>(times_.size())) {
            throw errorInFile(f_.path(), at + "/FlowSolutionPointers: expected " + std::to_string(times_.size()) +
                                             " names of 32 characters (NumberOfSteps)");
        }
        std::vector<char> names(32 * times_.size());
        f_.check(cg_array_read(a, names.data()), at + "/FlowSolutionPointers", "reading the names");
        return cgnsName(names.data() + 32 * step_);
    }
    return std::nullopt;
}

std::vector<Solution> CgnsReader::chooseSolutions(int z, const std::string& node) {
    int n = 0;
    f_.check(cg_nsols(f_.fn(), base_, z, &n), node, "reading the number of FlowSolution_t nodes");
    std::vector<Solution> all;
    std::vector<std::string> names;
    for (int s = 1; s <= n; ++s) {
        char name[33] = {};
        CGNS_ENUMT(GridLocation_t) location;
        f_.check(cg_sol_info(f_.fn(), base_, z, s, name, &location), node, "reading FlowSolution_t " + std::to_string(s - 1));
        all.push_back({s, cgnsName(name), static_cast<int>(location)});
        names.push_back(all.back().name);
    }
    if (!options_.cgnsSolution.empty()) {
        const int k = pick(options_.cgnsSolution, names);
        if (k < 0) throw errorInFile(f_.path(), node + ": --solution " + options_.cgnsSolution + ": no such FlowSolution_t; the zone has " + quotedList(names));
        return {all[static_cast<std::size_t>(k)]};
    }
    if (const auto pointer = stepSolution(z, node)) {
        stepsUsed_ = true;
        if (pointer->empty() || *pointer == "Null") return {};
        const int k = pick(*pointer, names);
        if (k < 0 || names[static_cast<std::size_t>(k)] != *pointer) {
            throw errorInFile(f_.path(), node + ": FlowSolutionPointers names '" + *pointer + "' for step " + std::to_string(step_) +
                                             ", which the zone does not have (it has " + quotedList(names) + ")");
        }
        return {all[static_cast<std::size_t>(k)]};
    }
    std::vector<Solution> chosen;
    for (const int location : {CGNS_ENUMV(Vertex), CGNS_ENUMV(CellCenter)}) {
        const auto it = std::find_if(all.begin(), all.end(), [&](const Solution& s) { return s.location == location; });
        if (it != all.end()) chosen.push_back(*it);
    }
    if (chosen.size() < all.size()) {
        std::string read;
        for (const Solution& s : chosen) read += (read.empty() ? "'" : ", '") + s.name + "'";
        warnings_.push_back(f_.path() + ": " + node + " has " + std::to_string(all.size()) + " FlowSolution_t nodes (" + quotedList(names) +
                            "); read " + (read.empty() ? std::string("none") : read) + " (--solution NAME or INDEX chooses one)");
    }
    return chosen;
}

// Field names ending in X, Y and Z (VelocityX, VelocityY, VelocityZ) become one 3-component array (Velocity).
void joinVectors(std::vector<DataArray>& arrays, std::size_t from) {
    for (std::size_t i = from; i < arrays.size(); ++i) {
        const std::string x = arrays[i].name;
        if (x.size() < 2 || x.back() != 'X' || arrays[i].components != 1) continue;
        const std::string stem = x.substr(0, x.size() - 1);
        auto find = [&](const std::string& name) {
            return std::find_if(arrays.begin() + static_cast<std::ptrdiff_t>(from), arrays.end(),
                                [&](const DataArray& a) { return a.name == name && a.components == 1; });
        };
        auto y = find(stem + "Y"), zz = find(stem + "Z");
        if (y == arrays.end() || zz == arrays.end() || find(stem) != arrays.end()) continue;
        DataArray v{stem, 3, std::vector<double>(3 * arrays[i].values.size())};
        for (std::size_t t = 0; t < arrays[i].values.size(); ++t) {
            v.values[3 * t] = arrays[i].values[t];
            v.values[3 * t + 1] = y->values[t];
            v.values[3 * t + 2] = zz->values[t];
        }
        arrays[i] = std::move(v);
        const std::string yName = y->name, zName = zz->name;
        std::erase_if(arrays, [&](const DataArray& a) { return a.name == yName || a.name == zName; });
        i = from - 1;  // the components may have stood before the vector: look again from the start
    }
}

void CgnsReader::readSolution(int z, const std::string& zoneNode, const Solution& s, std::size_t vertices, const ZoneCells& cells, RawGrid& g) {
    const std::string at = zoneNode + "/" + s.name;
    const bool vertex = s.location == CGNS_ENUMV(Vertex);
    if (!vertex && s.location != CGNS_ENUMV(CellCenter)) {
        throw errorInFile(f_.path(), at + ": GridLocation " + cg_GridLocationName(static_cast<CGNS_ENUMT(GridLocation_t)>(s.location)) +
                                         ": ugvr reads solutions at Vertex or CellCenter");
    }
    CGNS_ENUMT(PointSetType_t) setType;
    cgsize_t points = 0;
    f_.check(cg_sol_ptset_info(f_.fn(), base_, z, s.index, &setType, &points), at, "reading the point set");
    if (points > 0) throw errorInFile(f_.path(), at + ": a solution on a point set (part of the zone): ugvr reads solutions of the whole zone");
    int rind[2] = {0, 0};
    f_.check(cg_goto(f_.fn(), base_, "Zone_t", z, "FlowSolution_t", s.index, "end"), at, "opening the node");
    const int rindStatus = cg_rind_read(rind);
    if (rindStatus != CG_NODE_NOT_FOUND) f_.check(rindStatus, at, "reading Rind");
    const std::uint64_t want = vertex ? vertices : cells.volumeElements;
    int dims = 0;
    cgsize_t dim[12] = {};
    f_.check(cg_sol_size(f_.fn(), base_, z, s.index, &dims, dim), at, "reading the size");
    if (rind[0] != 0 || rind[1] != 0 || dims != 1 || static_cast<std::uint64_t>(dim[0]) != want) {
        throw errorInFile(f_.path(), at + ": " + (dims == 1 ? withCommas(static_cast<std::uint64_t>(dim[0])) : std::string("a multi-dimensional array of")) +
                                         " values (rind " + std::to_string(rind[0]) + ", " + std::to_string(rind[1]) + "); the zone has " +
                                         withCommas(want) + (vertex ? " vertices" : " volume elements"));
    }
    int n = 0;
    f_.check(cg_nfields(f_.fn(), base_, z, s.index, &n), at, "reading the number of fields");
    auto& arrays = vertex ? g.pointData : g.cellData;
    const std::size_t first = arrays.size();
    const cgsize_t one = 1, last = static_cast<cgsize_t>(want);
    std::vector<double> values(static_cast<std::size_t>(want));
    for (int k = 1; k <= n; ++k) {
        char name[33] = {};
        CGNS_ENUMT(DataType_t) type;
        f_.check(cg_field_info(f_.fn(), base_, z, s.index, k, &type, name), at, "reading field " + std::to_string(k - 1));
        const std::string field = cgnsName(name);
        if (type == CGNS_ENUMV(Character)) {
            warnings_.push_back(f_.path() + ": " + at + "/" + field + ": a character array, skipped");
            continue;
        }
        if (std::any_of(arrays.begin(), arrays.end(), [&](const DataArray& a) { return a.name == field; })) {
            warnings_.push_back(f_.path() + ": " + at + "/" + field + ": an array of that name was read already, skipped");
            continue;
        }
        if (want > 0) {
            f_.check(cg_field_read(f_.fn(), base_, z, s.index, field.c_str(), CGNS_ENUMV(RealDouble), &one, &last, values.data()),
                     at + "/" + field, "reading the values");
        }
        DataArray a{field, 1, {}};
        if (vertex) {
            a.values = values;
        } else {
            a.values.resize(cells.slot.size());
            for (std::size_t c = 0; c < cells.slot.size(); ++c) a.values[c] = values[cells.slot[c]];
        }
        arrays.push_back(std::move(a));
    }
    joinVectors(arrays, first);
}

RawGrid CgnsReader::readZone(int z) {
    char name[33] = {};
    cgsize_t size[9] = {};
    f_.check(cg_zone_read(f_.fn(), base_, z, name, size), baseNode_, "reading zone " + std::to_string(z - 1));
    const std::string node = baseNode_ + "/" + cgnsName(name);
    CGNS_ENUMT(ZoneType_t) type;
    f_.check(cg_zone_type(f_.fn(), base_, z, &type), node, "reading the zone type");
    if (type != CGNS_ENUMV(Unstructured)) {
        throw errorInFile(f_.path(), node + ": a " + std::string(type == CGNS_ENUMV(Structured) ? "structured" : "zone of unknown type") +
                                         " zone: ugvr reads unstructured zones only");
    }
    const cgsize_t vertices = size[0];
    if (vertices < 1) throw errorInFile(f_.path(), node + ": the zone has " + std::to_string(vertices) + " vertices");
    f_.checkCount(static_cast<std::uint64_t>(vertices), 3 * 4, node, "vertices");
    if (const std::string beyond = beyondIndexLimits(static_cast<std::uint64_t>(vertices), 0); !beyond.empty()) {
        throw errorInFile(f_.path(), node + ": " + beyond);
    }
    RawGrid g;
    g.source = f_.path();
    readCoordinates(z, node, vertices, g);
    const ZoneCells cells = readSections(z, node, vertices, g);
    for (const Solution& s : chooseSolutions(z, node)) readSolution(z, node, s, static_cast<std::size_t>(vertices), cells, g);
    return g;
}

bool sameKind(const DataArray& a, const DataArray& b) { return a.name == b.name && a.components == b.components; }

// Zones are joined with the arrays every zone has (in the first zone's order); the others are dropped, with a warning.
void keepCommonArrays(std::vector<RawGrid>& zones, std::vector<std::string>& warnings, const std::string& path) {
    for (const bool points : {true, false}) {
        auto arraysOf = [&](RawGrid& g) -> std::vector<DataArray>& { return points ? g.pointData : g.cellData; };
        std::vector<DataArray> common;
        for (const DataArray& a : arraysOf(zones[0])) {
            bool everywhere = true;
            for (RawGrid& g : zones) {
                auto& list = arraysOf(g);
                everywhere = everywhere && std::any_of(list.begin(), list.end(), [&](const DataArray& b) { return sameKind(a, b); });
            }
            if (everywhere) common.push_back({a.name, a.components, {}});
        }
        std::string dropped;
        for (RawGrid& g : zones) {
            auto& list = arraysOf(g);
            for (const DataArray& a : list) {
                const bool kept = std::any_of(common.begin(), common.end(), [&](const DataArray& c) { return sameKind(a, c); });
                if (!kept && dropped.find("'" + a.name + "'") == std::string::npos) dropped += (dropped.empty() ? "'" : ", '") + a.name + "'";
            }
            std::vector<DataArray> kept;
            for (const DataArray& c : common) {
                kept.push_back(std::move(*std::find_if(list.begin(), list.end(), [&](const DataArray& b) { return sameKind(c, b); })));
            }
            list = std::move(kept);
        }
        if (!dropped.empty()) {
            warnings.push_back(path + ": " + (points ? "point" : "cell") + " data not in every zone, not read: " + dropped);
        }
    }
}

void CgnsReader::noteSkipped(RawGrid& g) const {
    auto list = [](const std::map<int, std::uint64_t>& byType, std::uint64_t& total) {
        std::string s;
        for (const auto& [type, n] : byType) {
            total += n;
            const char* name = type >= 0 && type < NofValidElementTypes ? cg_ElementTypeName(static_cast<CGNS_ENUMT(ElementType_t)>(type)) : "unknown";
            s += (s.empty() ? "" : ", ") + std::string(name) + ": " + withCommas(n);
        }
        return s;
    };
    std::uint64_t total = 0;
    if (!skipped_.empty()) {
        const std::string s = list(skipped_, total);
        g.warnings.push_back(f_.path() + ": skipped " + withCommas(total) + " elements that are not volume cells ugvr reads "
                             "(surface and line elements are boundary patches; polyhedra are not read): " + s);
    }
    total = 0;
    if (!higherOrder_.empty()) {
        const std::string s = list(higherOrder_, total);
        g.warnings.push_back(f_.path() + ": read " + withCommas(total) + " higher-order elements by their corner nodes: " + s);
    }
}

// The steps' times when they choose the zones' solutions (FlowSolutionPointers in some zone, no --solution);
// else none: every step would read the same solution.
std::vector<double> CgnsReader::stepTimes() {
    chooseBase();
    readTimeSteps();
    if (times_.size() < 2 || !options_.cgnsSolution.empty()) return {};
    int n = 0;
    f_.check(cg_nzones(f_.fn(), base_, &n), baseNode_, "reading the number of zones");
    for (int z = 1; z <= n; ++z) {
        char name[33] = {};
        cgsize_t size[9] = {};
        f_.check(cg_zone_read(f_.fn(), base_, z, name, size), baseNode_, "reading zone " + std::to_string(z - 1));
        if (stepSolution(z, baseNode_ + "/" + cgnsName(name))) return times_;
    }
    return {};
}

RawGrid CgnsReader::read() {
    chooseBase();
    readTimeSteps();
    int n = 0;
    f_.check(cg_nzones(f_.fn(), base_, &n), baseNode_, "reading the number of zones");
    if (n < 1) throw errorInFile(f_.path(), baseNode_ + ": the base holds no zone");
    std::vector<RawGrid> zones;
    for (int z = 1; z <= n; ++z) zones.push_back(readZone(z));
    keepCommonArrays(zones, warnings_, f_.path());
    const bool several = zones.size() > 1;
    RawGrid g = joinGrids(std::move(zones));  // pieces: the zones
    g.source = f_.path();
    if (several && options_.mergePoints) mergeEqualPoints(g);
    if (times_.size() > 1 && stepsUsed_ && !options_.time && !options_.timeIndex) {
        g.warnings.push_back(f_.path() + ": the file has " + std::to_string(times_.size()) + " time steps; read step " + std::to_string(step_) +
                             " (time " + formatNumber(times_[step_]) + "); --time or --time-index choose another");
    }
    for (auto& w : warnings_) g.warnings.push_back(std::move(w));
    for (const std::string& w : f_.libraryWarnings()) g.warnings.push_back(f_.path() + ": the CGNS library warns: " + w);
    noteSkipped(g);
    if (g.pointData.size() == 1) g.activePointScalars = g.pointData[0].name;
    return g;
}

} // namespace

std::vector<double> io::cgnsTimes(const std::string& path, const ReadOptions& options) {
    const std::lock_guard<std::mutex> lock(cgnsLibraryMutex());
    CgnsReader reader(path, options);
    return reader.stepTimes();
}

RawGrid readCgns(const std::string& path, const ReadOptions& options) {
    return readReportingMemory(path, [&] {
        const std::lock_guard<std::mutex> lock(cgnsLibraryMutex());
        CgnsReader reader(path, options);
        return reader.read();
    });
}

} // namespace ugvr
