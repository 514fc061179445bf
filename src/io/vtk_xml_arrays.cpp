// The shared part of the VTK XML readers: see vtk_xml_arrays.h. (The .vtu and .vtp readers add what their
// dataset type holds: cells, or polygons and strips.)
#include "io/vtk_xml_arrays.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>

#include "io/base64.h"
#include "io/block_decompress.h"

namespace ugvr::io {

namespace {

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

} // namespace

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

std::string datasetDescription(std::string_view type) {
    if (type.empty()) return "file without a type attribute";
    std::string s = "\"";
    s.append(type).append("\" dataset");
    return s;
}

VtkXmlFile::VtkXmlFile(std::span<const std::uint8_t> bytes, const std::string& name, std::string_view datasetType,
                       const std::function<std::string(std::string_view type)>& wrongType)
    : file_(bytes), name_(name), threads_(workerCount()) {
    parseXml();
    const pugi::xml_node root = doc_.document_element();
    if (std::string_view(root.name()) != "VTKFile") {
        throw errorAtNode(root, std::string("not a VTK XML file: the root element is <") + root.name() +
                                    ">, expected <VTKFile>");
    }
    const std::string_view type = root.attribute("type").value();
    if (type != datasetType) throw errorAtNode(root, wrongType(type));
    readStorageAttributes(root);
    dataset_ = root.child(std::string(datasetType).c_str());
    if (!dataset_) {
        throw errorAtNode(root, "type=\"" + std::string(datasetType) + "\" but there is no <" + std::string(datasetType) +
                                    "> element");
    }
}

void VtkXmlFile::parseXml() {
    const std::size_t tag = findBytes(file_, "<AppendedData");
    std::size_t xmlEnd = file_.size();
    std::string closing;
    if (tag != std::string_view::npos) {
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

void VtkXmlFile::readStorageAttributes(pugi::xml_node root) {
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
    } else if (comp == "vtkLZ4DataCompressor") {
        compressor_ = Compressor::LZ4;
    } else if (comp == "vtkLZMADataCompressor") {
        compressor_ = Compressor::LZMA;
    } else {
        throw errorAtNode(root, "unknown compressor \"" + std::string(comp) +
                                    "\": ugvr reads uncompressed files and vtkZLibDataCompressor, vtkLZ4DataCompressor "
                                    "and vtkLZMADataCompressor");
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

std::optional<XmlArray> VtkXmlFile::describeOptional(pugi::xml_node node, const std::string& what,
                                                     std::string* skipReason) const {
    XmlArray a;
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
        a.format = ArrayFormat::Ascii;
    } else if (format == "binary") {
        a.format = ArrayFormat::Binary;
    } else if (format == "appended") {
        a.format = ArrayFormat::Appended;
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

XmlArray VtkXmlFile::describe(pugi::xml_node node, const std::string& what) const {
    return *describeOptional(node, what, nullptr);
}

std::uint64_t VtkXmlFile::readWord(ByteSource& src, const std::string& what) {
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

std::optional<std::uint64_t> VtkXmlFile::appendedWord(std::uint64_t at, std::uint64_t k) const {
    if (at > appEnd_ || k >= (appEnd_ - at) / headerSize_) return std::nullopt;
    return decodeWord(file_.data() + at + k * headerSize_);
}

std::optional<std::span<const std::uint8_t>> VtkXmlFile::encodedData(const XmlArray& a) const {
    if (a.format != ArrayFormat::Appended) {
        std::uint64_t byte = 0;
        const auto [text, len] = textOf(a, &byte);
        return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text), len);
    }
    if (a.offset > appEnd_ - appStart_) return std::nullopt;
    const std::uint64_t at = appStart_ + a.offset;
    if (appendedBase64_) {
        {
            const std::lock_guard lock(endsMutex_);
            for (const auto& [offset, end] : encodedEnds_)
                if (offset == a.offset) return file_.subspan(static_cast<std::size_t>(at), static_cast<std::size_t>(end - at));
        }
        return encodedBase64(at);
    }
    std::uint64_t length = 0;  // of the header and the data it declares
    if (compressor_ == Compressor::None) {
        const auto n = appendedWord(at, 0);
        if (!n) return std::nullopt;
        length = headerSize_ + *n;
    } else {
        const auto nblocks = appendedWord(at, 0);
        if (!nblocks || *nblocks > (appEnd_ - at) / headerSize_) return std::nullopt;
        length = (3 + *nblocks) * headerSize_;
        for (std::uint64_t b = 0; b < *nblocks; ++b) {
            const auto size = appendedWord(at, 3 + b);
            const auto sum = size ? checkedAdd(length, *size) : std::nullopt;
            if (!sum) return std::nullopt;
            length = *sum;
        }
    }
    if (length < headerSize_ || length > appEnd_ - at) return std::nullopt;
    return file_.subspan(static_cast<std::size_t>(at), static_cast<std::size_t>(length));
}

std::optional<std::span<const std::uint8_t>> VtkXmlFile::appendedFrom(const XmlArray& a) const {
    if (a.format != ArrayFormat::Appended || a.offset > appEnd_ - appStart_) return std::nullopt;
    const std::uint64_t at = appStart_ + a.offset;
    return file_.subspan(static_cast<std::size_t>(at), static_cast<std::size_t>(appEnd_ - at));
}

// Base64 data: the header and the data it declares are decoded (not inflated, not converted) to find where their
// text ends.
std::optional<std::span<const std::uint8_t>> VtkXmlFile::encodedBase64(std::uint64_t at) const {
    const char* base = reinterpret_cast<const char*>(file_.data());
    Base64Reader text(base + at, base + appEnd_, at);
    const std::string what = "an array";
    auto word = [&] {
        std::uint8_t b[8];
        text.read(b, headerSize_, name_, what);
        return decodeWord(b);
    };
    try {
        std::uint64_t length = 0;
        if (compressor_ == Compressor::None) {
            length = word();
        } else {
            const std::uint64_t nblocks = word();
            (void)word(), (void)word();
            if (nblocks > text.maxRemaining() / headerSize_) return std::nullopt;
            for (std::uint64_t b = 0; b < nblocks; ++b) {
                const auto sum = checkedAdd(length, word());
                if (!sum) return std::nullopt;
                length = *sum;
            }
        }
        if (length > text.maxRemaining()) return std::nullopt;
        std::vector<std::uint8_t> scratch(std::min<std::uint64_t>(length, 1u << 16));
        for (std::uint64_t done = 0; done < length;) {
            const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(length - done, scratch.size()));
            text.read(scratch.data(), n, name_, what);
            done += n;
        }
    } catch (const InputError&) {
        return std::nullopt;
    }
    return file_.subspan(static_cast<std::size_t>(at), static_cast<std::size_t>(text.position() - at));
}

void VtkXmlFile::noteEncodedEnd(const XmlArray& a, const ByteSource& s) {
    if (a.format != ArrayFormat::Appended || !appendedBase64_) return;
    const std::lock_guard lock(endsMutex_);
    encodedEnds_.emplace_back(a.offset, s.position());
}

std::uint64_t VtkXmlFile::decodeWord(const std::uint8_t* p) const {
    if (headerSize_ == 4) {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return swap_ ? __builtin_bswap32(v) : v;
    }
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return swap_ ? __builtin_bswap64(v) : v;
}

std::string VtkXmlFile::storageKey() const {
    return {static_cast<char>(swap_), static_cast<char>(headerSize_), static_cast<char>(compressor_),
            static_cast<char>(appendedBase64_)};
}

ByteSource VtkXmlFile::sourceOf(const XmlArray& a) const {
    if (a.format == ArrayFormat::Binary) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        return ByteSource(Base64Reader(text, text + len, textByte));
    }
    const std::uint64_t abs = appStart_ + a.offset;
    if (a.offset > appEnd_ - appStart_) {
        throw errorAtNode(a.node, a.what + ": appended data offset " + std::to_string(a.offset) +
                                      " is past the end of the appended data (" + std::to_string(appEnd_ - appStart_) +
                                      " bytes; is the file truncated?)");
    }
    if (appendedBase64_) {
        const char* base = reinterpret_cast<const char*>(file_.data());
        return ByteSource(Base64Reader(base + abs, base + appEnd_, abs));
    }
    return ByteSource(file_.data() + abs, appEnd_ - abs, abs);
}

std::uint64_t VtkXmlFile::declaredValueCount(const XmlArray& a) {
    if (a.format == ArrayFormat::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        std::uint64_t tokens = 0;
        for (std::size_t p = 0; p < len; ++p) {
            tokens += !isSpace(static_cast<unsigned char>(text[p])) &&
                      (p == 0 || isSpace(static_cast<unsigned char>(text[p - 1])));
        }
        return tokens;
    }
    ByteSource s = sourceOf(a);
    const std::uint64_t arrayStart = s.position();
    std::optional<std::uint64_t> bytes;
    if (compressor_ == Compressor::None) {
        bytes = readWord(s, a.what);
    } else {
        const std::uint64_t nblocks = readWord(s, a.what);
        const std::uint64_t blockSize = readWord(s, a.what);
        const std::uint64_t lastSize = readWord(s, a.what);
        bytes = 0;
        if (nblocks > 0) {
            const auto full = checkedMul(nblocks - 1, blockSize);
            bytes = full ? checkedAdd(*full, lastSize == 0 ? blockSize : lastSize) : std::nullopt;
        }
    }
    const std::size_t valueSize = scalarSize(a.type);
    if (!bytes || *bytes % valueSize != 0 || *bytes / valueSize > valueBudget()) {
        throw errorAtByte(name_, arrayStart,
                          a.what + ": corrupt data header: it declares " + (bytes ? std::to_string(*bytes) : "too many") +
                              " bytes, which is not a whole number of " + scalarTypeName(a.type) +
                              " values a file of " + std::to_string(file_.size()) + " bytes can hold");
    }
    return *bytes / valueSize;
}

DecodedBytes VtkXmlFile::decodeBinary(const XmlArray& a, std::uint64_t count, const std::function<void()>& prepare,
                                      const Sink& sink) {
    const std::size_t valueSize = scalarSize(a.type);
    const auto expected = checkedMul(count, valueSize);
    if (!expected) throw errorAtNode(a.node, a.what + ": the declared size overflows");
    const std::uint64_t expectedBytes = *expected;
    ByteSource s = sourceOf(a);
    if (compressor_ != Compressor::None) return decodeCompressed(a, count, s, prepare, sink);
    const std::uint64_t arrayStart = s.position();
    const std::string valuesText = " (" + std::to_string(count) + " values of " + scalarTypeName(a.type) + ")";
    DecodedBytes d;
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
    noteEncodedEnd(a, s);
    prepare();
    // Large raw arrays are converted on all cores.
    const std::uint64_t chunks = count >= (1u << 18) ? threads_ : 1;
    parallelRanges(chunks, threads_, [&](std::uint64_t c0, std::uint64_t c1, unsigned) {
        const std::uint64_t v0 = count * c0 / chunks, v1 = count * c1 / chunks;
        sink(data.data() + v0 * valueSize, static_cast<std::size_t>(v0), static_cast<std::size_t>(v1 - v0));
    });
    d.storage.clear();
    d.storage.shrink_to_fit();
    return d;
}

// vtkZLibDataCompressor, vtkLZ4DataCompressor, vtkLZMADataCompressor (vtkZLibDataCompressor's header, written by
// vtkXMLWriter for all three): [nblocks][blocksize][lastblocksize][csize_0 .. csize_{n-1}] then the blocks.
DecodedBytes VtkXmlFile::decodeCompressed(const XmlArray& a, std::uint64_t count, ByteSource& s,
                                    const std::function<void()>& prepare, const Sink& sink) {
    const std::size_t valueSize = scalarSize(a.type);
    const std::uint64_t expectedBytes = count * valueSize;  // checked by decodeBinary
    const std::uint64_t arrayStart = s.position();
    const std::string valuesText = " (" + std::to_string(count) + " values of " + scalarTypeName(a.type) + ")";
    DecodedBytes d;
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
        if (blockOut(b) / maxCompressionRatio(compressor_) > inStart[b + 1] - inStart[b] + 1) {
            throw errorAtByte(name_, arrayStart,
                              a.what + ": corrupt compression header: block " + std::to_string(b) + " claims to inflate " +
                                  std::to_string(inStart[b + 1] - inStart[b]) + " bytes to " +
                                  std::to_string(blockOut(b)) + ", more than " + compressorName(compressor_) +
                                  " can compress");
        }
    }
    std::vector<std::uint8_t> inStorage;
    const std::uint64_t inByte = s.position();
    const auto in = s.take(static_cast<std::size_t>(totalIn), inStorage, name_, a.what);
    noteEncodedEnd(a, s);
    const bool raw = s.isRaw();
    prepare();
    // Blocks that hold whole values are inflated into a small buffer and converted at once (cache-warm, no
    // array-sized intermediate); otherwise the whole array is inflated first.
    const bool aligned = blockSize % valueSize == 0;
    std::vector<std::uint8_t> whole;
    if (!aligned) whole.resize(static_cast<std::size_t>(totalOut));
    const unsigned threads = nblocks >= 16 ? threads_ : 1;
    parallelRanges(nblocks, threads, [&](std::uint64_t b0, std::uint64_t b1, unsigned) {
        BlockDecompressor decompressor(compressor_);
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
            decompressor.decompress(in.data() + inStart[b], static_cast<std::size_t>(inStart[b + 1] - inStart[b]), dst,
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

std::pair<const char*, std::size_t> VtkXmlFile::textOf(const XmlArray& a, std::uint64_t* byte) const {
    const pugi::xml_text t = a.node.text();
    if (!t) {
        *byte = a.byte;
        return {"", 0};
    }
    const char* p = t.get();
    *byte = byteOf(p);
    return {p, std::strlen(p)};
}

Locator VtkXmlFile::locatorFor(const XmlArray& a, const DecodedBytes* d) const {
    if (a.format == ArrayFormat::Ascii) {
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

void VtkXmlFile::readDoubles(const XmlArray& a, std::uint64_t count, std::vector<double>& out, Locator* where) {
    if (a.format == ArrayFormat::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        parseAsciiValues<double>(text, len, textByte, count, out, name_, a.what,
                                 [](std::string_view t, double& v) { return parseDouble(t, v); });
        if (where) *where = locatorFor(a, nullptr);
        return;
    }
    const Locator loc = decodeDoubles(a, count, [&] {
        resizeLarge(out, static_cast<std::size_t>(count));
        return out.data();
    });
    if (where) *where = loc;
}

void VtkXmlFile::readDoublesInto(const XmlArray& a, std::uint64_t count, double* out, Locator* where) {
    if (a.format == ArrayFormat::Ascii) {
        std::vector<double> values;
        readDoubles(a, count, values, where);
        std::copy(values.begin(), values.end(), out);
        return;
    }
    const Locator loc = decodeDoubles(a, count, [out] { return out; });
    if (where) *where = loc;
}

Locator VtkXmlFile::decodeDoubles(const XmlArray& a, std::uint64_t count, const std::function<double*()>& prepare) {
    if (count > valueBudget()) {
        throw errorAtNode(a.node, a.what + ": " + std::to_string(count) + " values expected, far more than the file can hold");
    }
    double* dst = nullptr;
    const DecodedBytes d = decodeBinary(a, count, [&] { dst = prepare(); }, [&](const std::uint8_t* p, std::size_t first, std::size_t n) {
        convertToDouble(p, n, a.type, swap_, dst + first);
    });
    return locatorFor(a, &d);
}

// The binary paths of readInt64s(Into) and readVertices(Into): `prepare` (run once the headers are checked) gives
// the memory for the `count` values; convert(bytes, first, n, out) converts a run on any thread and returns the
// index in it of the first value that does not fit, or n.
template <class T, class Convert>
Locator VtkXmlFile::decodeIntegers(const XmlArray& a, std::uint64_t count, const std::function<T*()>& prepare,
                                   const Convert& convert) {
    if (count > valueBudget()) {
        throw errorAtNode(a.node, a.what + ": " + std::to_string(count) + " values expected, far more than the file can hold");
    }
    T* dst = nullptr;
    std::mutex badMutex;
    std::size_t bad = static_cast<std::size_t>(count);
    const DecodedBytes d = decodeBinary(a, count, [&] { dst = prepare(); }, [&](const std::uint8_t* p, std::size_t first, std::size_t n) {
        const std::size_t r = convert(p, first, n, dst + first);
        if (r != n) {
            const std::lock_guard<std::mutex> lock(badMutex);
            bad = std::min(bad, first + r);
        }
    });
    const Locator loc = locatorFor(a, &d);
    if (bad != count) throw errorAt(name_, loc(bad), a.what + ": value " + std::to_string(bad) + " is too large");
    return loc;
}

Locator VtkXmlFile::decodeInt64s(const XmlArray& a, std::uint64_t count, const std::function<std::int64_t*()>& prepare,
                                 std::int64_t add) {
    return decodeIntegers<std::int64_t>(a, count, prepare, [&](const std::uint8_t* p, std::size_t, std::size_t n, std::int64_t* out) {
        return convertIndices(p, n, a.type, swap_, out, add);
    });
}

void VtkXmlFile::readInt64s(const XmlArray& a, std::uint64_t count, std::vector<std::int64_t>& out, Locator* where,
                            std::size_t leading) {
    if (!isIntegerType(a.type)) {
        throw errorAtNode(a.node, a.what + " has type " + scalarTypeName(a.type) + ": expected an integer type");
    }
    if (a.format == ArrayFormat::Ascii) {
        std::uint64_t textByte = 0;
        auto [text, len] = textOf(a, &textByte);
        parseAsciiValues<std::int64_t>(text, len, textByte, count, out, name_, a.what,
                                       [](std::string_view t, std::int64_t& v) { return parseInt64(t, v); });
        out.insert(out.begin(), leading, 0);
        if (where) *where = locatorFor(a, nullptr);
        return;
    }
    const Locator loc = decodeInt64s(a, count, [&] {
        resizeLarge(out, leading + static_cast<std::size_t>(count));
        std::fill_n(out.begin(), leading, 0);
        return out.data() + leading;
    }, 0);
    if (where) *where = loc;
}

void VtkXmlFile::readInt64sInto(const XmlArray& a, std::uint64_t count, std::int64_t* out, std::int64_t add, Locator* where) {
    if (a.format == ArrayFormat::Ascii) {
        std::vector<std::int64_t> values;
        readInt64s(a, count, values, where);
        for (std::size_t i = 0; i < values.size(); ++i) out[i] = plusWrapping(values[i], add);
        return;
    }
    if (!isIntegerType(a.type)) {
        throw errorAtNode(a.node, a.what + " has type " + scalarTypeName(a.type) + ": expected an integer type");
    }
    const Locator loc = decodeInt64s(a, count, [out] { return out; }, add);
    if (where) *where = loc;
}

void VtkXmlFile::readVertices(const XmlArray& a, std::uint64_t count, std::vector<VertexIndex>& out, Locator* where,
                              VertexCheck& check) {
    readVerticesInto(a, count, nullptr, 0, where, check, &out);
}

void VtkXmlFile::readVerticesInto(const XmlArray& a, std::uint64_t count, VertexIndex* out, std::int64_t add, Locator* where,
                                  VertexCheck& check, std::vector<VertexIndex>* sized) {
    auto memory = [&](std::size_t n) {
        if (sized) resizeLarge(*sized, n);
        return sized ? sized->data() : out;
    };
    if (a.format == ArrayFormat::Ascii) {
        std::vector<std::int64_t> values;
        readInt64s(a, count, values, where);
        VertexIndex* dst = memory(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) dst[i] = check.narrow(plusWrapping(values[i], add), i);
        return;
    }
    if (!isIntegerType(a.type)) {
        throw errorAtNode(a.node, a.what + " has type " + scalarTypeName(a.type) + ": expected an integer type");
    }
    std::mutex checkMutex;
    const Locator loc = decodeIntegers<VertexIndex>(a, count, [&] { return memory(static_cast<std::size_t>(count)); },
                                                   [&](const std::uint8_t* p, std::size_t first, std::size_t n, VertexIndex* dst) {
        VertexCheck mine = check;
        const std::size_t r = convertVertices(p, n, a.type, swap_, dst, add, mine, first);
        const std::lock_guard<std::mutex> lock(checkMutex);
        check.merge(mine);
        return r;
    });
    if (where) *where = loc;
}

void VtkXmlFile::readCellTypes(const XmlArray& a, std::uint64_t count, std::uint8_t* out, Locator* where) {
    // Read through int64 a run at a time (any integer type a file may use), then narrowed and checked.
    auto narrow = [&](const std::int64_t* v, std::size_t first, std::size_t n, std::size_t& bad) {
        for (std::size_t i = 0; i < n; ++i) {
            if (v[i] < 0 || v[i] > 255) {
                bad = std::min(bad, first + i);
                return;
            }
            out[first + i] = static_cast<std::uint8_t>(v[i]);
        }
    };
    std::size_t bad = static_cast<std::size_t>(count);
    Locator loc;
    std::int64_t badValue = 0;
    if (a.format == ArrayFormat::Ascii || !isIntegerType(a.type)) {
        std::vector<std::int64_t> values;
        readInt64s(a, count, values, &loc);
        narrow(values.data(), 0, values.size(), bad);
        if (bad != count) badValue = values[bad];
    } else {
        if (count > valueBudget()) {
            throw errorAtNode(a.node, a.what + ": " + std::to_string(count) + " values expected, far more than the file can hold");
        }
        std::mutex badMutex;
        std::size_t tooLarge = static_cast<std::size_t>(count);
        const std::size_t valueSize = scalarSize(a.type);
        const DecodedBytes d = decodeBinary(a, count, [] {}, [&](const std::uint8_t* p, std::size_t first, std::size_t n) {
            constexpr std::size_t kRun = 4096;
            std::int64_t run[kRun];
            std::size_t myBad = SIZE_MAX, myTooLarge = SIZE_MAX;
            for (std::size_t r0 = 0; r0 < n && myTooLarge == SIZE_MAX; r0 += kRun) {
                const std::size_t m = std::min(kRun, n - r0);
                const std::size_t r = convertToInt64(p + r0 * valueSize, m, a.type, swap_, run);
                if (r != m) myTooLarge = first + r0 + r;
                narrow(run, first + r0, r, myBad);
            }
            if (myBad != SIZE_MAX || myTooLarge != SIZE_MAX) {
                const std::lock_guard<std::mutex> lock(badMutex);
                bad = std::min(bad, myBad);
                tooLarge = std::min(tooLarge, myTooLarge);
            }
        });
        loc = locatorFor(a, &d);
        if (tooLarge != count) throw errorAt(name_, loc(tooLarge), a.what + ": value " + std::to_string(tooLarge) + " is too large");
        if (bad != count) {
            // The one bad value again, for the message.
            std::vector<std::int64_t> one;
            readInt64s(a, count, one, nullptr);
            badValue = one[bad];
        }
    }
    if (bad != count) {
        throw errorAt(name_, loc(bad),
                      "cell " + std::to_string(bad) + " has cell type " + std::to_string(badValue) +
                          ", which is not a VTK cell type (see vtkCellType.h)");
    }
    if (where) *where = loc;
}

std::vector<XmlArray> VtkXmlFile::numericDataArrays(pugi::xml_node parent, const std::string& where, const std::string& kind,
                                                    const std::vector<std::string>* only) {
    std::vector<XmlArray> arrays;
    if (!parent) return arrays;
    for (pugi::xml_node n : parent.children("DataArray")) {
        const std::string arrayName = n.attribute("Name").value();
        if (only && std::find(only->begin(), only->end(), arrayName) == only->end()) continue;
        std::string reason;
        auto desc = describeOptional(n, kind + " array '" + arrayName + "'", &reason);
        if (!desc) {
            warnings_.push_back(name_ + ": skipped " + kind + " array '" + arrayName + "' (" + where + "): " + reason);
            continue;
        }
        arrays.push_back(std::move(*desc));
    }
    return arrays;
}

std::vector<DataArray> VtkXmlFile::readDataArrays(pugi::xml_node parent, std::uint64_t tuples, const std::string& where,
                                                 const std::string& kind, const std::vector<std::string>* only) {
    std::vector<DataArray> arrays;
    for (const XmlArray& desc : numericDataArrays(parent, where, kind, only)) {
        const auto count = checkedMul(tuples, desc.components);
        if (!count) throw errorAtNode(desc.node, desc.what + ": the declared size overflows");
        DataArray arr;
        arr.name = desc.name;
        arr.components = static_cast<int>(desc.components);
        readDoubles(desc, *count, arr.values, nullptr);
        arrays.push_back(std::move(arr));
    }
    return arrays;
}

std::optional<XmlArray> VtkXmlFile::describePoints(pugi::xml_node piece, std::uint64_t count, const std::string& where) const {
    const pugi::xml_node pointsNode = piece.child("Points");
    const pugi::xml_node pointsArray = pointsNode.child("DataArray");
    if (!pointsArray) {
        if (count > 0) {
            throw errorAtNode(pointsNode ? pointsNode : piece,
                              where + " has " + std::to_string(count) + " points but no <Points> data array");
        }
        return std::nullopt;
    }
    XmlArray a = describe(pointsArray, "the points array");
    if (a.components != 3) {
        throw errorAtNode(pointsArray, "the points array has " + std::to_string(a.components) + " components, expected 3 (x, y, z)");
    }
    return a;
}

void VtkXmlFile::readPoints(pugi::xml_node piece, std::uint64_t count, const std::string& where, std::vector<double>& out) {
    Locator loc = [b = nodeByte(piece)](std::size_t) { return Position::byte(b); };
    out.clear();
    if (const auto a = describePoints(piece, count, where)) readDoubles(*a, count * 3, out, &loc);
    checkFinitePoints(name_, out, loc);
}

void VtkXmlFile::readPointsInto(const std::optional<XmlArray>& points, std::uint64_t count, double* out) {
    if (!points) return;  // count is 0
    Locator loc;
    readDoublesInto(*points, count * 3, out, &loc);
    checkFinitePoints(name_, {out, static_cast<std::size_t>(count * 3)}, loc);
}

void VtkXmlFile::readCellList(const XmlArray& offsets, const XmlArray& connectivity, std::uint64_t cells,
                              std::vector<std::int64_t>& offsetsOut, std::vector<VertexIndex>& connectivityOut,
                              Locator& offsetsLoc, Locator& connectivityLoc, VertexCheck& vertices) {
    // The file's offsets are the cells' ends: read after a leading 0, offsetsOut[i + 1] is the file's value i.
    Locator endsLoc;
    readInt64s(offsets, cells, offsetsOut, &endsLoc, 1);
    // Decreasing offsets are reported here, before their last value sizes the connectivity (looked for without
    // branches first).
    bool decreasing = false;
    for (std::size_t i = 0; i + 1 < offsetsOut.size(); ++i) decreasing |= offsetsOut[i + 1] < offsetsOut[i];
    for (std::size_t i = 0; decreasing && i + 1 < offsetsOut.size(); ++i) {
        if (offsetsOut[i + 1] < offsetsOut[i]) {
            throw errorAt(name_, endsLoc(i),
                          "cell offsets decrease at cell " + std::to_string(i) + " (" + std::to_string(offsetsOut[i]) +
                              " then " + std::to_string(offsetsOut[i + 1]) + "): expected non-decreasing offsets");
        }
    }
    const auto nconn = static_cast<std::uint64_t>(offsetsOut.back());
    if (nconn > valueBudget()) {
        throw errorAt(name_, endsLoc(offsetsOut.size() <= 1 ? 0 : offsetsOut.size() - 2),
                      "the cell offsets end at " + std::to_string(nconn) + ", far more connectivity entries than a file of " +
                          std::to_string(file_.size()) + " bytes can hold");
    }
    readVertices(connectivity, nconn, connectivityOut, &connectivityLoc, vertices);
    // offsetsOut[i] (i >= 1) is value i - 1 of the file's array.
    offsetsLoc = [endsLoc](std::size_t i) { return endsLoc(i == 0 ? 0 : i - 1); };
}

} // namespace ugvr::io
