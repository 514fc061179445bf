// VTK XML UnstructuredGrid (.vtu) reader.
//
// The XML part is parsed by pugixml in place (so every element and text keeps its byte offset in the file, for
// messages); raw appended data is never given to the XML parser: the document is cut after the <AppendedData>
// start tag and closed by hand, and the arrays are read straight from the file's bytes after the '_' marker.
// Sizes declared by headers are checked against what the file really holds before anything is allocated.
#include <pugixml.hpp>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "io/base64.h"
#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using namespace io;

enum class Format { Ascii, Binary, Appended };
enum class Compressor { None, ZLib };

// zlib's deflate cannot compress better than about 1032:1; a block header that claims more is corrupt.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

std::size_t findBytes(std::span<const std::uint8_t> hay, std::string_view needle, std::size_t from = 0) {
    if (from >= hay.size() || needle.size() > hay.size() - from) return std::string_view::npos;
    const void* p = ::memmem(hay.data() + from, hay.size() - from, needle.data(), needle.size());
    return p ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(p) - hay.data()) : std::string_view::npos;
}

std::size_t rfindBytes(std::span<const std::uint8_t> hay, std::string_view needle, std::size_t notBefore) {
    if (needle.size() > hay.size()) return std::string_view::npos;
    for (std::size_t i = hay.size() - needle.size() + 1; i-- > notBefore;) {
        if (hay[i] == static_cast<std::uint8_t>(needle[0]) && std::memcmp(hay.data() + i, needle.data(), needle.size()) == 0) {
            return i;
        }
    }
    return std::string_view::npos;
}

struct ArrayDesc {
    pugi::xml_node node;
    std::string what;  // for messages: "point data array 'p'", "the connectivity array"
    std::string name;
    ScalarType type = ScalarType::Float32;
    std::uint64_t components = 1;
    Format format = Format::Ascii;
    std::uint64_t offset = 0;  // appended: offset after the '_'
    std::uint64_t byte = 0;    // the element's position in the file
};

// Where the bytes of a binary or appended array came from.
struct Decoded {
    std::vector<std::uint8_t> storage;  // decoded base64 of uncompressed data (freed after use)
    bool exact = false;          // data[k] is file byte firstByte + k (raw, uncompressed appended data)
    std::uint64_t firstByte = 0;
};

// Reads header words and data either straight from the file (raw appended data) or through base64.
class ByteSource {
public:
    ByteSource(const std::uint8_t* raw, std::size_t len, std::uint64_t fileByte) : raw_(raw), len_(len), fileByte_(fileByte) {}
    explicit ByteSource(Base64Reader b64) : b64_(b64) {}

    [[nodiscard]] std::uint64_t maxRemaining() const { return b64_ ? b64_->maxRemaining() : len_ - pos_; }
    [[nodiscard]] std::uint64_t position() const { return b64_ ? b64_->position() : fileByte_ + pos_; }
    [[nodiscard]] bool isRaw() const { return !b64_; }

    void read(std::uint8_t* out, std::size_t n, const std::string& file, const std::string& what) {
        if (b64_) {
            b64_->read(out, n, file, what);
            return;
        }
        if (n > len_ - pos_) truncated(n, file, what);
        std::memcpy(out, raw_ + pos_, n);
        pos_ += n;
    }
    // n bytes: a view of the file for raw data, else decoded into `storage`.
    std::span<const std::uint8_t> take(std::size_t n, std::vector<std::uint8_t>& storage, const std::string& file,
                                       const std::string& what) {
        if (!b64_) {
            if (n > len_ - pos_) truncated(n, file, what);
            const std::uint8_t* p = raw_ + pos_;
            pos_ += n;
            return {p, n};
        }
        if (n > b64_->maxRemaining()) {
            throw errorAtByte(file, b64_->position(),
                              "truncated data in " + what + ": expected " + std::to_string(n) +
                                  " bytes of base64-encoded data, the rest of the text can hold at most " +
                                  std::to_string(b64_->maxRemaining()));
        }
        storage.resize(n);
        b64_->read(storage.data(), n, file, what);
        return {storage.data(), n};
    }

private:
    [[noreturn]] void truncated(std::size_t n, const std::string& file, const std::string& what) const {
        throw errorAtByte(file, fileByte_ + pos_,
                          "truncated appended data in " + what + ": expected " + std::to_string(n) + " more bytes, only " +
                              std::to_string(len_ - pos_) + " remain before </AppendedData>");
    }

    const std::uint8_t* raw_ = nullptr;
    std::size_t len_ = 0, pos_ = 0;
    std::uint64_t fileByte_ = 0;
    std::optional<Base64Reader> b64_;
};

class ZStream {
public:
    ZStream() = default;
    ZStream(const ZStream&) = delete;
    ZStream& operator=(const ZStream&) = delete;
    ~ZStream() {
        if (init_) inflateEnd(&zs_);
    }
    z_stream& get() {
        if (!init_) {
            std::memset(&zs_, 0, sizeof zs_);
            if (inflateInit(&zs_) != Z_OK) throw std::bad_alloc();
            init_ = true;
        } else {
            inflateReset(&zs_);
        }
        return zs_;
    }

private:
    z_stream zs_{};
    bool init_ = false;
};

