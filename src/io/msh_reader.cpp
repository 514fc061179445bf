// Gmsh .msh reader, versions 2.2 and 4.1, ASCII and binary (gmsh.info, "MSH file format"). Read: $MeshFormat,
// $Nodes, $Elements (tetrahedra, hexahedra, prisms, pyramids; other elements skipped and counted), $NodeData and
// $ElementData (one time step: the last, or the one ReadOptions picks), $PhysicalNames (checked, not used).
// Other sections are skipped up to their $End line, as Gmsh does. Written here rather than through libgmsh,
// which would bring the whole mesher (OpenCASCADE, FLTK, ...) for a file format of a few sections.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "io/io_common.h"
#include "io/msh_cursor.h"
#include "io/msh_tags.h"
#include "io/file_time_steps.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using namespace io;

struct GmshType {
    int nodes = 0;             // 0: a type this reader does not know
    std::uint8_t vtk = 0;      // the VTK cell it becomes, 0: skipped
    const char* name = "";
};

// Gmsh element types 1..31 and the two high-order hexahedra Gmsh writes by default (92, 93): their node counts,
// so that other elements can be skipped in binary files too.
GmshType gmshType(std::int64_t t) {
    static const GmshType table[] = {
        {},
        {2, 0, "2-node line"},          {3, 0, "3-node triangle"},       {4, 0, "4-node quadrangle"},
        {4, kVtkTetra, "tetrahedron"},  {8, kVtkHexahedron, "hexahedron"}, {6, kVtkWedge, "prism"},
        {5, kVtkPyramid, "pyramid"},    {3, 0, "3-node line"},           {6, 0, "6-node triangle"},
        {9, 0, "9-node quadrangle"},    {10, 0, "10-node tetrahedron"},  {27, 0, "27-node hexahedron"},
        {18, 0, "18-node prism"},       {14, 0, "14-node pyramid"},      {1, 0, "point"},
        {8, 0, "8-node quadrangle"},    {20, 0, "20-node hexahedron"},   {15, 0, "15-node prism"},
        {13, 0, "13-node pyramid"},     {9, 0, "9-node triangle"},       {10, 0, "10-node triangle"},
        {12, 0, "12-node triangle"},    {15, 0, "15-node triangle"},     {15, 0, "15-node triangle"},
        {21, 0, "21-node triangle"},    {4, 0, "4-node line"},           {5, 0, "5-node line"},
        {6, 0, "6-node line"},          {20, 0, "20-node tetrahedron"},  {35, 0, "35-node tetrahedron"},
        {56, 0, "56-node tetrahedron"},
    };
    if (t >= 1 && t < static_cast<std::int64_t>(std::size(table))) return table[t];
    if (t == 92) return {64, 0, "64-node hexahedron"};
    if (t == 93) return {125, 0, "125-node hexahedron"};
    return {};
}

// Gmsh's prism has its first triangle turning towards the second; VTK's wedge the other way.
constexpr int kPrismToWedge[6] = {0, 2, 1, 3, 5, 4};

// A $NodeData or $ElementData section, found by the first pass; its records are read once the step is chosen.
struct DataSection {
    bool elements = false;
    std::string name;
    double time = 0;
    std::int64_t step = 0;
    std::uint64_t components = 1, entities = 0;
    std::size_t header = 0, records = 0;  // positions of the section and of its first record
};

class MshReader {
public:
    MshReader(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options)
        : c_(bytes, name), name_(name), options_(options) {}
    RawGrid read();
    std::vector<double> stepTimes();

private:
    void readSections();
    [[nodiscard]] std::vector<std::pair<std::int64_t, double>> steps() const;
    void readFormat();
    void readPhysicalNames();
    void readNodes();
    void readNodeBlock(int dim, bool parametric, std::uint64_t n);
    void readBinaryNodeBlock(std::uint64_t values, std::uint64_t n);
    void readElements();
    void readBinaryElementBlock(std::int64_t type, const GmshType& t, std::uint64_t n);
    void readElement(std::int64_t type, std::uint64_t tag, std::span<const std::uint64_t> nodes, std::size_t at);
    void readDataHeader(bool elements, std::size_t header);
    void readDataRecords(const DataSection& s, DataArray& into);
    std::vector<std::size_t> chooseStep(std::string& note) const;
    void checkCount(std::uint64_t n, std::uint64_t minBytes, const std::string& what) const;
    [[nodiscard]] std::uint64_t tagSize() const { return version4_ ? sizeT_ : 4; }
    std::uint64_t binaryTag(const std::string& what) { return version4_ ? c_.size(sizeT_, what) : static_cast<std::uint32_t>(c_.int32(what)); }
    std::uint64_t readTag(const std::string& what);

