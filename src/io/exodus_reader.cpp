// Exodus II reader (Sandia's finite-element results format, read through Debian's libexodusii): the nodes, the
// element blocks of tetrahedra, hexahedra, wedges and pyramids (higher-order blocks by their corner nodes; other
// blocks skipped and counted), the nodal variables as point data and the element variables as cell data, of one
// time step. Components named NAME_X, NAME_Y[, NAME_Z] (or NAMEX, ...) are joined into one vector NAME, as ParaView joins them.
// The side sets as the faces of their elements (RawGrid::sideSets); node sets, global variables and attributes are
// not read. Every count the library reports is checked against the file's size before anything is allocated, and
// every node index against the nodes, every side set's element against the elements and its side against the
// element's sides.
#include <exodusII.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/exodus_file.h"
#include "io/exodus_reader.h"
#include "io/exodus_sides.h"
#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using io::ExodusFile;
using io::withCommas;

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// What a block's element type becomes: a VTK cell of its first `corners` nodes (0: a block that is skipped).
struct Shape {
    std::uint8_t vtk = 0;
    int corners = 0;
};

// Exodus names a type by a word and, often, its node count: TETRA, TET4, TETRA10, HEX8, HEX27, WEDGE15,
// PYRAMID13... The corner nodes come first in every variant, in VTK's order. (HEXSHELL is a shell element.)
Shape volumeShape(const std::string& type) {
    const std::string t = upper(type);
    auto starts = [&](const char* p) { return t.rfind(p, 0) == 0; };
    if (starts("HEXSHELL")) return {};
    if (starts("TET")) return {kVtkTetra, 4};
    if (starts("HEX")) return {kVtkHexahedron, 8};
    if (starts("WEDGE")) return {kVtkWedge, 6};
    if (starts("PYRA")) return {kVtkPyramid, 5};
    return {};
}

struct Block {
    std::int64_t id = 0;
    std::string name, type;
    std::int64_t elements = 0, nodesPerElement = 0;
    Shape shape;
    std::size_t index = 0;      // 1-based, in the file's order (its arrays are named by it: connect1, ...)
    std::size_t firstCell = 0;  // of the grid, when read
    std::int64_t firstElement = 0;  // 0-based, in the file's element numbering (side sets name elements by it)
    [[nodiscard]] std::string label() const {
        return "element block " + std::to_string(id) + (name.empty() ? "" : " ('" + name + "')");
    }
};

// A variable of the grid: one name and the file's variables (1-based indices) that are its components.
struct Variable {
    std::string name;
    std::vector<int> indices;
};

// NAME_X, NAME_Y (, NAME_Z) in a row, or NAMEX, NAMEY (, NAMEZ) as VTK's Exodus writer names a vector's
// components, become one vector NAME (any case of x, y, z), as ParaView's Exodus reader joins them; every other
// name is a scalar.
std::vector<Variable> joinComponents(const std::vector<std::string>& names) {
    std::vector<Variable> out;
    auto stem = [&](std::size_t i) { return names[i].substr(0, names[i].size() - 1); };
    auto component = [&](std::size_t i, char axis, std::size_t of) {
        const std::string& n = names[i];
        return n.size() > 1 && std::toupper(static_cast<unsigned char>(n.back())) == axis && stem(i) == stem(of);
    };
    for (std::size_t i = 0; i < names.size(); ++i) {
        const int index = static_cast<int>(i) + 1;
        if (component(i, 'X', i) && i + 1 < names.size() && component(i + 1, 'Y', i)) {
            std::string name = stem(i);
            if (name.size() > 1 && name.back() == '_') name.pop_back();
            Variable v{name, {index, index + 1}};
            if (i + 2 < names.size() && component(i + 2, 'Z', i)) v.indices.push_back(index + 2);
            i += v.indices.size() - 1;
            out.push_back(std::move(v));
        } else {
            out.push_back({names[i], {index}});
        }
    }
    return out;
}