// Inflates one vtkZLibDataCompressor block, which must fill `out` exactly.
void inflateBlock(ZStream& stream, const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen,
                  const std::string& file, std::uint64_t inByte, std::uint64_t blockIndex, const std::string& what) {
    z_stream& zs = stream.get();
    zs.next_in = const_cast<Bytef*>(in);
    zs.next_out = out;
    std::size_t inLeft = inLen, outLeft = outLen;
    int rc = Z_OK;
    // zlib counts in uInt (32 bits): feed huge blocks in pieces. Stop at the end of the stream, on an error, or
    // when no progress is possible (input used up: truncated; output full: the block inflates to too much).
    for (;;) {
        const auto ai = static_cast<uInt>(std::min<std::size_t>(inLeft, 1u << 30));
        const auto ao = static_cast<uInt>(std::min<std::size_t>(outLeft, 1u << 30));
        zs.avail_in = ai;
        zs.avail_out = ao;
        rc = inflate(&zs, Z_NO_FLUSH);
        inLeft -= ai - zs.avail_in;
        outLeft -= ao - zs.avail_out;
        const bool progress = ai != zs.avail_in || ao != zs.avail_out;
        if (rc != Z_OK || !progress) break;
    }
    const std::string block = "zlib block " + std::to_string(blockIndex) + " of " + what;
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) {
        throw errorAtByte(file, inByte, "corrupt zlib data in " + block + ": " + (zs.msg ? zs.msg : "invalid stream"));
    }
    if (rc != Z_STREAM_END) {
        if (outLeft == 0) {
            throw errorAtByte(file, inByte,
                              "corrupt zlib data in " + block + ": it inflates to more than the " + std::to_string(outLen) +
                                  " bytes its header declares");
        }
        throw errorAtByte(file, inByte,
                          "corrupt or truncated zlib data in " + block + ": the stream ends early (" +
                              std::to_string(outLen - outLeft) + " of " + std::to_string(outLen) + " bytes)");
    }
    if (outLeft != 0) {
        throw errorAtByte(file, inByte,
                          "corrupt zlib data in " + block + ": it inflates to " + std::to_string(outLen - outLeft) +
                              " bytes, its header declares " + std::to_string(outLen));
    }
}

// Runs work(begin, end, worker) over [0, n) on up to `threads` threads (contiguous ranges; worker 0 is the calling
// thread). The exception of the lowest range wins, so messages do not depend on timing.
template <typename Work>
void parallelRanges(std::uint64_t n, unsigned threads, Work&& work) {
    if (threads <= 1 || n < 2) {
        work(0, n, 0u);
        return;
    }
    threads = static_cast<unsigned>(std::min<std::uint64_t>(threads, n));
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    auto range = [&](unsigned t) {
        try {
            work(n * t / threads, n * (t + 1) / threads, t);
        } catch (...) {
            errors[t] = std::current_exception();
        }
    };
    for (unsigned t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(range, t);
        } catch (const std::system_error&) {
            range(t);  // no thread available: do it here
        }
    }
    range(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors) {
        if (e) std::rethrow_exception(e);
    }
}

unsigned workerCount() {
    static const unsigned n = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    return n;
}

struct Piece {
    std::size_t pointCount = 0, cellCount = 0;
    std::vector<double> points;
    std::vector<std::int64_t> connectivity, offsets;
    std::vector<std::uint8_t> types;
    std::vector<DataArray> pointData, cellData;
    std::uint64_t pointDataByte = 0, cellDataByte = 0, byte = 0;
};

class VtuReader {
public:
    VtuReader(std::span<const std::uint8_t> bytes, const std::string& name) : file_(bytes), name_(name) {}
    RawGrid read();

private:
    void parseXml();
    void readHeaderAttributes(pugi::xml_node root);
    Piece readPiece(pugi::xml_node piece, std::size_t index);
    std::vector<DataArray> readDataArrays(pugi::xml_node parent, std::uint64_t tuples, const std::string& where,
                                          const std::string& kind);
    ArrayDesc describe(pugi::xml_node node, const std::string& what);
    std::optional<ArrayDesc> describeOptional(pugi::xml_node node, const std::string& what, std::string* skipReason);

    // Values of an array, `count` of them, into doubles / int64; `where` is set to the locator of value i.
    void readDoubles(const ArrayDesc& a, std::uint64_t count, std::vector<double>& out, Locator* where);
    void readInt64s(const ArrayDesc& a, std::uint64_t count, std::vector<std::int64_t>& out, Locator* where);
    // Decodes (base64), inflates (zlib) and delivers the bytes of a binary or appended array of `count` values to
    // sink(bytes, firstValue, valueCount), possibly from several threads at once for disjoint ranges.
    // `prepare` runs once every header has been checked against `count` and the file, before the first sink:
    // the caller allocates its output there, never on the word of an unchecked header.
    using Sink = std::function<void(const std::uint8_t*, std::size_t, std::size_t)>;
    Decoded decodeBinary(const ArrayDesc& a, std::uint64_t count, const std::function<void()>& prepare, const Sink& sink);
    std::pair<const char*, std::size_t> textOf(const ArrayDesc& a, std::uint64_t* byte) const;
    Locator locatorFor(const ArrayDesc& a, const Decoded* d) const;
    std::uint64_t readWord(ByteSource& src, const std::string& what);

    [[nodiscard]] std::uint64_t byteOf(const char* p) const {
        if (p >= xml_.data() && p <= xml_.data() + xml_.size()) return static_cast<std::uint64_t>(p - xml_.data());
        return 0;
    }
    [[nodiscard]] std::uint64_t nodeByte(pugi::xml_node n) const {
        const std::uint64_t b = byteOf(n.name());
        return b > 0 ? b - 1 : 0;  // the '<'
    }
    [[nodiscard]] InputError errorAtNode(pugi::xml_node n, const std::string& what) const {
        return errorAtByte(name_, nodeByte(n), what);
    }

