// See piece_slices.h.
#include "io/piece_slices.h"

#include <pugixml.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <thread>
#include <tuple>

#include "common/on_workers.h"
#include "io/file_bytes.h"
#include "io/io_common.h"
#include "io/sized_together.h"
#include "io/vtk_xml_arrays.h"
#include "io/vtu_reader.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

// One <Piece> of a file: its counts, its arrays (described, none decoded yet) and where its values go.
struct Slice {
    std::size_t file = 0;
    std::string where;  // "piece 0" of its file, for messages
    PieceCounts counts;
    std::uint64_t connectivity = 0;  // entries, by the connectivity array's own header
    std::optional<XmlArray> points;
    std::optional<CellArrays> cells;
    std::vector<ArraySignature> pointSignatures, cellSignatures;
    std::vector<XmlArray> pointData, cellData;
    std::size_t point = 0, cell = 0, conn = 0;  // its first point, cell and connectivity entry in the joined grid
    Locator typesLoc, offsetsLoc, connLoc;
    VertexCheck vertices;  // the connectivity checked against its points as it is read
};

struct OpenFile {
    std::unique_ptr<FileBytes> bytes;
    std::unique_ptr<VtkXmlFile> xml;
    std::vector<Slice> slices;
    std::vector<std::string> warnings;
};

// Runs task(k) for every k of `order`, in that order, on up to `threads` threads (the calling one among them),
// each thread taking the next as it finishes one. Returns each task's exception (none: null).
std::vector<std::exception_ptr> runAll(const std::vector<std::size_t>& order, unsigned threads,
                                       const std::function<void(std::size_t)>& task) {
    std::vector<std::exception_ptr> errors(order.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next++; i < order.size(); i = next++) {
            try {
                task(order[i]);
            } catch (...) {
                errors[order[i]] = std::current_exception();
            }
        }
    };
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, order.size()));
    onAvailableThreads(threads, worker);
    return errors;
}

std::vector<std::size_t> inOrder(std::size_t n) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    return order;
}

// Rethrows the first error (the lowest task), an InputError with the index's name and the file's label.
void rethrowFirst(const std::vector<std::exception_ptr>& errors, const std::function<const PieceFile&(std::size_t)>& fileOf,
                  const std::string& indexPath) {
    for (std::size_t k = 0; k < errors.size(); ++k) {
        if (!errors[k]) continue;
        try {
            std::rethrow_exception(errors[k]);
        } catch (const InputError& e) {
            throw errorInFile(indexPath, fileOf(k).label + ": " + e.what());
        }
    }
}

class PieceJoin {
public:
    PieceJoin(const std::vector<PieceFile>& files, const std::string& indexPath)
        : files_(files), indexPath_(indexPath), open_(files.size()),
          threads_(std::max(1u, std::thread::hardware_concurrency())) {}

    void openAll();
    void checkArrays(const std::vector<ArraySignature>& pointArrays, const std::vector<ArraySignature>& cellArrays) const;
    RawGrid sizeJoined(const std::vector<ArraySignature>& pointArrays, const std::vector<ArraySignature>& cellArrays);
    void decodeAll(RawGrid& g);
    void checkCells(const RawGrid& g);
    void throwIfTruncated() const;

private:
    void openFile(std::size_t k);
    std::vector<std::pair<std::uint64_t, std::function<void()>>> decodeTasks(RawGrid& g);

    const std::vector<PieceFile>& files_;
    const std::string& indexPath_;
    std::vector<OpenFile> open_;
    std::vector<Slice> slices_;
    unsigned threads_;
};

// A file's headers: its pieces' counts and arrays (a .vtu piece of a .pvtu may itself hold several <Piece>s).
void PieceJoin::openFile(std::size_t k) {
    OpenFile& f = open_[k];
    const std::string& path = files_[k].path;
    f.bytes = std::make_unique<FileBytes>(path, "a .vtu piece");
    f.xml = std::make_unique<VtkXmlFile>(f.bytes->bytes(), path, "UnstructuredGrid", wrongVtuDatasetType);
    VtkXmlFile& xml = *f.xml;
    const pugi::xml_node ug = xml.dataset();
    if (!ug.child("Piece")) throw xml.errorAtNode(ug, "<UnstructuredGrid> holds no <Piece>");
    std::size_t index = 0;
    for (pugi::xml_node node : ug.children("Piece")) {
        Slice& s = f.slices.emplace_back();
        s.file = k;
        s.where = "piece " + std::to_string(index++);
        s.counts = pieceCounts(xml, node);
        const Locator atPiece = [b = xml.nodeByte(node)](std::size_t) { return Position::byte(b); };
        s.typesLoc = s.offsetsLoc = s.connLoc = atPiece;
        s.points = xml.describePoints(node, s.counts.points, s.where);
        s.cells = describeCells(xml, node, s.where, s.counts.cells);
        if (s.cells) s.connectivity = xml.declaredValueCount(s.cells->connectivity);
        const pugi::xml_node pd = node.child("PointData"), cd = node.child("CellData");
        s.pointSignatures = numericArraySignatures(pd);
        s.cellSignatures = numericArraySignatures(cd);
        s.pointData = xml.numericDataArrays(pd, s.where, "point data");
        s.cellData = xml.numericDataArrays(cd, s.where, "cell data");
        for (auto [arrays, tuples] : {std::pair{&s.pointData, s.counts.points}, std::pair{&s.cellData, s.counts.cells}}) {
            for (const XmlArray& a : *arrays) {
                const auto count = checkedMul(tuples, a.components);
                if (!count || *count > xml.valueBudget()) {
                    throw xml.errorAtNode(a.node, a.what + ": " + std::to_string(tuples) + " tuples of " +
                                                      std::to_string(a.components) + " components, far more than the file can hold");
                }
            }
        }
    }
    f.warnings = xml.takeWarnings();
}