    MshCursor c_;
    const std::string& name_;
    const ReadOptions& options_;
    bool version4_ = false;
    std::size_t sizeT_ = 8;
    bool haveNodes_ = false, haveElements_ = false;
    RawGrid grid_;
    TagMap nodes_, elements_;  // tag -> point index; tag -> cell index (-1: a skipped element)
    std::map<std::int64_t, std::uint64_t> skipped_;  // by Gmsh type
    std::vector<DataSection> data_;
};

void MshReader::checkCount(std::uint64_t n, std::uint64_t minBytes, const std::string& what) const {
    if (n > c_.remaining() / minBytes) {
        throw c_.error(what + ": " + std::to_string(n) + " declared, far more than the rest of the file (" +
                       std::to_string(c_.remaining()) + " bytes) can hold");
    }
}

std::uint64_t MshReader::readTag(const std::string& what) {
    const std::size_t at = c_.pos();
    const std::uint64_t t = c_.binary() ? binaryTag(what) : c_.count(what);
    if (t == 0 || (!version4_ && c_.binary() && t > INT32_MAX)) throw c_.errorAtPos(at, what + " " + std::to_string(t) + ": tags start at 1");
    return t;
}

void MshReader::readFormat() {
    const std::size_t at = c_.pos();
    const std::string_view version = c_.token("the version number");
    if (version == "4.1") {
        version4_ = true;
    } else if (version == "2.2" || version == "2.1" || version == "2" || version == "2.0") {
        version4_ = false;
    } else if (version == "4" || version == "4.0") {
        throw c_.errorAtPos(at, "MSH 4.0 is not supported: re-save the mesh as MSH 4.1 or 2.2 (Gmsh: -format msh41)");
    } else {
        throw c_.errorAtPos(at, "unsupported MSH version " + quotedToken(version) + ": ugvr reads MSH 2.2 and 4.1");
    }
    const std::size_t typeAt = c_.pos();
    const std::int64_t fileType = c_.integer("the file type");
    const std::int64_t dataSize = c_.integer("the data size");
    if (fileType != 0 && fileType != 1) throw c_.errorAtPos(typeAt, "file type " + std::to_string(fileType) + ": expected 0 (ASCII) or 1 (binary)");
    if (version4_ ? (dataSize != 4 && dataSize != 8) : dataSize != 8) {
        throw c_.errorAtPos(typeAt, "data size " + std::to_string(dataSize) + ": expected 8" + (version4_ ? " or 4" : ""));
    }
    sizeT_ = static_cast<std::size_t>(dataSize);
    (void)c_.restOfLine();
    if (fileType == 1) {
        // The integer 1 as the writer stored it tells its byte order.
        c_.setBinary(true, false);
        const std::size_t oneAt = c_.pos();
        const std::int32_t one = c_.int32("the byte-order check (the integer 1)");
        if (one == 0x01000000) {
            c_.setBinary(true, true);
        } else if (one != 1) {
            throw c_.errorAtPos(oneAt, "binary byte-order check: expected the integer 1, found " + std::to_string(one));
        }
    }
    c_.expect("$EndMeshFormat");
}

void MshReader::readPhysicalNames() {
    const std::uint64_t n = c_.count("the number of physical names");
    checkCount(n, 6, "physical names");
    for (std::uint64_t i = 0; i < n; ++i) {
        (void)c_.integer("a physical name's dimension");
        (void)c_.integer("a physical name's tag");
        (void)c_.quoted("a physical name");
    }
    c_.expect("$EndPhysicalNames");
}