// The times of the file's steps, checked finite.
std::vector<double> readTimes(const ExodusFile& f) {
    const std::int64_t n = ex_inquire_int(f.id(), EX_INQ_TIME);
    if (n < 0) f.check(-1, "the number of time steps");
    f.checkCount(n, 4, "the time steps");
    std::vector<double> times(static_cast<std::size_t>(n));
    if (n > 0) {
        f.expectValues("time_whole", static_cast<std::uint64_t>(n), "the times of the steps");
        f.check(ex_get_all_times(f.id(), times.data()), "the times of the steps");
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k])) throw errorInFile(f.path(), "time step " + std::to_string(k) + ": its time is not finite (" + io::formatNumber(times[k]) + ")");
    }
    return times;
}

class ExodusReader {
public:
    ExodusReader(const std::string& path, const ReadOptions& options) : f_(path), options_(options) {}
    RawGrid read();

private:
    void readHeader();
    void readPoints();
    void readBlocks();
    void refuseLongElementTypes(const std::vector<std::int64_t>& ids) const;
    void readBlock(Block& b);
    void readSideSets();
    void readSideSet(std::size_t index, SideSet& set);
    [[nodiscard]] const Block& blockOfElement(std::int64_t element) const;
    [[nodiscard]] std::optional<int> chooseStep();
    void readNodalVariables(int step);
    void readElementVariables(int step);
    void addSkippedWarning();

    ExodusFile f_;
    const ReadOptions& options_;
    RawGrid grid_;
    std::int64_t dims_ = 0, nodes_ = 0, elements_ = 0, blockCount_ = 0, sideSetCount_ = 0;
    std::vector<Block> blocks_;
};

void ExodusReader::readHeader() {
    std::vector<char> title(std::max<std::size_t>(MAX_LINE_LENGTH, f_.attributeLength("", "title")) + 1, '\0');
    std::int64_t nodeSets = 0;
    f_.check(ex_get_init(f_.id(), title.data(), &dims_, &nodes_, &elements_, &blockCount_, &nodeSets, &sideSetCount_), "the header (ex_get_init)");
    if (dims_ != 3) {
        throw errorInFile(f_.path(), "a " + std::to_string(dims_) + "-D mesh (num_dim " + std::to_string(dims_) +
                                         "): ugvr renders volumes of 3-D meshes only");
    }
    f_.checkCount(nodes_, 4 * 3, "the nodes (num_nodes)");
    f_.checkCount(elements_, 4, "the elements (num_elem)");
    f_.checkCount(blockCount_, 8, "the element blocks (num_el_blk)");
    f_.checkCount(sideSetCount_, 8, "the side sets (num_side_sets)");
    if (nodes_ > std::numeric_limits<std::int32_t>::max()) {
        throw errorInFile(f_.path(), "num_nodes " + std::to_string(nodes_) + ": more nodes than the renderer indexes (2^31 - 1)");
    }
}

void ExodusReader::readPoints() {
    const auto n = static_cast<std::size_t>(nodes_);
    for (const char* c : {"coordx", "coordy", "coordz"}) f_.expectValues(c, n, "the node coordinates");
    f_.expectValues("coord", 3 * n, "the node coordinates");  // files before Exodus 4.98: one array
    std::vector<double> x(n), y(n), z(n);
    f_.check(ex_get_coord(f_.id(), x.data(), y.data(), z.data()), "the node coordinates");
    io::resizeLarge(grid_.points, 3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(z[i])) {
            throw errorInFile(f_.path(), "node " + std::to_string(i + 1) + " has a coordinate that is not finite (" + io::formatNumber(x[i]) +
                                             ", " + io::formatNumber(y[i]) + ", " + io::formatNumber(z[i]) + ")");
        }
        grid_.points[3 * i] = x[i], grid_.points[3 * i + 1] = y[i], grid_.points[3 * i + 2] = z[i];
    }
}

