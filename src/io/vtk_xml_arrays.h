#pragma once
// What the VTK XML readers (.vtu, .vtp) share: the document, parsed by pugixml in place with raw appended data
// cut off (so every element keeps its byte offset in the file, for messages), the <VTKFile> attributes that say
// how arrays are stored (byte order, header type, compressor, appended encoding), and the decoding of one
// <DataArray> in any of VTK's formats (ascii, inline base64, appended raw or base64; uncompressed or compressed
// with zlib, LZ4 or LZMA).
// Sizes declared by headers are checked against what the file really holds before anything is allocated.
#include <pugixml.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/block_decompress.h"
#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/grid.h"

namespace ugvr::io {

enum class ArrayFormat { Ascii, Binary, Appended };

// One <DataArray>'s attributes, checked.
struct XmlArray {
    pugi::xml_node node;
    std::string what;  // for messages: "point data array 'p'", "the connectivity array"
    std::string name;
    ScalarType type = ScalarType::Float32;
    std::uint64_t components = 1;
    ArrayFormat format = ArrayFormat::Ascii;
    std::uint64_t offset = 0;  // appended: offset after the '_'
    std::uint64_t byte = 0;    // the element's position in the file
};

// Where the bytes of a binary or appended array came from.
struct DecodedBytes {
    std::vector<std::uint8_t> storage;  // decoded base64 of uncompressed data (freed after use)
    bool exact = false;                 // data[k] is file byte firstByte + k (raw, uncompressed appended data)
    std::uint64_t firstByte = 0;
};

// "file without a type attribute", or "\"ImageData\" dataset": for the readers' wrong-type messages.
std::string datasetDescription(std::string_view type);

class ByteSource;

class VtkXmlFile {
public:
    // Parses the XML, checks that the root is <VTKFile type="`datasetType`"> (else the error text
    // wrongType(type found)), reads the storage attributes and finds the <`datasetType`> element.
    VtkXmlFile(std::span<const std::uint8_t> bytes, const std::string& name, std::string_view datasetType,
               const std::function<std::string(std::string_view type)>& wrongType);
    VtkXmlFile(const VtkXmlFile&) = delete;
    VtkXmlFile& operator=(const VtkXmlFile&) = delete;

    [[nodiscard]] pugi::xml_node dataset() const { return dataset_; }
    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] std::size_t fileSize() const { return file_.size(); }
    // The most values (or tuples) a file of this size can hold, compressed at its compressor's best ratio.
    [[nodiscard]] std::uint64_t valueBudget() const {
        // zlib's ratio at least, so that an uncompressed array too long for the file is reported by the array's check.
        const std::uint64_t ratio = std::max(maxCompressionRatio(Compressor::ZLib), maxCompressionRatio(compressor_));
        return static_cast<std::uint64_t>(file_.size()) * ratio + 1024;
    }

    // A <DataArray>'s attributes; an unsupported type is an error (describe) or nullopt with the reason.
    XmlArray describe(pugi::xml_node node, const std::string& what) const;
    std::optional<XmlArray> describeOptional(pugi::xml_node node, const std::string& what, std::string* skipReason) const;

    // Values of an array, `count` of them, into doubles / int64; `where` (if given) is set to the locator of value i.
    void readDoubles(const XmlArray& a, std::uint64_t count, std::vector<double>& out, Locator* where);
    // readInt64s leaves `leading` zeros before the values (out[leading + i] is value i).
    void readInt64s(const XmlArray& a, std::uint64_t count, std::vector<std::int64_t>& out, Locator* where,
                    std::size_t leading = 0);
    // A connectivity array's vertex numbers, narrowed by `check` as they are converted.
    void readVertices(const XmlArray& a, std::uint64_t count, std::vector<VertexIndex>& out, Locator* where, VertexCheck& check);