// Room for at least n values, growing geometrically, the new memory advised as huge pages before it is touched.
template <typename T>
void reserveAtLeast(std::vector<T>& v, std::size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(std::max(n, 2 * v.capacity()));
    adviseHugePages(v.data() + v.size(), (v.capacity() - v.size()) * sizeof(T));
}

// A binary node block: its n tags, then its n records of coordinates (and parametric values), each read straight
// from the file's bytes (the block's size is checked once, by readNodeBlock).
void MshReader::readBinaryNodeBlock(std::uint64_t values, std::uint64_t n) {
    const std::size_t first = grid_.pointCount(), ts = tagSize();
    const std::size_t tagsAt = c_.pos();
    const std::uint8_t* tags = c_.block(n * ts, "node tags");
    for (std::size_t i = 0; i < n; ++i) {
        if (c_.sizeValue(tags + i * ts, ts) == 0) throw c_.errorAtPos(tagsAt + i * ts, "node tag 0: tags start at 1");
    }
    const std::size_t coordsAt = c_.pos();
    const std::uint8_t* coords = c_.block(n * values * 8, "node coordinates");
    grid_.points.resize(3 * (first + n));
    double* out = grid_.points.data() + 3 * first;
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t v = 0; v < 3; ++v) {
            const std::size_t k = 8 * (i * values + v);
            const double x = c_.value<double>(coords + k);
            if (!std::isfinite(x)) {
                throw c_.errorAtPos(coordsAt + k, "node " + std::to_string(c_.sizeValue(tags + i * ts, ts)) +
                                                      " has a coordinate that is not finite");
            }
            out[3 * i + v] = x;
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t tag = c_.sizeValue(tags + i * ts, ts);
        if (!nodes_.insert(tag, static_cast<std::int64_t>(first + i))) {
            throw c_.errorAtPos(tagsAt + i * ts, "node tag " + std::to_string(tag) + " is defined twice");
        }
    }
}

void MshReader::readNodeBlock(int dim, bool parametric, std::uint64_t n) {
    const std::uint64_t values = 3 + (parametric ? static_cast<std::uint64_t>(std::max(dim, 0)) : 0);
    checkCount(n, c_.binary() ? tagSize() + 8 * values : 2 + 2 * values, "nodes in a block");
    if (c_.binary()) {
        readBinaryNodeBlock(values, n);
        return;
    }
    const std::size_t first = grid_.pointCount();
    std::vector<std::uint64_t> tags(static_cast<std::size_t>(n));
    std::vector<std::size_t> tagAt(static_cast<std::size_t>(n));
    for (std::uint64_t i = 0; i < n; ++i) {
        c_.skipSpaceInText();
        tagAt[i] = c_.pos();
        tags[i] = readTag("node tag");
    }
    grid_.points.resize(3 * (first + n));
    for (std::uint64_t i = 0; i < n; ++i) {
        for (std::uint64_t v = 0; v < values; ++v) {
            c_.skipSpaceInText();
            const std::size_t at = c_.pos();
            const double x = c_.binary() ? c_.float64("node coordinates") : c_.real("a node coordinate");
            if (v < 3) {
                if (!std::isfinite(x)) throw c_.errorAtPos(at, "node " + std::to_string(tags[i]) + " has a coordinate that is not finite");
                grid_.points[3 * (first + i) + v] = x;
            }
        }
    }
    for (std::uint64_t i = 0; i < n; ++i) {
        if (!nodes_.insert(tags[i], static_cast<std::int64_t>(first + i))) {
            throw c_.errorAtPos(tagAt[i], "node tag " + std::to_string(tags[i]) + " is defined twice");
        }
    }
}