void PieceJoin::openAll() {
    rethrowFirst(runAll(inOrder(files_.size()), threads_, [&](std::size_t k) { openFile(k); }),
                 [&](std::size_t k) -> const PieceFile& { return files_[k]; }, indexPath_);
    for (OpenFile& f : open_) {
        for (Slice& s : f.slices) slices_.push_back(std::move(s));
        f.slices.clear();
    }
}

void PieceJoin::checkArrays(const std::vector<ArraySignature>& pointArrays, const std::vector<ArraySignature>& cellArrays) const {
    for (const Slice& s : slices_) {
        for (auto [got, declared, kind] : {std::tuple{&s.pointSignatures, &pointArrays, "point data"},
                                           std::tuple{&s.cellSignatures, &cellArrays, "cell data"}}) {
            if (*got == *declared) continue;
            throw errorInFile(indexPath_, files_[s.file].label + " has the " + kind + " arrays " + signatureList(*got) +
                                              ", but the index declares " + signatureList(*declared) +
                                              ": every piece must hold the arrays of the index (name, components, type)");
        }
    }
}

// The joined grid's arrays, each sized once for all the pieces, and every slice's place in them.
RawGrid PieceJoin::sizeJoined(const std::vector<ArraySignature>& pointArrays, const std::vector<ArraySignature>& cellArrays) {
    std::uint64_t points = 0, cells = 0, conn = 0;
    for (Slice& s : slices_) {
        s.point = static_cast<std::size_t>(points);
        s.cell = static_cast<std::size_t>(cells);
        s.conn = static_cast<std::size_t>(conn);
        points += s.counts.points;
        cells += s.counts.cells;
        conn += s.connectivity;  // each at most what its file can hold: no overflow
        if (const std::string beyond = beyondIndexLimits(points, cells); !beyond.empty()) {
            throw errorInFile(indexPath_, "the pieces up to " + files_[s.file].label + " together: " + beyond);
        }
    }
    RawGrid g;
    g.pieces = slices_.size();
    SizedTogether sized;
    sized.add(g.points, static_cast<std::size_t>(3 * points));
    sized.add(g.types, static_cast<std::size_t>(cells));
    sized.add(g.offsets, static_cast<std::size_t>(cells + 1));
    sized.add(g.connectivity, static_cast<std::size_t>(conn));
    for (auto [declared, into, tuples] : {std::tuple{&pointArrays, &g.pointData, points}, std::tuple{&cellArrays, &g.cellData, cells}}) {
        into->reserve(declared->size());  // no reallocation: `sized` holds references to the arrays' vectors
        for (const ArraySignature& a : *declared) {
            into->push_back({a.name, a.components, {}});
            sized.add(into->back().values, static_cast<std::size_t>(a.components) * static_cast<std::size_t>(tuples));
        }
    }
    sized.sizeAll(threads_);
    g.offsets[0] = 0;
    for (OpenFile& f : open_) {
        for (auto& w : f.warnings) g.warnings.push_back(std::move(w));
    }
    return g;
}