    std::span<const std::uint8_t> file_;
    const std::string& name_;
    std::vector<char> xml_;
    pugi::xml_document doc_;
    bool swap_ = false;
    std::size_t headerSize_ = 4;
    Compressor compressor_ = Compressor::None;
    bool hasAppended_ = false;
    bool appendedBase64_ = false;
    std::size_t appStart_ = 0, appEnd_ = 0;  // [start, end): the bytes after '_' up to </AppendedData>
    std::uint64_t appendedByte_ = 0;         // the <AppendedData> element
    std::vector<std::string> warnings_;
};

void VtuReader::parseXml() {
    const std::size_t tag = findBytes(file_, "<AppendedData");
    std::size_t xmlEnd = file_.size();
    std::string closing;
    if (tag != std::string_view::npos) {
        appendedByte_ = tag;
        std::size_t gt = tag;
        while (gt < file_.size() && file_[gt] != '>') ++gt;
        if (gt >= file_.size()) {
            throw errorAtByte(name_, tag, "the file is truncated inside the <AppendedData> start tag");
        }
        if (file_[gt - 1] != '/') {
            hasAppended_ = true;
            std::size_t u = gt + 1;
            while (u < file_.size() && isSpace(file_[u])) ++u;
            if (u >= file_.size()) {
                throw errorAtByte(name_, u, "the file is truncated after <AppendedData>: expected '_' and the data");
            }
            if (file_[u] != '_') {
                throw errorAtByte(name_, u, "expected '_' marking the start of the appended data after <AppendedData>");
            }
            appStart_ = u + 1;
            const std::size_t close = rfindBytes(file_, "</AppendedData>", appStart_);
            if (close == std::string_view::npos) {
                throw errorAtByte(name_, file_.size(),
                                  "the file is truncated: the appended data is not followed by </AppendedData> "
                                  "(the file ends at byte " + std::to_string(file_.size()) + ")");
            }
            if (findBytes(file_, "</VTKFile>", close) == std::string_view::npos) {
                throw errorAtByte(name_, file_.size(), "the file is truncated: </VTKFile> is missing after </AppendedData>");
            }
            appEnd_ = close;
            xmlEnd = gt + 1;
            closing = "</AppendedData></VTKFile>";
        }
    }
    xml_.resize(xmlEnd + closing.size());
    if (xmlEnd) std::memcpy(xml_.data(), file_.data(), xmlEnd);
    if (!closing.empty()) std::memcpy(xml_.data() + xmlEnd, closing.data(), closing.size());

    const unsigned flags = pugi::parse_default & ~pugi::parse_eol;
    const pugi::xml_parse_result result = doc_.load_buffer_inplace(xml_.data(), xml_.size(), flags, pugi::encoding_utf8);
    if (!result) {
        const auto at = std::min<std::uint64_t>(static_cast<std::uint64_t>(result.offset), xmlEnd);
        std::string what = std::string("malformed XML: ") + result.description();
        if (at >= xmlEnd) what += hasAppended_ ? " (elements not closed before <AppendedData>)" : " (is the file truncated?)";
        throw errorAtByte(name_, at, what);
    }
}

void VtuReader::readHeaderAttributes(pugi::xml_node root) {
    const std::string_view byteOrder = root.attribute("byte_order").value();
    if (byteOrder == "BigEndian") {
        swap_ = std::endian::native == std::endian::little;
    } else if (byteOrder == "LittleEndian" || byteOrder.empty()) {
        swap_ = std::endian::native == std::endian::big;
    } else {
        throw errorAtNode(root, "unknown byte_order \"" + std::string(byteOrder) + "\": expected LittleEndian or BigEndian");
    }
    const std::string_view header = root.attribute("header_type").value();
    if (header == "UInt64") {
        headerSize_ = 8;
    } else if (header == "UInt32" || header.empty()) {
        headerSize_ = 4;
    } else {
        throw errorAtNode(root, "unsupported header_type \"" + std::string(header) + "\": expected UInt32 or UInt64");
    }
    const std::string_view comp = root.attribute("compressor").value();
    if (comp.empty()) {
        compressor_ = Compressor::None;
    } else if (comp == "vtkZLibDataCompressor") {
        compressor_ = Compressor::ZLib;
    } else if (comp == "vtkLZ4DataCompressor" || comp == "vtkLZMADataCompressor") {
        throw errorAtNode(root, "unsupported compressor " + std::string(comp) +
                                    ": ugvr reads uncompressed and zlib-compressed (vtkZLibDataCompressor) files; "
                                    "re-save the file with zlib or no compression");
    } else {
        throw errorAtNode(root, "unknown compressor \"" + std::string(comp) +
                                    "\": ugvr reads uncompressed and zlib-compressed (vtkZLibDataCompressor) files");
    }
    if (hasAppended_) {
        const pugi::xml_node app = root.child("AppendedData");
        const std::string_view enc = app.attribute("encoding").value();
        if (enc == "base64") {
            appendedBase64_ = true;
        } else if (enc == "raw") {
            appendedBase64_ = false;
        } else {
            throw errorAtNode(app, "unknown AppendedData encoding \"" + std::string(enc) + "\": expected raw or base64");
        }
    }
}