void MshReader::readNodes() {
    if (haveNodes_) throw c_.error("a second $Nodes section: ugvr reads files with one");
    haveNodes_ = true;
    if (!version4_) {
        const std::uint64_t n = c_.count("the number of nodes");
        (void)c_.restOfLine();
        checkCount(n, c_.binary() ? 28 : 8, "nodes");
        if (const std::string beyond = beyondIndexLimits(n, 0); !beyond.empty()) throw c_.error("$Nodes: " + beyond);
        grid_.points.resize(3 * n);
        for (std::uint64_t i = 0; i < n; ++i) {
            c_.skipSpaceInText();
            const std::size_t at = c_.pos();
            const std::uint64_t tag = readTag("node tag");
            for (int v = 0; v < 3; ++v) {
                const double x = c_.binary() ? c_.float64("node coordinates") : c_.real("a node coordinate");
                if (!std::isfinite(x)) throw c_.errorAtPos(at, "node " + std::to_string(tag) + " has a coordinate that is not finite");
                grid_.points[3 * i + static_cast<std::size_t>(v)] = x;
            }
            if (!nodes_.insert(tag, static_cast<std::int64_t>(i))) {
                throw c_.errorAtPos(at, "node tag " + std::to_string(tag) + " is defined twice");
            }
        }
    } else {
        std::uint64_t head[4];
        for (auto& h : head) h = c_.binary() ? c_.size(sizeT_, "the $Nodes header") : c_.count("the $Nodes header");
        const std::uint64_t blocks = head[0], total = head[1];  // then the smallest and largest tag
        checkCount(total, c_.binary() ? sizeT_ + 24 : 8, "nodes");
        if (const std::string beyond = beyondIndexLimits(total, 0); !beyond.empty()) throw c_.error("$Nodes: " + beyond);
        checkCount(blocks, c_.binary() ? 12 + sizeT_ : 8, "node blocks");
        grid_.points.reserve(3 * total);
        nodes_.reserveDense(head[3], total);
        for (std::uint64_t b = 0; b < blocks; ++b) {
            c_.skipSpaceInText();
            const std::size_t at = c_.pos();
            const auto dim = c_.binary() ? c_.int32("a node block's dimension") : c_.integer("a node block's dimension");
            (void)(c_.binary() ? c_.int32("a node block's entity tag") : c_.integer("a node block's entity tag"));
            const auto parametric = c_.binary() ? c_.int32("a node block's parametric flag") : c_.integer("a node block's parametric flag");
            const std::uint64_t n = c_.binary() ? c_.size(sizeT_, "a node block's node count") : c_.count("a node block's node count");
            if (dim < 0 || dim > 3 || (parametric != 0 && parametric != 1)) {
                throw c_.errorAtPos(at, "node block " + std::to_string(b) + ": dimension " + std::to_string(dim) +
                                            ", parametric " + std::to_string(parametric) + ": expected 0..3 and 0 or 1");
            }
            if (n > total - std::min(total, grid_.pointCount())) {
                throw c_.errorAtPos(at, "node block " + std::to_string(b) + " has " + std::to_string(n) +
                                            " nodes, more than the header's total of " + std::to_string(total));
            }
            readNodeBlock(static_cast<int>(dim), parametric == 1, n);
        }
        if (grid_.pointCount() != total) {
            throw c_.error("the $Nodes header declares " + std::to_string(total) + " nodes, its blocks hold " +
                           std::to_string(grid_.pointCount()));
        }
    }
    c_.expect("$EndNodes");
}

void MshReader::readElement(std::int64_t type, std::uint64_t tag, std::span<const std::uint64_t> nodes, std::size_t at) {
    const GmshType t = gmshType(type);
    std::int64_t cell = -1;
    if (t.vtk != 0) {
        cell = static_cast<std::int64_t>(grid_.cellCount());
        std::int64_t ids[8];
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            const std::int64_t id = nodes_.find(nodes[k]);
            if (id == TagMap::kNone) {
                throw c_.errorAtPos(at, "element " + std::to_string(tag) + " (" + t.name + ") uses node tag " +
                                            std::to_string(nodes[k]) + ", which $Nodes does not define");
            }
            ids[k] = id;
        }
        for (std::size_t k = 0; k < nodes.size(); ++k) grid_.connectivity.push_back(static_cast<VertexIndex>(ids[t.vtk == kVtkWedge ? kPrismToWedge[k] : k]));
        grid_.offsets.push_back(static_cast<std::int64_t>(grid_.connectivity.size()));
        grid_.types.push_back(t.vtk);
    } else {
        ++skipped_[type];
    }
    if (!elements_.insert(tag, cell)) throw c_.errorAtPos(at, "element tag " + std::to_string(tag) + " is defined twice");
}