void ExodusReader::readBlock(Block& b) {
    const std::string what = b.label() + " (" + b.type + ", " + std::to_string(b.nodesPerElement) + " nodes per element)";
    if (b.nodesPerElement < b.shape.corners || b.nodesPerElement > 64) {
        throw errorInFile(f_.path(), what + ": a " + std::string(cellTypeName(b.shape.vtk)) + " needs " + std::to_string(b.shape.corners) +
                                         " to 64 nodes per element");
    }
    const auto total = io::checkedMul(static_cast<std::uint64_t>(b.elements), static_cast<std::uint64_t>(b.nodesPerElement));
    if (!total || *total > f_.valueBytesBound() / 4) {
        throw errorInFile(f_.path(), what + ": " + std::to_string(b.elements) + " elements declared, more than the file (" +
                                         std::to_string(f_.size()) + " bytes) can hold");
    }
    f_.expectValues("connect" + std::to_string(b.index), *total, "the connectivity of " + b.label());
    std::vector<std::int64_t> conn(*total);
    f_.check(ex_get_conn(f_.id(), EX_ELEM_BLOCK, b.id, conn.data(), nullptr, nullptr), "the connectivity of " + b.label());
    b.firstCell = grid_.cellCount();
    const auto npe = static_cast<std::size_t>(b.nodesPerElement);
    for (std::size_t e = 0; e < static_cast<std::size_t>(b.elements); ++e) {
        for (int k = 0; k < b.shape.corners; ++k) {
            const std::int64_t node = conn[e * npe + static_cast<std::size_t>(k)];
            if (node < 1 || node > nodes_) {
                throw errorInFile(f_.path(), b.label() + ", element " + std::to_string(e + 1) + ": node " + std::to_string(node) +
                                                 " out of range (the file has nodes 1 to " + std::to_string(nodes_) + ")");
            }
            grid_.connectivity.push_back(static_cast<VertexIndex>(node - 1));  // nodes_ <= INT32_MAX
        }
        grid_.offsets.push_back(static_cast<std::int64_t>(grid_.connectivity.size()));
        grid_.types.push_back(b.shape.vtk);
    }
}

// The library reads a block's element type whole into a buffer of its own of MAX_STR_LENGTH + 1 characters on
// the stack, whatever the file declares; it finds the array by the block's id, so that with repeated ids it may be
// any block's: every block's type is checked before the first is read.
void ExodusReader::refuseLongElementTypes(const std::vector<std::int64_t>& ids) const {
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::string connect = "connect" + std::to_string(i + 1);
        const std::size_t length = f_.attributeLength(connect, "elem_type");
        if (length > MAX_STR_LENGTH) {
            throw errorInFile(f_.path(), "element block " + std::to_string(ids[i]) + ": its element type (the attribute 'elem_type' of '" + connect +
                                             "') has " + std::to_string(length) + " characters, more than the Exodus library reads (" +
                                             std::to_string(MAX_STR_LENGTH) + ")");
        }
    }
}

void ExodusReader::readBlocks() {
    grid_.offsets.push_back(0);
    std::vector<std::int64_t> ids(static_cast<std::size_t>(blockCount_));
    std::vector<std::string> names;
    if (blockCount_ > 0) {
        f_.expectValues("eb_prop1", ids.size(), "the element block ids");
        f_.check(ex_get_ids(f_.id(), EX_ELEM_BLOCK, ids.data()), "the element block ids");
        names = f_.names(blockCount_, "the element block names", [&](char** p) { return ex_get_names(f_.id(), EX_ELEM_BLOCK, p); });
    }
    refuseLongElementTypes(ids);
    std::int64_t declared = 0;
    std::vector<std::string> higherOrder;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        Block b;
        b.id = ids[i];
        b.name = names[i];
        b.index = i + 1;
        std::vector<char> type(MAX_STR_LENGTH + 1, '\0');  // every block's type fits (refuseLongElementTypes)
        std::int64_t edges = 0, faces = 0, attributes = 0;
        f_.check(ex_get_block(f_.id(), EX_ELEM_BLOCK, b.id, type.data(), &b.elements, &b.nodesPerElement, &edges, &faces, &attributes),
                 "the parameters of element block " + std::to_string(b.id));
        type.back() = '\0';
        b.type = type.data();
        f_.checkCount(b.elements, 4, b.label() + ": its elements");
        b.firstElement = declared;
        declared += b.elements;
        if (declared > elements_) {
            throw errorInFile(f_.path(), "the element blocks hold more elements than the header declares (num_elem " + std::to_string(elements_) + ")");
        }
        b.shape = volumeShape(b.type);
        if (b.shape.vtk != 0 && b.elements > 0) {
            readBlock(b);
            if (b.nodesPerElement > b.shape.corners) higherOrder.push_back(std::to_string(b.id) + " (" + b.type + ")");
        }
        blocks_.push_back(std::move(b));
    }
    if (declared != elements_) {
        throw errorInFile(f_.path(), "the element blocks hold " + std::to_string(declared) + " elements, the header declares " +
                                         std::to_string(elements_) + " (num_elem)");
    }
    if (!higherOrder.empty()) {
        std::string list;
        for (const auto& s : higherOrder) list += (list.empty() ? "" : ", ") + s;
        grid_.warnings.push_back(f_.path() + ": higher-order element blocks read by their corner nodes only (linear cells): " + list);
    }
}

