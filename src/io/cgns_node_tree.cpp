// See cgns_node_tree.h.
#include "io/cgns_node_tree.h"

#include <cgns_io.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "io/io_common.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

constexpr std::uint64_t kBytesPerNode = 64;
constexpr std::uint64_t kMinNodeBudget = 65536;
constexpr std::uint64_t kMaxInflation = 1032;  // zlib's best ratio: the bound of HDF5's deflate filter

// Bytes per value of a node's data type (0: no data, a link, or a type the library will refuse itself).
std::uint64_t bytesPerValue(const std::string& type) {
    if (type == "C1" || type == "B1") return 1;
    if (type == "I4" || type == "U4" || type == "R4") return 4;
    if (type == "I8" || type == "U8" || type == "R8" || type == "X4") return 8;
    if (type == "X8") return 16;
    return 0;
}

struct PendingNode {
    double id = 0;
    std::string path;
    int depth = 0;
};

// A node's name for a path: printable ASCII, anything else as '?'.
std::string printableName(const char* name) {
    std::string s = name;
    while (!s.empty() && s.back() == ' ') s.pop_back();
    for (char& c : s)
        if (c < 0x20 || c > 0x7e) c = '?';
    return s;
}

// The file opened for the walk, with every node id it still holds (HDF5 ids are open objects).
class NodeWalk {
public:
    NodeWalk(const std::string& path, std::uint64_t fileBytes)
        : path_(path), fileBytes_(fileBytes), budget_(cgnsNodeBudget(fileBytes)), dataBytes_(fileBytes) {
        if (cgio_open_file(path.c_str(), CGIO_MODE_READ, CGIO_FILE_NONE, &cgio_) != CGIO_ERR_NONE) cgio_ = -1;
    }
    NodeWalk(const NodeWalk&) = delete;
    NodeWalk& operator=(const NodeWalk&) = delete;
    ~NodeWalk() {
        if (cgio_ < 0) return;
        for (const PendingNode& n : pending_) cgio_release_id(cgio_, n.id);
        cgio_close_file(cgio_);
    }

    void run() {
        double root = 0;
        if (cgio_ < 0 || cgio_get_root_id(cgio_, &root) != CGIO_ERR_NONE) return;  // cg_open says why
        int type = CGIO_FILE_NONE;
        if (cgio_get_file_type(cgio_, &type) == CGIO_ERR_NONE && type == CGIO_FILE_HDF5) {
            dataBytes_ = checkedMul(fileBytes_, kMaxInflation).value_or(UINT64_MAX);
        }
        pending_.push_back({root, "", 0});
        visited_ = 1;
        while (!pending_.empty()) {
            PendingNode n = std::move(pending_.back());
            pending_.pop_back();
            try {
                visit(n);
            } catch (...) {
                if (n.id != root) cgio_release_id(cgio_, n.id);
                throw;
            }
            if (n.id != root) cgio_release_id(cgio_, n.id);
        }
    }

private:
    [[noreturn]] void refuse(const PendingNode& n, const std::string& what) const {
        throw errorInFile(path_, "node " + (n.path.empty() ? std::string("/") : n.path) + ": " + what);
    }

    // The library reads some nodes' data whole when it opens the file (ZoneType, descriptors, ranges),
    // allocating from the declared dimensions first, and exits the process when that allocation fails.
    void checkData(const PendingNode& n) const {
        // 33, not CGIO_MAX_DATATYPE_LENGTH + 1: ADF and HDF5 both copy the type as a 32-character field.
        char type[CGIO_MAX_NAME_LENGTH + 1] = {};
        int dims = 0;
        cgsize_t dim[CGIO_MAX_DIMENSIONS] = {};
        if (cgio_get_data_type(cgio_, n.id, type) != CGIO_ERR_NONE) return;
        type[CGIO_MAX_DATATYPE_LENGTH] = '\0';
        const std::uint64_t each = bytesPerValue(type);
        if (each == 0 || cgio_get_dimensions(cgio_, n.id, &dims, dim) != CGIO_ERR_NONE || dims <= 0 || dims > CGIO_MAX_DIMENSIONS) return;
        std::optional<std::uint64_t> bytes = each;
        std::string shape;
        for (int d = 0; d < dims && bytes; ++d) {
            bytes = dim[d] < 0 ? std::nullopt : checkedMul(*bytes, static_cast<std::uint64_t>(dim[d]));
            shape += (d ? " x " : "") + std::to_string(dim[d]);
        }
        if (!bytes || *bytes > dataBytes_) {
            refuse(n, "data of " + shape + " values of type " + type + " declared, more than a file of " + withCommas(fileBytes_) +
                          " bytes holds" + (dataBytes_ > fileBytes_ ? " even compressed (1032:1)" : ""));
        }
    }

    void visit(const PendingNode& n) {
        checkData(n);
        int count = 0;
        if (cgio_number_children(cgio_, n.id, &count) != CGIO_ERR_NONE || count <= 0) return;
        if (n.depth >= kMaxCgnsNodeDepth) {
            refuse(n, "the node tree is deeper than " + std::to_string(kMaxCgnsNodeDepth) + " levels (a node that is its own ancestor?)");
        }
        if (static_cast<std::uint64_t>(count) > budget_ - visited_) {
            refuse(n, withCommas(static_cast<std::uint64_t>(count)) + " children declared, more than a file of " + withCommas(fileBytes_) +
                          " bytes holds (at most " + withCommas(budget_) + " nodes in all, " + withCommas(visited_) + " seen)");
        }
        std::vector<double> ids(static_cast<std::size_t>(count));
        int got = 0;
        if (cgio_children_ids(cgio_, n.id, 1, count, &got, ids.data()) != CGIO_ERR_NONE) return;
        got = std::clamp(got, 0, count);
        visited_ += static_cast<std::uint64_t>(got);
        for (int i = 0; i < got; ++i) {
            char name[CGIO_MAX_NAME_LENGTH + 1] = {};
            const bool named = cgio_get_name(cgio_, ids[i], name) == CGIO_ERR_NONE;
            name[CGIO_MAX_NAME_LENGTH] = '\0';
            pending_.push_back({ids[i], n.path + "/" + (named ? printableName(name) : std::string("?")), n.depth + 1});
        }
    }

    std::string path_;
    std::uint64_t fileBytes_ = 0, budget_ = 0, visited_ = 0;
    std::uint64_t dataBytes_ = 0;  // the most a node's data may declare (HDF5's may be compressed)
    int cgio_ = -1;
    std::vector<PendingNode> pending_;
};

} // namespace

std::uint64_t cgnsNodeBudget(std::uint64_t fileBytes) { return std::max(kMinNodeBudget, fileBytes / kBytesPerNode); }

void checkCgnsNodeTree(const std::string& path, std::uint64_t fileBytes) {
    NodeWalk walk(path, fileBytes);
    walk.run();
}

} // namespace ugvr::io