// A binary MSH 4.1 element block: n records of a tag and t.nodes node tags, read straight from the file's bytes
// (the block's size is checked once by the caller).
void MshReader::readBinaryElementBlock(std::int64_t type, const GmshType& t, std::uint64_t n) {
    const std::size_t ts = sizeT_, record = ts * (1 + static_cast<std::size_t>(t.nodes));
    const std::size_t blockAt = c_.pos();
    const std::uint8_t* block = c_.block(n * record, "an element block");
    if (t.vtk != 0) {
        reserveAtLeast(grid_.connectivity, grid_.connectivity.size() + n * static_cast<std::size_t>(t.nodes));
        reserveAtLeast(grid_.offsets, grid_.offsets.size() + n);
        reserveAtLeast(grid_.types, grid_.types.size() + n);
    }
    std::vector<std::uint64_t> nodes(static_cast<std::size_t>(t.nodes));
    for (std::size_t e = 0; e < n; ++e) {
        const std::uint8_t* r = block + e * record;
        const std::size_t at = blockAt + e * record;
        const std::uint64_t tag = c_.sizeValue(r, ts);
        if (tag == 0) throw c_.errorAtPos(at, "element tag 0: tags start at 1");
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            nodes[k] = c_.sizeValue(r + ts * (1 + k), ts);
            if (nodes[k] == 0) throw c_.errorAtPos(at + ts * (1 + k), "node tag 0: tags start at 1");
        }
        readElement(type, tag, nodes, at);
    }
}