// The block holding `element` (0-based, in [0, elements_)): the blocks' elements follow each other in file order.
const Block& ExodusReader::blockOfElement(std::int64_t element) const {
    const auto it = std::upper_bound(blocks_.begin(), blocks_.end(), element,
                                     [](std::int64_t e, const Block& b) { return e < b.firstElement + b.elements; });
    return *it;  // readBlocks checked that the blocks hold elements_ elements
}

void ExodusReader::readSideSet(std::size_t index, SideSet& set) {
    const std::string label = "side set " + std::to_string(set.id) + (set.name.empty() ? "" : " ('" + set.name + "')");
    std::int64_t sides = 0, factors = 0;
    f_.check(ex_get_set_param(f_.id(), EX_SIDE_SET, set.id, &sides, &factors), "the parameters of " + label);
    f_.checkCount(sides, 8, label + ": its sides");
    if (sides == 0) return;
    const auto n = static_cast<std::size_t>(sides);
    f_.expectValues("elem_ss" + std::to_string(index), n, "the elements of " + label);
    f_.expectValues("side_ss" + std::to_string(index), n, "the sides of " + label);
    std::vector<std::int64_t> elems(n), sideNumbers(n);
    f_.check(ex_get_set(f_.id(), EX_SIDE_SET, set.id, elems.data(), sideNumbers.data()), "the elements and sides of " + label);
    set.faces.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::string where = label + ", entry " + std::to_string(k + 1);
        if (elems[k] < 1 || elems[k] > elements_) {
            throw errorInFile(f_.path(), where + ": element " + std::to_string(elems[k]) + " out of range (the file has elements 1 to " +
                                             std::to_string(elements_) + ")");
        }
        const Block& b = blockOfElement(elems[k] - 1);
        if (b.shape.vtk == 0) {
            ++set.skippedFaces;
            continue;
        }
        const std::optional<io::LocalFace> face = io::exodusSide(b.shape.vtk, sideNumbers[k]);
        if (!face) {
            throw errorInFile(f_.path(), where + ": side " + std::to_string(sideNumbers[k]) + " out of range (element " + std::to_string(elems[k]) +
                                             " of " + b.label() + " is a " + b.type + " with sides 1 to " +
                                             std::to_string(io::exodusSideCount(b.shape.vtk)) + ")");
        }
        SideSet::Face out;
        out.cell = static_cast<std::uint32_t>(b.firstCell + static_cast<std::size_t>(elems[k] - 1 - b.firstElement));
        const auto first = static_cast<std::size_t>(grid_.offsets[out.cell]);
        for (int c = 0; c < face->corners; ++c)
            out.corners[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(grid_.connectivity[first + static_cast<std::size_t>(face->nodes[static_cast<std::size_t>(c)])]);
        set.faces.push_back(out);
    }
}