std::optional<ArrayDesc> VtuReader::describeOptional(pugi::xml_node node, const std::string& what, std::string* skipReason) {
    ArrayDesc a;
    a.node = node;
    a.what = what;
    a.name = node.attribute("Name").value();
    a.byte = nodeByte(node);
    const std::string_view type = node.attribute("type").value();
    const auto t = scalarTypeFromXml(type);
    if (!t) {
        if (skipReason) {
            *skipReason = type.empty() ? "it has no type attribute" : "its type " + std::string(type) + " is not numeric or not supported";
            return std::nullopt;
        }
        throw errorAtNode(node, what + ": unsupported data type \"" + std::string(type) +
                                    "\": expected Int8..Int64, UInt8..UInt64, Float32 or Float64");
    }
    a.type = *t;
    if (const auto nc = node.attribute("NumberOfComponents")) {
        std::uint64_t n = 0;
        if (!parseUInt64(nc.value(), n) || n == 0 || n > (1u << 20)) {
            throw errorAtNode(node, what + ": invalid NumberOfComponents \"" + std::string(nc.value()) +
                                        "\": expected a positive integer");
        }
        a.components = n;
    }
    const std::string_view format = node.attribute("format").value();
    if (format == "ascii") {
        a.format = Format::Ascii;
    } else if (format == "binary") {
        a.format = Format::Binary;
    } else if (format == "appended") {
        a.format = Format::Appended;
        if (!hasAppended_) {
            throw errorAtNode(node, what + " has format=\"appended\" but the file has no <AppendedData> section");
        }
        const auto off = node.attribute("offset");
        if (!off || !parseUInt64(off.value(), a.offset)) {
            throw errorAtNode(node, what + ": format=\"appended\" needs a valid offset attribute, got \"" +
                                        std::string(off.value()) + "\"");
        }
    } else {
        throw errorAtNode(node, what + ": unknown format \"" + std::string(format) + "\": expected ascii, binary or appended");
    }
    return a;
}

ArrayDesc VtuReader::describe(pugi::xml_node node, const std::string& what) {
    return *describeOptional(node, what, nullptr);
}

std::uint64_t VtuReader::readWord(ByteSource& src, const std::string& what) {
    std::uint8_t b[8];
    src.read(b, headerSize_, name_, what);
    if (headerSize_ == 4) {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        if (swap_) v = __builtin_bswap32(v);
        return v;
    }
    std::uint64_t v;
    std::memcpy(&v, b, 8);
    if (swap_) v = __builtin_bswap64(v);
    return v;
}