void MshReader::readElements() {
    if (!haveNodes_) throw c_.error("$Elements before $Nodes: the elements' nodes must be defined first");
    if (haveElements_) throw c_.error("a second $Elements section: ugvr reads files with one");
    haveElements_ = true;
    grid_.offsets.assign(1, 0);
    std::vector<std::uint64_t> nodes;
    auto unknownType = [&](std::size_t at, std::int64_t type) {
        return c_.errorAtPos(at, "unknown element type " + std::to_string(type) +
                                     (c_.binary() ? ": its node count is unknown, so a binary file cannot be read past it" : ""));
    };
    if (!version4_) {
        const std::uint64_t n = c_.count("the number of elements");
        (void)c_.restOfLine();
        checkCount(n, c_.binary() ? 12 : 8, "elements");
        std::uint64_t done = 0;
        while (done < n) {
            // Binary 2.2 groups elements under a header (type, count, tags); ASCII writes it on every line.
            c_.skipSpaceInText();
            const std::size_t at = c_.pos();
            std::int64_t type = 0, ntags = 0;
            std::uint64_t follow = 1, tag = 0;
            if (c_.binary()) {
                type = c_.int32("an element header's type");
                follow = static_cast<std::uint32_t>(c_.int32("an element header's count"));
                ntags = c_.int32("an element header's tag count");
            } else {
                tag = readTag("element tag");
                type = c_.integer("an element's type");
                ntags = c_.integer("an element's number of tags");
            }
            const GmshType t = gmshType(type);
            if (ntags < 0 || ntags > 1000 || follow > n - done || follow == 0) {
                throw c_.errorAtPos(at, "corrupt element header: " + std::to_string(follow) + " elements with " +
                                            std::to_string(ntags) + " tags (" + std::to_string(n - done) + " elements remain)");
            }
            if (t.nodes == 0) {
                if (c_.binary()) throw unknownType(at, type);
                (void)c_.restOfLine();
                ++skipped_[type];
                ++done;
                continue;
            }
            if (c_.binary()) checkCount(follow, 4 * (1 + static_cast<std::uint64_t>(ntags + t.nodes)), "elements in a block");
            for (std::uint64_t e = 0; e < follow; ++e) {
                const std::size_t eAt = c_.pos();
                if (c_.binary()) tag = readTag("element tag");
                for (std::int64_t k = 0; k < ntags; ++k) (void)(c_.binary() ? c_.int32("an element tag") : c_.integer("an element tag"));
                nodes.resize(static_cast<std::size_t>(t.nodes));
                for (auto& v : nodes) v = readTag("node tag");
                readElement(type, tag, nodes, c_.binary() ? eAt : at);
            }
            done += follow;
        }
    } else {
        std::uint64_t head[4];
        for (auto& h : head) h = c_.binary() ? c_.size(sizeT_, "the $Elements header") : c_.count("the $Elements header");
        const std::uint64_t blocks = head[0], total = head[1];
        checkCount(total, c_.binary() ? 2 * sizeT_ : 4, "elements");
        checkCount(blocks, c_.binary() ? 12 + sizeT_ : 8, "element blocks");
        elements_.reserveDense(head[3], total);
        std::uint64_t done = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            c_.skipSpaceInText();
            const std::size_t at = c_.pos();
            for (int k = 0; k < 2; ++k) (void)(c_.binary() ? c_.int32("an element block's entity") : c_.integer("an element block's entity"));
            const std::int64_t type = c_.binary() ? c_.int32("an element block's type") : c_.integer("an element block's type");
            const std::uint64_t n = c_.binary() ? c_.size(sizeT_, "an element block's count") : c_.count("an element block's count");
            if (n > total - done) {
                throw c_.errorAtPos(at, "element block " + std::to_string(b) + " has " + std::to_string(n) +
                                            " elements, more than remain of the header's " + std::to_string(total));
            }
            const GmshType t = gmshType(type);
            if (t.nodes == 0) {
                if (c_.binary()) throw unknownType(at, type);
                (void)c_.restOfLine();
                for (std::uint64_t e = 0; e < n; ++e) (void)c_.restOfLine();
                skipped_[type] += n;
                done += n;
                continue;
            }
            if (c_.binary()) {
                checkCount(n, sizeT_ * (1 + static_cast<std::uint64_t>(t.nodes)), "elements in a block");
                readBinaryElementBlock(type, t, n);
                done += n;
                continue;
            }
            nodes.resize(static_cast<std::size_t>(t.nodes));
            for (std::uint64_t e = 0; e < n; ++e) {
                c_.skipSpaceInText();
                const std::size_t eAt = c_.pos();
                const std::uint64_t tag = readTag("element tag");
                for (auto& v : nodes) v = readTag("node tag");
                readElement(type, tag, nodes, eAt);
            }
            done += n;
        }
        if (done != total) {
            throw c_.error("the $Elements header declares " + std::to_string(total) + " elements, its blocks hold " +
                           std::to_string(done));
        }
    }
    c_.expect("$EndElements");
}

void MshReader::readDataHeader(bool elements, std::size_t header) {
    DataSection s;
    s.elements = elements;
    s.header = header;
    const std::string kind = elements ? "$ElementData" : "$NodeData";
    const std::uint64_t nstrings = c_.count(kind + ": the number of string tags");
    if (nstrings > 64) throw c_.error(kind + ": " + std::to_string(nstrings) + " string tags");
    for (std::uint64_t i = 0; i < nstrings; ++i) {
        std::string str = c_.quoted(kind + ": a string tag");
        if (i == 0) s.name = std::move(str);
    }
    const std::uint64_t nreals = c_.count(kind + ": the number of real tags");
    if (nreals > 64) throw c_.error(kind + ": " + std::to_string(nreals) + " real tags");
    for (std::uint64_t i = 0; i < nreals; ++i) {
        const double v = c_.real(kind + ": a real tag");
        if (i == 0) s.time = v;
    }
    const std::uint64_t nints = c_.count(kind + ": the number of integer tags");
    if (nints < 3 || nints > 64) throw c_.error(kind + ": " + std::to_string(nints) + " integer tags, expected 3 or 4 (step, components, count)");
    for (std::uint64_t i = 0; i < nints; ++i) {
        const std::size_t at = c_.pos();
        const std::int64_t v = c_.integer(kind + ": an integer tag");
        if (i == 0) s.step = v;
        if ((i == 1 || i == 2) && v < 0) throw c_.errorAtPos(at, kind + ": a negative count");
        if (i == 1) s.components = static_cast<std::uint64_t>(v);
        if (i == 2) s.entities = static_cast<std::uint64_t>(v);
    }
    if (s.components == 0 || s.components > 9) {
        throw c_.error(kind + " '" + s.name + "': " + std::to_string(s.components) + " components, expected 1 to 9");
    }
    if (!std::isfinite(s.time)) throw c_.error(kind + " '" + s.name + "': its time is not finite");
    (void)c_.restOfLine();
    s.records = c_.pos();
    // The records are skipped now and read once the step is chosen.
    if (c_.binary()) {
        const std::uint64_t record = 4 + 8 * s.components;
        checkCount(s.entities, record, kind + " records");
        c_.seek(c_.pos() + static_cast<std::size_t>(s.entities * record));
    } else {
        checkCount(s.entities, 4, kind + " records");
        for (std::uint64_t i = 0; i < s.entities; ++i) {
            c_.skipSpaceInText();
            (void)c_.restOfLine();
        }
    }
    c_.expect("$End" + kind.substr(1));
    data_.push_back(std::move(s));
}