void ExodusReader::readSideSets() {
    if (sideSetCount_ == 0) return;
    std::vector<std::int64_t> ids(static_cast<std::size_t>(sideSetCount_));
    f_.expectValues("ss_prop1", ids.size(), "the side set ids");
    f_.check(ex_get_ids(f_.id(), EX_SIDE_SET, ids.data()), "the side set ids");
    const auto names = f_.names(sideSetCount_, "the side set names", [&](char** p) { return ex_get_names(f_.id(), EX_SIDE_SET, p); });
    std::vector<std::string> skipped;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        SideSet set;
        set.id = ids[i];
        set.name = names[i];
        readSideSet(i + 1, set);
        if (set.skippedFaces > 0)
            skipped.push_back(std::to_string(set.id) + (set.name.empty() ? "" : " ('" + set.name + "')") + ": " + withCommas(set.skippedFaces));
        grid_.sideSets.push_back(std::move(set));
    }
    if (!skipped.empty()) {
        std::string list;
        for (const auto& s : skipped) list += (list.empty() ? "" : ", ") + s;
        grid_.warnings.push_back(f_.path() + ": side set faces of skipped element blocks left out (side set: faces): " + list);
    }
}

// The step to read, 1-based as the library counts (none: the file has no results). A file of several steps read
// without a choice gives its first, as ParaView opens it.
std::optional<int> ExodusReader::chooseStep() {
    const std::vector<double> times = readTimes(f_);
    if (times.empty()) return std::nullopt;
    std::size_t k = 0;
    if (options_.timeIndex) {
        if (*options_.timeIndex >= times.size()) {
            throw errorInFile(f_.path(), "--time-index " + std::to_string(*options_.timeIndex) + ": the file has " +
                                             std::to_string(times.size()) + " time steps (0 to " + std::to_string(times.size() - 1) + ")");
        }
        k = *options_.timeIndex;
    } else if (options_.time) {
        for (std::size_t i = 1; i < times.size(); ++i) {
            if (std::abs(times[i] - *options_.time) < std::abs(times[k] - *options_.time)) k = i;
        }
    } else if (times.size() > 1) {
        grid_.warnings.push_back(f_.path() + ": the file has " + std::to_string(times.size()) +
                                 " time steps; read the first (time " + io::formatNumber(times[0]) + "); --time or --time-index choose another");
    }
    return static_cast<int>(k) + 1;
}

void ExodusReader::readNodalVariables(int step) {
    int count = 0;
    f_.check(ex_get_variable_param(f_.id(), EX_NODAL, &count), "the number of nodal variables");
    if (count == 0) return;
    f_.checkCount(count, 8, "the nodal variables");
    const auto values = io::checkedMul(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(nodes_));
    if (!values || *values > f_.valueBytesBound() / 4) throw errorInFile(f_.path(), std::to_string(count) + " nodal variables: more values than the file can hold");
    const auto names = f_.names(count, "the nodal variable names", [&](char** p) { return ex_get_variable_names(f_.id(), EX_NODAL, count, p); });
    const auto n = static_cast<std::size_t>(nodes_);
    std::vector<double> buffer(n);
    for (const Variable& v : joinComponents(names)) {
        DataArray a{v.name, static_cast<int>(v.indices.size()), {}};
        io::resizeLarge(a.values, n * v.indices.size());
        for (std::size_t c = 0; c < v.indices.size(); ++c) {
            f_.check(ex_get_var(f_.id(), step, EX_NODAL, v.indices[c], 1, nodes_, buffer.data()),
                     "the values of nodal variable '" + names[static_cast<std::size_t>(v.indices[c] - 1)] + "'");
            for (std::size_t i = 0; i < n; ++i) a.values[i * v.indices.size() + c] = buffer[i];
        }
        grid_.pointData.push_back(std::move(a));
    }
}