Decoded VtuReader::decodeBinary(const ArrayDesc& a, std::uint64_t count, const std::function<void()>& prepare,
                                const Sink& sink) {
    const std::size_t valueSize = scalarSize(a.type);
    const auto expected = checkedMul(count, valueSize);
    if (!expected) throw errorAtNode(a.node, a.what + ": the declared size overflows");
    const std::uint64_t expectedBytes = *expected;
    Decoded d;
    std::optional<ByteSource> src;
    if (a.format == Format::Binary) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        src.emplace(Base64Reader(text, text + len, textByte));
    } else {
        const std::uint64_t abs = appStart_ + a.offset;
        if (a.offset > appEnd_ - appStart_) {
            throw errorAtNode(a.node, a.what + ": appended data offset " + std::to_string(a.offset) +
                                          " is past the end of the appended data (" +
                                          std::to_string(appEnd_ - appStart_) + " bytes; is the file truncated?)");
        }
        if (appendedBase64_) {
            const char* base = reinterpret_cast<const char*>(file_.data());
            src.emplace(Base64Reader(base + abs, base + appEnd_, abs));
        } else {
            src.emplace(file_.data() + abs, appEnd_ - abs, abs);
        }
    }
    ByteSource& s = *src;
    const std::uint64_t arrayStart = s.position();
    const std::string valuesText = " (" + std::to_string(count) + " values of " + scalarTypeName(a.type) + ")";
    if (compressor_ == Compressor::None) {
        const std::uint64_t n = readWord(s, a.what);
        if (n != expectedBytes) {
            throw errorAtByte(name_, arrayStart,
                              a.what + ": the data header declares " + std::to_string(n) + " bytes, expected " +
                                  std::to_string(expectedBytes) + valuesText);
        }
        if (n > s.maxRemaining()) {
            throw errorAtByte(name_, arrayStart,
                              a.what + ": truncated data: " + std::to_string(n) + " bytes declared, at most " +
                                  std::to_string(s.maxRemaining()) + " are present");
        }
        d.exact = s.isRaw();
        d.firstByte = s.position();
        const auto data = s.take(static_cast<std::size_t>(n), d.storage, name_, a.what);
        prepare();
        // Large raw arrays are converted on all cores.
        const std::uint64_t chunks = count >= (1u << 18) ? workerCount() : 1;
        parallelRanges(chunks, workerCount(), [&](std::uint64_t c0, std::uint64_t c1, unsigned) {
            const std::uint64_t v0 = count * c0 / chunks, v1 = count * c1 / chunks;
            sink(data.data() + v0 * valueSize, static_cast<std::size_t>(v0), static_cast<std::size_t>(v1 - v0));
        });
        d.storage.clear();
        d.storage.shrink_to_fit();
        return d;
    }
    // vtkZLibDataCompressor: [nblocks][blocksize][lastblocksize][csize_0 .. csize_{n-1}] then the blocks.
    const std::uint64_t nblocks = readWord(s, a.what);
    const std::uint64_t blockSize = readWord(s, a.what);
    const std::uint64_t lastSize = readWord(s, a.what);
    if (nblocks > s.maxRemaining() / headerSize_) {
        throw errorAtByte(name_, arrayStart,
                          a.what + ": corrupt compression header: " + std::to_string(nblocks) +
                              " blocks declared, far more than the file holds");
    }
    if (nblocks > 0 && (blockSize == 0 || lastSize > blockSize)) {
        throw errorAtByte(name_, arrayStart,
                          a.what + ": corrupt compression header: block size " + std::to_string(blockSize) +
                              ", last block size " + std::to_string(lastSize));
    }
    std::vector<std::uint64_t> inStart(static_cast<std::size_t>(nblocks) + 1, 0);
    for (std::uint64_t b = 0; b < nblocks; ++b) {
        const auto sum = checkedAdd(inStart[b], readWord(s, a.what));
        if (!sum) throw errorAtByte(name_, arrayStart, a.what + ": corrupt compression header: block sizes overflow");
        inStart[b + 1] = *sum;
    }
    const std::uint64_t totalIn = inStart[nblocks];
    std::uint64_t totalOut = 0;
    if (nblocks > 0) {
        const auto full = checkedMul(nblocks - 1, blockSize);
        const auto total = full ? checkedAdd(*full, lastSize == 0 ? blockSize : lastSize) : std::nullopt;
        if (!total) throw errorAtByte(name_, arrayStart, a.what + ": corrupt compression header: sizes overflow");
        totalOut = *total;
    }
    if (totalOut != expectedBytes) {
        throw errorAtByte(name_, arrayStart,
                          a.what + ": the compression header declares " + std::to_string(totalOut) +
                              " uncompressed bytes, expected " + std::to_string(expectedBytes) + valuesText);
    }
    if (totalIn > s.maxRemaining()) {
        throw errorAtByte(name_, s.position(),
                          a.what + ": truncated data: the compression header declares " + std::to_string(totalIn) +
                              " compressed bytes, at most " + std::to_string(s.maxRemaining()) + " are present");
    }
    auto blockOut = [&](std::uint64_t b) { return (b + 1 == nblocks && lastSize != 0) ? lastSize : blockSize; };
    for (std::uint64_t b = 0; b < nblocks; ++b) {
        if (blockOut(b) / kMaxDeflateRatio > inStart[b + 1] - inStart[b] + 1) {
            throw errorAtByte(name_, arrayStart,
                              a.what + ": corrupt compression header: block " + std::to_string(b) + " claims to inflate " +
                                  std::to_string(inStart[b + 1] - inStart[b]) + " bytes to " +
                                  std::to_string(blockOut(b)) + ", more than zlib can compress");
        }
    }
    std::vector<std::uint8_t> inStorage;
    const std::uint64_t inByte = s.position();
    const auto in = s.take(static_cast<std::size_t>(totalIn), inStorage, name_, a.what);
    const bool raw = s.isRaw();
    prepare();
    // Blocks that hold whole values are inflated into a small buffer and converted at once (cache-warm, no
    // array-sized intermediate); otherwise the whole array is inflated first.
    const bool aligned = blockSize % valueSize == 0;
    std::vector<std::uint8_t> whole;
    if (!aligned) whole.resize(static_cast<std::size_t>(totalOut));
    const unsigned threads = nblocks >= 16 ? workerCount() : 1;
    parallelRanges(nblocks, threads, [&](std::uint64_t b0, std::uint64_t b1, unsigned) {
        ZStream zs;
        std::vector<std::uint8_t> scratch;
        for (std::uint64_t b = b0; b < b1; ++b) {
            const std::uint64_t outSize = blockOut(b);
            std::uint8_t* dst;
            if (aligned) {
                // A single block may declare any block size >= its own size: never allocate more than it holds.
                scratch.resize(static_cast<std::size_t>(std::min(blockSize, totalOut)));
                dst = scratch.data();
            } else {
                dst = whole.data() + b * blockSize;
            }
            inflateBlock(zs, in.data() + inStart[b], static_cast<std::size_t>(inStart[b + 1] - inStart[b]), dst,
                         static_cast<std::size_t>(outSize), name_, raw ? inByte + inStart[b] : arrayStart, b, a.what);
            if (aligned) {
                sink(dst, static_cast<std::size_t>(b * (blockSize / valueSize)), static_cast<std::size_t>(outSize / valueSize));
            }
        }
    });
    if (!aligned && count > 0) sink(whole.data(), 0, static_cast<std::size_t>(count));
    d.exact = false;
    d.firstByte = arrayStart;
    return d;
}

std::pair<const char*, std::size_t> VtuReader::textOf(const ArrayDesc& a, std::uint64_t* byte) const {
    const pugi::xml_text t = a.node.text();
    if (!t) {
        *byte = a.byte;
        return {"", 0};
    }
    const char* p = t.get();
    *byte = byteOf(p);
    return {p, std::strlen(p)};
}

Locator VtuReader::locatorFor(const ArrayDesc& a, const Decoded* d) const {
    if (a.format == Format::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        return [text = text, len = len, textByte](std::size_t i) {
            std::size_t p = 0, k = 0;
            while (true) {
                while (p < len && isSpace(static_cast<unsigned char>(text[p]))) ++p;
                if (p >= len || k == i) break;
                while (p < len && !isSpace(static_cast<unsigned char>(text[p]))) ++p;
                ++k;
            }
            return Position::byte(textByte + p);
        };
    }
    if (d && d->exact) {
        const std::uint64_t first = d->firstByte;
        const std::size_t size = scalarSize(a.type);
        return [first, size](std::size_t i) { return Position::byte(first + i * size); };
    }
    const std::uint64_t start = d ? d->firstByte : a.byte;
    return [start](std::size_t) { return Position::byte(start); };
}