    // The same into memory the caller has sized for `count` values (a slice of a joined array); readInt64sInto
    // adds `add` to every value as it converts them (with wrap-around: a hostile value cannot overflow).
    void readDoublesInto(const XmlArray& a, std::uint64_t count, double* out, Locator* where);
    void readInt64sInto(const XmlArray& a, std::uint64_t count, std::int64_t* out, std::int64_t add, Locator* where);
    // readVertices into sized memory, `add` added to each before `check` narrows it. (`sized`: instead of `out`,
    // a vector sized once the headers are checked.)
    void readVerticesInto(const XmlArray& a, std::uint64_t count, VertexIndex* out, std::int64_t add, Locator* where,
                          VertexCheck& check, std::vector<VertexIndex>* sized = nullptr);
    // `count` VTK cell type ids (integers 0..255) into out[0, count).
    void readCellTypes(const XmlArray& a, std::uint64_t count, std::uint8_t* out, Locator* where);
    // How many values an array holds by its own header (the data's byte count, or the compression header's),
    // before any is decoded; checked against the file's size.
    [[nodiscard]] std::uint64_t declaredValueCount(const XmlArray& a);

    // The <Points> of `piece`: `count` points, 3 values each (x y z interleaved), every one finite.
    void readPoints(pugi::xml_node piece, std::uint64_t count, const std::string& where, std::vector<double>& out);
    // The points array of `piece`, checked (3 components); nullopt when there is none and `count` is 0.
    [[nodiscard]] std::optional<XmlArray> describePoints(pugi::xml_node piece, std::uint64_t count, const std::string& where) const;
    // Its `count` points into out[0, 3 count), checked finite.
    void readPointsInto(const std::optional<XmlArray>& points, std::uint64_t count, double* out);

    // A VTK cell list of `cells` cells: the `offsets` array (each cell's end) and the `connectivity` it calls for.
    // `offsetsOut` gets cells + 1 entries from 0; the locators give the position of offsetsOut[i] (i >= 1) and of
    // connectivity entry i, for checkCellStructure; `vertices` narrows the connectivity (readVertices).
    void readCellList(const XmlArray& offsets, const XmlArray& connectivity, std::uint64_t cells,
                      std::vector<std::int64_t>& offsetsOut, std::vector<VertexIndex>& connectivityOut,
                      Locator& offsetsLoc, Locator& connectivityLoc, VertexCheck& vertices);

    // Every numeric <DataArray> under `parent`, `tuples` tuples each; other arrays are skipped with a warning
    // naming `where` ("piece 0") and `kind` ("point data"). `only` (if given): the names of the arrays to read,
    // the others left out silently.
    std::vector<DataArray> readDataArrays(pugi::xml_node parent, std::uint64_t tuples, const std::string& where,
                                          const std::string& kind, const std::vector<std::string>* only = nullptr);

    // The bytes an array's values are decoded from (its text; appended raw data: its header and the data it
    // declares), so that two arrays of equal attributes and equal bytes, in files of equal storage attributes,
    // decode to the same values (appended base64 data: the text its header and data are decoded from, found by
    // decoding them). nullopt where the header is corrupt (the decoding reports it).
    [[nodiscard]] std::optional<std::span<const std::uint8_t>> encodedData(const XmlArray& a) const;
    // An appended array's bytes from its start to the end of the appended data, without finding where its own
    // end: a file whose bytes there begin with another file's encodedData of an array of equal attributes (and
    // equal storage attributes) decodes that array to the same values, since decoding reads only those bytes.
    // nullopt for an array that is not appended, or an offset beyond the appended data.
    [[nodiscard]] std::optional<std::span<const std::uint8_t>> appendedFrom(const XmlArray& a) const;
    // The file's attributes that say how every array is stored (byte order, header type, compressor, encoding),
    // as bytes, for comparing two files' storage.
    [[nodiscard]] std::string storageKey() const;
    // The arrays readDataArrays reads, described (the skipped ones warned about), none read yet.
    std::vector<XmlArray> numericDataArrays(pugi::xml_node parent, const std::string& where, const std::string& kind,
                                            const std::vector<std::string>* only = nullptr);
    // Threads one large array is decoded on (default: the machine's, at most 8); 1 when the caller runs several
    // arrays at once on its own threads.
    void setThreads(unsigned threads) { threads_ = std::max(1u, threads); }
    [[nodiscard]] std::vector<std::string> takeWarnings() { return std::move(warnings_); }