void MshReader::readDataRecords(const DataSection& s, DataArray& into) {
    const std::string kind = s.elements ? "$ElementData '" + s.name + "'" : "$NodeData '" + s.name + "'";
    const TagMap& tags = s.elements ? elements_ : nodes_;
    c_.seek(s.records);
    const auto nc = static_cast<std::size_t>(s.components);
    const std::string tagWhat = kind + " tag", valuesWhat = kind + (c_.binary() ? " values" : " value");  // not per value
    for (std::uint64_t i = 0; i < s.entities; ++i) {
        c_.skipSpaceInText();
        const std::size_t at = c_.pos();
        const std::uint64_t tag = c_.binary() ? static_cast<std::uint32_t>(c_.int32(tagWhat)) : c_.count(tagWhat);
        const std::int64_t index = tags.find(tag);
        if (index == TagMap::kNone) {
            throw c_.errorAtPos(at, kind + ": " + (s.elements ? "element" : "node") + " tag " + std::to_string(tag) +
                                        " is not defined in " + (s.elements ? "$Elements" : "$Nodes"));
        }
        for (std::size_t k = 0; k < nc; ++k) {
            const double v = c_.binary() ? c_.float64(valuesWhat) : c_.real(valuesWhat);
            if (index >= 0) into.values[static_cast<std::size_t>(index) * nc + k] = v;
        }
        if (!c_.binary()) {
            const std::string_view rest = c_.restOfLine();
            if (rest.find_first_not_of(" \t") != std::string_view::npos) {
                throw c_.errorAtPos(at, kind + ": more than " + std::to_string(nc) + " values on the line of tag " + std::to_string(tag));
            }
        }
    }
}

// The data's steps, by their integer step tags, with the time of each step's first section.
std::vector<std::pair<std::int64_t, double>> MshReader::steps() const {
    std::map<std::int64_t, double> steps;
    for (const auto& s : data_) steps.emplace(s.step, s.time);
    return {steps.begin(), steps.end()};
}

// The data sections of the chosen step. `note` says which step was read when there are several and the options
// chose none.
std::vector<std::size_t> MshReader::chooseStep(std::string& note) const {
    const std::vector<std::pair<std::int64_t, double>> list = steps();
    std::vector<std::size_t> chosen;
    if (list.empty()) return chosen;
    std::size_t k = list.size() - 1;
    if (options_.timeIndex) {
        if (*options_.timeIndex >= list.size()) {
            throw errorInFile(name_, "--time-index " + std::to_string(*options_.timeIndex) + ": the file's data have " +
                                         std::to_string(list.size()) + " time steps (0 to " + std::to_string(list.size() - 1) + ")");
        }
        k = *options_.timeIndex;
    } else if (options_.time) {
        for (std::size_t i = 0; i < list.size(); ++i) {
            if (std::abs(list[i].second - *options_.time) < std::abs(list[k].second - *options_.time)) k = i;
        }
    }
    for (std::size_t i = 0; i < data_.size(); ++i) {
        if (data_[i].step == list[k].first) chosen.push_back(i);
    }
    if (list.size() > 1 && !options_.timeIndex && !options_.time) {
        note = name_ + ": the data have " + std::to_string(list.size()) + " time steps; read step " + std::to_string(k) +
               " (time " + formatNumber(list[k].second) + "); --time or --time-index choose another";
    }
    return chosen;
}