// One task per array of every slice, with its size in bytes (read and written), in the slices' order and each
// slice's arrays in the order a single file's reader reads them (so that the first error is the same).
std::vector<std::pair<std::uint64_t, std::function<void()>>> PieceJoin::decodeTasks(RawGrid& g) {
    std::vector<std::pair<std::uint64_t, std::function<void()>>> tasks;
    for (Slice& s : slices_) {
        VtkXmlFile& xml = *open_[s.file].xml;
        const std::uint64_t np = s.counts.points, nc = s.counts.cells;
        auto bytes = [](const XmlArray& a, std::uint64_t values, std::size_t outSize) {
            return values * (scalarSize(a.type) + outSize);
        };
        if (s.points) {
            tasks.emplace_back(bytes(*s.points, 3 * np, 8), [&xml, &s, &g, np] {
                xml.readPointsInto(s.points, np, g.points.data() + 3 * s.point);
            });
        }
        if (s.cells) {
            tasks.emplace_back(bytes(s.cells->types, nc, 1), [&xml, &s, &g, nc] {
                xml.readCellTypes(s.cells->types, nc, g.types.data() + s.cell, &s.typesLoc);
            });
            // The file's offsets are the cells' ends: value i goes to g.offsets[s.cell + 1 + i].
            tasks.emplace_back(bytes(s.cells->offsets, nc, 8), [&xml, &s, &g, nc] {
                Locator ends;
                xml.readInt64sInto(s.cells->offsets, nc, g.offsets.data() + s.cell + 1, static_cast<std::int64_t>(s.conn), &ends);
                s.offsetsLoc = [ends](std::size_t i) { return ends(i == 0 ? 0 : i - 1); };
            });
            tasks.emplace_back(bytes(s.cells->connectivity, s.connectivity, sizeof(VertexIndex)), [&xml, &s, &g, np] {
                s.vertices = VertexCheck::of(static_cast<std::int64_t>(s.point), np);
                xml.readVerticesInto(s.cells->connectivity, s.connectivity, g.connectivity.data() + s.conn,
                                     static_cast<std::int64_t>(s.point), &s.connLoc, s.vertices);
            });
        }
        for (auto [arrays, joined, tuples, first] : {std::tuple{&s.pointData, &g.pointData, np, s.point},
                                                     std::tuple{&s.cellData, &g.cellData, nc, s.cell}}) {
            for (std::size_t i = 0; i < arrays->size(); ++i) {
                const XmlArray& a = (*arrays)[i];
                double* out = (*joined)[i].values.data() + a.components * first;
                const std::uint64_t count = tuples * a.components;
                tasks.emplace_back(bytes(a, count, 8), [&xml, &a, out, count] { xml.readDoublesInto(a, count, out, nullptr); });
            }
        }
    }
    return tasks;
}

// Every array decoded into its slice. With at least as many pieces as threads, the arrays are spread over the
// threads (the largest first, each thread taking the next as it finishes one: balanced by bytes) and each is
// decoded on one; with fewer, they are decoded one after another, each on every thread (as a single file is).
void PieceJoin::decodeAll(RawGrid& g) {
    auto tasks = decodeTasks(g);
    const bool spread = slices_.size() >= threads_;
    for (OpenFile& f : open_) f.xml->setThreads(spread ? 1 : threads_);
    std::vector<std::size_t> order = inOrder(tasks.size());
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tasks[a].first > tasks[b].first; });
    std::vector<std::size_t> fileOfTask;
    for (const Slice& s : slices_) {
        const std::size_t n = (s.points ? 1 : 0) + (s.cells ? 3 : 0) + s.pointData.size() + s.cellData.size();
        fileOfTask.insert(fileOfTask.end(), n, s.file);
    }
    rethrowFirst(runAll(order, spread ? threads_ : 1, [&](std::size_t t) { tasks[t].second(); }),
                 [&](std::size_t t) -> const PieceFile& { return files_[fileOfTask[t]]; }, indexPath_);
}

void PieceJoin::throwIfTruncated() const {
    for (std::size_t k = 0; k < open_.size(); ++k) {
        try {
            if (open_[k].bytes) open_[k].bytes->throwIfTruncated();
        } catch (const InputError& e) {
            throw errorInFile(indexPath_, files_[k].label + ": " + e.what());
        }
    }
}

// The checks a single file's reader makes of its cells, over each slice (its vertices numbered from its first point).
void PieceJoin::checkCells(const RawGrid& g) {
    rethrowFirst(runAll(inOrder(slices_.size()), threads_, [&](std::size_t k) {
                     const Slice& s = slices_[k];
                     const auto nc = static_cast<std::size_t>(s.counts.cells);
                     const CellSlice cells{std::span(g.types).subspan(s.cell, nc), static_cast<std::int64_t>(s.conn),
                                           std::span(g.offsets).subspan(s.cell + 1, nc),
                                           std::span(g.connectivity).subspan(s.conn, static_cast<std::size_t>(s.connectivity)),
                                           static_cast<std::int64_t>(s.point), s.vertices};
                     checkCellSlice(files_[s.file].path, cells, static_cast<std::size_t>(s.counts.points),
                                    {s.offsetsLoc, s.typesLoc, s.connLoc});
                 }),
                 [&](std::size_t k) -> const PieceFile& { return files_[slices_[k].file]; }, indexPath_);
}

} // namespace

RawGrid readPiecesJoined(const std::vector<PieceFile>& files, const std::vector<ArraySignature>& pointArrays,
                         const std::vector<ArraySignature>& cellArrays, const std::string& indexPath) {
    PieceJoin join(files, indexPath);
    try {
        join.openAll();
        join.checkArrays(pointArrays, cellArrays);
        RawGrid g = join.sizeJoined(pointArrays, cellArrays);
        join.decodeAll(g);
        join.checkCells(g);
        join.throwIfTruncated();
        return g;
    } catch (...) {
        join.throwIfTruncated();  // a piece cut short while it was read: that is the error, not what its zeros gave
        throw;
    }
}

} // namespace ugvr::io