namespace {

template <typename T, typename Parse>
void parseAsciiValues(const char* text, std::size_t len, std::uint64_t textByte, std::uint64_t count, std::vector<T>& out,
                      const std::string& file, const std::string& what, Parse parse) {
    if (count > (len + 1) / 2) {
        throw errorAtByte(file, textByte,
                          what + ": " + std::to_string(count) + " values expected, but its text (" + std::to_string(len) +
                              " characters) can hold at most " + std::to_string((len + 1) / 2));
    }
    resizeLarge(out, static_cast<std::size_t>(count));
    std::size_t p = 0;
    for (std::uint64_t k = 0; k < count; ++k) {
        while (p < len && isSpace(static_cast<unsigned char>(text[p]))) ++p;
        if (p >= len) {
            throw errorAtByte(file, textByte + p,
                              what + ": the ascii data ends after " + std::to_string(k) + " values, expected " +
                                  std::to_string(count));
        }
        const std::size_t start = p;
        while (p < len && !isSpace(static_cast<unsigned char>(text[p]))) ++p;
        const std::string_view token(text + start, p - start);
        if (!parse(token, out[static_cast<std::size_t>(k)])) {
            throw errorAtByte(file, textByte + start,
                              what + ": invalid number \"" + std::string(token.substr(0, 40)) + "\" (value " +
                                  std::to_string(k) + ")");
        }
    }
    while (p < len && isSpace(static_cast<unsigned char>(text[p]))) ++p;
    if (p < len) {
        throw errorAtByte(file, textByte + p, what + ": more values than the " + std::to_string(count) + " expected");
    }
}

} // namespace

void VtuReader::readDoubles(const ArrayDesc& a, std::uint64_t count, std::vector<double>& out, Locator* where) {
    if (a.format == Format::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        parseAsciiValues<double>(text, len, textByte, count, out, name_, a.what,
                                 [](std::string_view t, double& v) { return parseDouble(t, v); });
        if (where) *where = locatorFor(a, nullptr);
        return;
    }
    if (count > kMaxDeflateRatio * file_.size() + 1024) {
        throw errorAtNode(a.node, a.what + ": " + std::to_string(count) + " values expected, far more than the file can hold");
    }
    double* dst = nullptr;
    const auto prepare = [&] {
        resizeLarge(out, static_cast<std::size_t>(count));
        dst = out.data();
    };
    const Decoded d = decodeBinary(a, count, prepare, [&](const std::uint8_t* p, std::size_t first, std::size_t n) {
        convertToDouble(p, n, a.type, swap_, dst + first);
    });
    if (where) *where = locatorFor(a, &d);
}

void VtuReader::readInt64s(const ArrayDesc& a, std::uint64_t count, std::vector<std::int64_t>& out, Locator* where) {
    if (!isIntegerType(a.type)) {
        throw errorAtNode(a.node, a.what + " has type " + scalarTypeName(a.type) + ": expected an integer type");
    }
    if (a.format == Format::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        parseAsciiValues<std::int64_t>(text, len, textByte, count, out, name_, a.what,
                                       [](std::string_view t, std::int64_t& v) { return parseInt64(t, v); });
        if (where) *where = locatorFor(a, nullptr);
        return;
    }
    if (count > kMaxDeflateRatio * file_.size() + 1024) {
        throw errorAtNode(a.node, a.what + ": " + std::to_string(count) + " values expected, far more than the file can hold");
    }
    std::int64_t* dst = nullptr;
    const auto prepare = [&] {
        resizeLarge(out, static_cast<std::size_t>(count));
        dst = out.data();
    };
    std::mutex badMutex;
    std::size_t bad = static_cast<std::size_t>(count);
    const Decoded d = decodeBinary(a, count, prepare, [&](const std::uint8_t* p, std::size_t first, std::size_t n) {
        const std::size_t r = convertToInt64(p, n, a.type, swap_, dst + first);
        if (r != n) {
            const std::lock_guard<std::mutex> lock(badMutex);
            bad = std::min(bad, first + r);
        }
    });
    const Locator loc = locatorFor(a, &d);
    if (bad != count) throw errorAt(name_, loc(bad), a.what + ": value " + std::to_string(bad) + " is too large");
    if (where) *where = loc;
}

std::vector<DataArray> VtuReader::readDataArrays(pugi::xml_node parent, std::uint64_t tuples, const std::string& where,
                                                 const std::string& kind) {
    std::vector<DataArray> arrays;
    if (!parent) return arrays;
    for (pugi::xml_node n : parent.children("DataArray")) {
        const std::string arrayName = n.attribute("Name").value();
        std::string reason;
        auto desc = describeOptional(n, kind + " array '" + arrayName + "'", &reason);
        if (!desc) {
            warnings_.push_back(name_ + ": skipped " + kind + " array '" + arrayName + "' (" + where + "): " + reason);
            continue;
        }
        const auto count = checkedMul(tuples, desc->components);
        if (!count) throw errorAtNode(n, desc->what + ": the declared size overflows");
        DataArray arr;
        arr.name = arrayName;
        arr.components = static_cast<int>(desc->components);
        readDoubles(*desc, *count, arr.values, nullptr);
        arrays.push_back(std::move(arr));
    }
    return arrays;
}