void ExodusReader::readElementVariables(int step) {
    int count = 0;
    f_.check(ex_get_variable_param(f_.id(), EX_ELEM_BLOCK, &count), "the number of element variables");
    if (count == 0) return;
    f_.checkCount(count, 8, "the element variables");
    const auto values = io::checkedMul(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(elements_));
    if (!values || *values > f_.valueBytesBound() / 4) throw errorInFile(f_.path(), std::to_string(count) + " element variables: more values than the file can hold");
    const auto names = f_.names(count, "the element variable names", [&](char** p) { return ex_get_variable_names(f_.id(), EX_ELEM_BLOCK, count, p); });
    // Which blocks have which variables (the truth table, one row per block).
    std::vector<int> truth(blocks_.size() * static_cast<std::size_t>(count), 1);
    if (!blocks_.empty()) {
        f_.expectValues("elem_var_tab", truth.size(), "the element variable truth table");
        f_.check(ex_get_truth_table(f_.id(), EX_ELEM_BLOCK, static_cast<int>(blocks_.size()), count, truth.data()), "the element variable truth table");
    }
    const std::size_t cells = grid_.cellCount();
    for (const Variable& v : joinComponents(names)) {
        const std::size_t nc = v.indices.size();
        DataArray a{v.name, static_cast<int>(nc), std::vector<double>(cells * nc, std::nan(""))};
        std::string missing;
        for (std::size_t b = 0; b < blocks_.size(); ++b) {
            const Block& blk = blocks_[b];
            if (blk.shape.vtk == 0 || blk.elements == 0) continue;
            std::vector<double> buffer(static_cast<std::size_t>(blk.elements));
            for (std::size_t c = 0; c < nc; ++c) {
                if (truth[b * static_cast<std::size_t>(count) + static_cast<std::size_t>(v.indices[c] - 1)] == 0) {
                    if (c == 0) missing += (missing.empty() ? "" : ", ") + blk.label();
                    continue;
                }
                f_.check(ex_get_var(f_.id(), step, EX_ELEM_BLOCK, v.indices[c], blk.id, blk.elements, buffer.data()),
                         "the values of element variable '" + names[static_cast<std::size_t>(v.indices[c] - 1)] + "' on " + blk.label());
                for (std::size_t e = 0; e < buffer.size(); ++e) a.values[(blk.firstCell + e) * nc + c] = buffer[e];
            }
        }
        if (!missing.empty()) {
            grid_.warnings.push_back(f_.path() + ": element variable '" + v.name + "' is not defined on " + missing +
                                     ": those cells hold NaN (rendering it is an error unless NaN has a colour)");
        }
        grid_.cellData.push_back(std::move(a));
    }
}

void ExodusReader::addSkippedWarning() {
    std::map<std::string, std::int64_t> skipped;  // by element type
    std::int64_t total = 0;
    for (const Block& b : blocks_) {
        if (b.shape.vtk == 0 && b.elements > 0) skipped[upper(b.type)] += b.elements, total += b.elements;
    }
    if (skipped.empty()) return;
    std::string list;
    for (const auto& [type, n] : skipped) list += (list.empty() ? "" : ", ") + type + ": " + withCommas(static_cast<std::uint64_t>(n));
    grid_.warnings.push_back(f_.path() + ": skipped " + withCommas(static_cast<std::uint64_t>(total)) +
                             " elements that are not tetrahedra, hexahedra, wedges or pyramids (" + list + ")");
}

RawGrid ExodusReader::read() {
    readHeader();
    readPoints();
    readBlocks();
    readSideSets();
    if (const std::optional<int> step = chooseStep()) {
        readNodalVariables(*step);
        readElementVariables(*step);
    }
    addSkippedWarning();
    grid_.source = f_.path();
    if (grid_.pointData.size() == 1) grid_.activePointScalars = grid_.pointData[0].name;
    return std::move(grid_);
}

bool hasExodusExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".exo" || ext == ".e" || ext == ".ex2" || ext == ".exii" || ext == ".g" || ext == ".gen";
}

} // namespace

bool io::isExodusFile(const std::string& path) {
    unsigned char head[4] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    const std::size_t n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    const bool netcdf = n == 4 && head[0] == 'C' && head[1] == 'D' && head[2] == 'F' && (head[3] == 1 || head[3] == 2 || head[3] == 5);
    return netcdf || hasExodusExtension(path);
}

std::vector<double> io::exodusTimes(const std::string& path) { return readTimes(ExodusFile(path)); }

RawGrid readExodus(const std::string& path, const ReadOptions& options) {
    return io::readReportingMemory(path, [&] {
        ExodusReader reader(path, options);
        return reader.read();
    });
}

} // namespace ugvr