// Every section: the mesh read, the data sections' headers found (their records are read by read()).
void MshReader::readSections() {
    c_.skipSpace();
    if (c_.atEnd()) throw errorInFile(name_, "the file is empty");
    c_.expect("$MeshFormat");
    (void)c_.restOfLine();
    readFormat();
    while (!c_.atEnd()) {
        const std::size_t at = c_.pos();
        const std::string_view section = c_.token("a section");
        if (section.empty() || section[0] != '$' || section.rfind("$End", 0) == 0) {
            throw c_.errorAtPos(at, "expected a section ($Nodes, $Elements, ...), found " + quotedToken(section));
        }
        const std::string nm(section.substr(1));
        (void)c_.restOfLine();
        if (nm == "Nodes") readNodes();
        else if (nm == "Elements") readElements();
        else if (nm == "PhysicalNames") readPhysicalNames();
        else if (nm == "NodeData") readDataHeader(false, at);
        else if (nm == "ElementData") readDataHeader(true, at);
        else if (nm == "MeshFormat") throw c_.errorAtPos(at, "a second $MeshFormat");
        else c_.skipSection(nm, at);
    }
    if (!haveNodes_ || !haveElements_) {
        throw errorInFile(name_, std::string("the file has no ") + (!haveNodes_ ? "$Nodes" : "$Elements") + " section");
    }
}

std::vector<double> MshReader::stepTimes() {
    readSections();
    std::vector<double> times;
    for (const auto& [step, time] : steps()) times.push_back(time);
    return times;
}

RawGrid MshReader::read() {
    readSections();
    std::string note;
    for (const std::size_t i : chooseStep(note)) {
        const DataSection& s = data_[i];
        auto& arrays = s.elements ? grid_.cellData : grid_.pointData;
        const std::size_t tuples = s.elements ? grid_.cellCount() : grid_.pointCount();
        auto it = std::find_if(arrays.begin(), arrays.end(), [&](const DataArray& a) { return a.name == s.name; });
        if (it == arrays.end()) {
            arrays.push_back({s.name, static_cast<int>(s.components), std::vector<double>(tuples * s.components, std::nan(""))});
            it = arrays.end() - 1;
        } else if (it->components != static_cast<int>(s.components)) {
            throw c_.errorAtPos(s.header, "'" + s.name + "' has " + std::to_string(it->components) + " components in an earlier section, " +
                                              std::to_string(s.components) + " here");
        }
        readDataRecords(s, *it);
    }
    if (!note.empty()) grid_.warnings.push_back(note);
    if (!skipped_.empty()) {
        std::uint64_t total = 0;
        std::string list;
        for (const auto& [type, n] : skipped_) {
            total += n;
            const GmshType t = gmshType(type);
            if (!list.empty()) list += ", ";
            list += (t.nodes ? std::string(t.name) : "type " + std::to_string(type)) + ": " + withCommas(n);
        }
        grid_.warnings.push_back(name_ + ": skipped " + withCommas(total) + " elements that are not tetrahedra, hexahedra, "
                                 "prisms or pyramids (" + list + ")");
    }
    grid_.source = name_;
    if (grid_.pointData.size() == 1) grid_.activePointScalars = grid_.pointData[0].name;
    return std::move(grid_);
}

} // namespace

std::vector<double> io::mshTimes(std::span<const std::uint8_t> bytes, const std::string& name) {
    const ReadOptions none;  // the reader keeps a reference
    MshReader reader(bytes, name, none);
    return reader.stepTimes();
}

RawGrid readMsh(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    return io::readReportingMemory(name, [&] {
        MshReader reader(bytes, name, options);
        return reader.read();
    });
}

} // namespace ugvr