Piece VtuReader::readPiece(pugi::xml_node node, std::size_t index) {
    Piece piece;
    piece.byte = nodeByte(node);
    const std::string where = "piece " + std::to_string(index);
    std::uint64_t np = 0, nc = 0;
    if (!parseUInt64(node.attribute("NumberOfPoints").value(), np)) {
        throw errorAtNode(node, "<Piece> needs a NumberOfPoints attribute (a non-negative integer), got \"" +
                                    std::string(node.attribute("NumberOfPoints").value()) + "\"");
    }
    if (!parseUInt64(node.attribute("NumberOfCells").value(), nc)) {
        throw errorAtNode(node, "<Piece> needs a NumberOfCells attribute (a non-negative integer), got \"" +
                                    std::string(node.attribute("NumberOfCells").value()) + "\"");
    }
    // Every point needs at least 3 bytes of data somewhere (compressed or not) and every cell a type byte: a header
    // that claims more than the file could hold is rejected before anything is allocated.
    const std::uint64_t budget = static_cast<std::uint64_t>(file_.size()) * kMaxDeflateRatio + 1024;
    if (np > budget / 3 || nc > budget) {
        throw errorAtNode(node, "<Piece> declares " + std::to_string(np) + " points and " + std::to_string(nc) +
                                    " cells, far more than a file of " + std::to_string(file_.size()) + " bytes can hold");
    }
    piece.pointCount = static_cast<std::size_t>(np);
    piece.cellCount = static_cast<std::size_t>(nc);

    // Points.
    RawGrid g;
    g.source = name_;
    Locator pointLoc = [b = piece.byte](std::size_t) { return Position::byte(b); };
    const pugi::xml_node pointsNode = node.child("Points");
    const pugi::xml_node pointsArray = pointsNode.child("DataArray");
    if (!pointsArray) {
        if (np > 0) throw errorAtNode(pointsNode ? pointsNode : node, where + " has " + std::to_string(np) + " points but no <Points> data array");
    } else {
        ArrayDesc a = describe(pointsArray, "the points array");
        if (a.components != 3) {
            throw errorAtNode(pointsArray, "the points array has " + std::to_string(a.components) +
                                               " components, expected 3 (x, y, z)");
        }
        readDoubles(a, np * 3, g.points, &pointLoc);
    }
    checkFinitePoints(g, pointLoc);

    // Cells: types, then offsets, then the connectivity the offsets call for.
    const pugi::xml_node cellsNode = node.child("Cells");
    pugi::xml_node conn, offs, types;
    for (pugi::xml_node n : cellsNode.children("DataArray")) {
        const std::string_view nm = n.attribute("Name").value();
        if (nm == "connectivity") conn = n;
        else if (nm == "offsets") offs = n;
        else if (nm == "types") types = n;
        // faces / faceoffsets (polyhedra) are not needed: polyhedron cells are skipped later.
    }
    Locator typesLoc = [b = piece.byte](std::size_t) { return Position::byte(b); };
    Locator offsLoc = typesLoc, connLoc = typesLoc;
    if (nc > 0 || conn || offs || types) {
        if (!conn || !offs || !types) {
            throw errorAtNode(cellsNode ? cellsNode : node,
                              where + ": <Cells> needs the DataArrays connectivity, offsets and types (missing: " +
                                  std::string(!conn ? "connectivity " : "") + (!offs ? "offsets " : "") +
                                  (!types ? "types" : "") + ")");
        }
        ArrayDesc ta = describe(types, "the cell types array");
        ArrayDesc oa = describe(offs, "the cell offsets array");
        ArrayDesc ca = describe(conn, "the connectivity array");
        for (const ArrayDesc* a : {&ta, &oa, &ca}) {
            if (a->components != 1) throw errorAtNode(a->node, a->what + " must have 1 component");
        }
        std::vector<std::int64_t> t64;
        readInt64s(ta, nc, t64, &typesLoc);
        g.types.resize(t64.size());
        for (std::size_t i = 0; i < t64.size(); ++i) {
            if (t64[i] < 0 || t64[i] > 255) {
                throw errorAt(name_, typesLoc(i),
                              "cell " + std::to_string(i) + " has cell type " + std::to_string(t64[i]) +
                                  ", which is not a VTK cell type (see vtkCellType.h)");
            }
            g.types[i] = static_cast<std::uint8_t>(t64[i]);
        }
        std::vector<std::int64_t> ends;
        readInt64s(oa, nc, ends, &offsLoc);
        resizeLarge(g.offsets, ends.size() + 1);
        g.offsets[0] = 0;
        std::copy(ends.begin(), ends.end(), g.offsets.begin() + 1);
        for (std::size_t i = 0; i < ends.size(); ++i) {
            if (ends[i] < g.offsets[i]) {
                throw errorAt(name_, offsLoc(i),
                              "cell offsets decrease at cell " + std::to_string(i) + " (" + std::to_string(g.offsets[i]) +
                                  " then " + std::to_string(ends[i]) + "): expected non-decreasing offsets");
            }
        }
        const std::uint64_t nconn = static_cast<std::uint64_t>(g.offsets.back());
        if (nconn > budget) {
            throw errorAt(name_, offsLoc(ends.empty() ? 0 : ends.size() - 1),
                          "the cell offsets end at " + std::to_string(nconn) + ", far more connectivity entries than a file of " +
                              std::to_string(file_.size()) + " bytes can hold");
        }
        readInt64s(ca, nconn, g.connectivity, &connLoc);
    } else {
        g.offsets.assign(1, 0);
    }
    const Locator endLoc = [offsLoc](std::size_t i) { return offsLoc(i == 0 ? 0 : i - 1); };
    checkCellStructure(g, piece.pointCount, {endLoc, typesLoc, connLoc});

    piece.points = std::move(g.points);
    piece.connectivity = std::move(g.connectivity);
    piece.offsets = std::move(g.offsets);
    piece.types = std::move(g.types);

    const pugi::xml_node pd = node.child("PointData");
    const pugi::xml_node cd = node.child("CellData");
    piece.pointDataByte = pd ? nodeByte(pd) : piece.byte;
    piece.cellDataByte = cd ? nodeByte(cd) : piece.byte;
    piece.pointData = readDataArrays(pd, np, where, "point data");
    piece.cellData = readDataArrays(cd, nc, where, "cell data");
    return piece;
}