    [[nodiscard]] std::uint64_t nodeByte(pugi::xml_node n) const {
        const std::uint64_t b = byteOf(n.name());
        return b > 0 ? b - 1 : 0;  // the '<'
    }
    [[nodiscard]] InputError errorAtNode(pugi::xml_node n, const std::string& what) const {
        return errorAtByte(name_, nodeByte(n), what);
    }

private:
    void parseXml();
    void readStorageAttributes(pugi::xml_node root);

    // Decodes (base64), inflates (zlib) and delivers the bytes of a binary or appended array of `count` values to
    // sink(bytes, firstValue, valueCount), possibly from several threads at once for disjoint ranges.
    // `prepare` runs once every header has been checked against `count` and the file, before the first sink:
    // the caller allocates its output there, never on the word of an unchecked header.
    using Sink = std::function<void(const std::uint8_t*, std::size_t, std::size_t)>;
    DecodedBytes decodeBinary(const XmlArray& a, std::uint64_t count, const std::function<void()>& prepare, const Sink& sink);
    ByteSource sourceOf(const XmlArray& a) const;
    // The binary paths of readDoubles / readInt64s(Into): `prepare` (run once the headers are checked) gives the
    // memory for the `count` values.
    Locator decodeDoubles(const XmlArray& a, std::uint64_t count, const std::function<double*()>& prepare);
    Locator decodeInt64s(const XmlArray& a, std::uint64_t count, const std::function<std::int64_t*()>& prepare,
                         std::int64_t add);
    // Their integer core, shared with readVertices(Into): convert(bytes, first, n, out) converts a run of values.
    template <class T, class Convert>
    Locator decodeIntegers(const XmlArray& a, std::uint64_t count, const std::function<T*()>& prepare, const Convert& convert);
    DecodedBytes decodeCompressed(const XmlArray& a, std::uint64_t count, ByteSource& src,
                                  const std::function<void()>& prepare, const Sink& sink);
    std::pair<const char*, std::size_t> textOf(const XmlArray& a, std::uint64_t* byte) const;
    Locator locatorFor(const XmlArray& a, const DecodedBytes* d) const;
    std::uint64_t readWord(ByteSource& src, const std::string& what);
    // Header word k of the appended data at absolute byte `at`; nullopt past the end of the appended data.
    [[nodiscard]] std::optional<std::uint64_t> appendedWord(std::uint64_t at, std::uint64_t k) const;
    [[nodiscard]] std::uint64_t decodeWord(const std::uint8_t* p) const;  // headerSize_ bytes, in the file's order
    [[nodiscard]] std::optional<std::span<const std::uint8_t>> encodedBase64(std::uint64_t at) const;

    [[nodiscard]] std::uint64_t byteOf(const char* p) const {
        if (p >= xml_.data() && p <= xml_.data() + xml_.size()) return static_cast<std::uint64_t>(p - xml_.data());
        return 0;
    }

    std::span<const std::uint8_t> file_;
    const std::string& name_;
    std::vector<char> xml_;
    pugi::xml_document doc_;
    pugi::xml_node dataset_;
    bool swap_ = false;
    std::size_t headerSize_ = 4;
    Compressor compressor_ = Compressor::None;
    bool hasAppended_ = false;
    bool appendedBase64_ = false;
    std::size_t appStart_ = 0, appEnd_ = 0;  // [start, end): the bytes after '_' up to </AppendedData>
    std::vector<std::string> warnings_;
    unsigned threads_;
    // The appended base64 arrays decoded so far: their offset and where their text ends, so that encodedData
    // need not decode them again to find it (arrays may be decoded on several threads at once).
    void noteEncodedEnd(const XmlArray& a, const ByteSource& s);
    mutable std::mutex endsMutex_;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> encodedEnds_;
};

} // namespace ugvr::io