std::string arrayList(const std::vector<DataArray>& arrays) {
    if (arrays.empty()) return "none";
    std::string s;
    for (const auto& a : arrays) {
        if (!s.empty()) s += ", ";
        s += "'" + a.name + "' (" + std::to_string(a.components) + ")";
    }
    return s;
}

void appendArrays(std::vector<DataArray>& into, std::vector<DataArray>& from, bool first, const std::string& file,
                  std::uint64_t byte, std::size_t pieceIndex, const std::string& kind) {
    if (first) {
        into = std::move(from);
        return;
    }
    bool same = into.size() == from.size();
    for (std::size_t i = 0; same && i < into.size(); ++i) {
        same = into[i].name == from[i].name && into[i].components == from[i].components;
    }
    if (!same) {
        throw errorAtByte(file, byte,
                          "piece " + std::to_string(pieceIndex) + " has other " + kind + " arrays (" + arrayList(from) +
                              ") than piece 0 (" + arrayList(into) +
                              "): ugvr joins the pieces of a file into one grid and needs the same arrays in each");
    }
    for (std::size_t i = 0; i < into.size(); ++i) {
        into[i].values.insert(into[i].values.end(), from[i].values.begin(), from[i].values.end());
    }
}

RawGrid VtuReader::read() {
    parseXml();
    const pugi::xml_node root = doc_.document_element();
    if (std::string_view(root.name()) != "VTKFile") {
        throw errorAtNode(root, std::string("not a VTK XML file: the root element is <") + root.name() +
                                    ">, expected <VTKFile>");
    }
    const std::string_view type = root.attribute("type").value();
    if (type != "UnstructuredGrid") {
        std::string what;
        if (type == "PUnstructuredGrid") {
            what = "this is a parallel .pvtu index (type=\"PUnstructuredGrid\"), not an UnstructuredGrid: open one of "
                   "the .vtu pieces it lists, or merge them into one .vtu";
        } else {
            what = "this is a VTK XML " + (type.empty() ? std::string("file without a type attribute") : "\"" + std::string(type) + "\" dataset") +
                   "; ugvr reads only UnstructuredGrid (.vtu) files (convert with VTK/ParaView, e.g. "
                   "vtkAppendFilter or \"Append Datasets\", then save as .vtu)";
        }
        throw errorAtNode(root, what);
    }
    readHeaderAttributes(root);
    const pugi::xml_node ug = root.child("UnstructuredGrid");
    if (!ug) throw errorAtNode(root, "type=\"UnstructuredGrid\" but there is no <UnstructuredGrid> element");

    RawGrid grid;
    grid.source = name_;
    const pugi::xml_node firstPiece = ug.child("Piece");
    if (!firstPiece) throw errorAtNode(ug, "<UnstructuredGrid> holds no <Piece>");
    if (const pugi::xml_node pd = firstPiece.child("PointData")) grid.activePointScalars = pd.attribute("Scalars").value();
    if (const pugi::xml_node cd = firstPiece.child("CellData")) grid.activeCellScalars = cd.attribute("Scalars").value();

    std::size_t index = 0;
    for (pugi::xml_node pn : ug.children("Piece")) {
        Piece piece = readPiece(pn, index);
        const bool first = index == 0;
        if (first) {
            grid.points = std::move(piece.points);
            grid.connectivity = std::move(piece.connectivity);
            grid.offsets = std::move(piece.offsets);
            grid.types = std::move(piece.types);
        } else {
            const auto pointBase = static_cast<std::int64_t>(grid.pointCount());
            const std::int64_t connBase = grid.offsets.back();
            if (grid.pointCount() + piece.pointCount > static_cast<std::size_t>(INT64_MAX / 2)) {
                throw errorAtByte(name_, piece.byte, "too many points in all pieces together");
            }
            grid.points.insert(grid.points.end(), piece.points.begin(), piece.points.end());
            grid.connectivity.reserve(grid.connectivity.size() + piece.connectivity.size());
            for (const std::int64_t v : piece.connectivity) grid.connectivity.push_back(v + pointBase);
            for (std::size_t i = 1; i < piece.offsets.size(); ++i) grid.offsets.push_back(piece.offsets[i] + connBase);
            grid.types.insert(grid.types.end(), piece.types.begin(), piece.types.end());
        }
        appendArrays(grid.pointData, piece.pointData, first, name_, piece.pointDataByte, index, "point data");
        appendArrays(grid.cellData, piece.cellData, first, name_, piece.cellDataByte, index, "cell data");
        ++index;
    }
    grid.pieces = index;
    grid.warnings = std::move(warnings_);
    return grid;
}

} // namespace

RawGrid readVtu(std::span<const std::uint8_t> bytes, const std::string& name) {
    return io::readReportingMemory(name, [&] {
        VtuReader reader(bytes, name);
        return reader.read();
    });
}

} // namespace ugvr
