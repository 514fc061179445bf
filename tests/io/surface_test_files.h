#pragma once
// Hand-written surface files for the surface-reader tests: binary STL from a list of triangles, and one small
// PolyData (polygons of 3, 4 and 5 vertices, two triangle strips, a scalar and a vector point array) as .vtp in
// every storage VTK has (ascii, inline base64, appended raw or base64; zlib or not; UInt32 or UInt64 headers).
#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ugvr::test {

using Vertex = std::array<float, 3>;
using StlTriangle = std::array<Vertex, 3>;

// A binary STL: an 80-byte header (here starting with "solid", as many binary files do), the count, and
// per triangle a zero normal, the vertices and a zero attribute.
inline std::string binaryStl(const std::vector<StlTriangle>& triangles, const std::string& header = "solid binary") {
    std::string s = header;
    s.resize(80, ' ');
    const auto n = static_cast<std::uint32_t>(triangles.size());
    s.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : triangles) {
        s.append(12, '\0');
        for (const auto& v : t) s.append(reinterpret_cast<const char*>(v.data()), 12);
        s.append(2, '\0');
    }
    return s;
}

// ------------------------------------------------------------------ the PolyData

// 7 points; polygons (3, 2, 4), (0, 1, 2, 3), (1, 5, 6, 2, 4); strips (1, 5, 2, 6), (0, 1, 3, 2, 4).
inline const std::vector<double>& polyPoints() {
    static const std::vector<double> p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 1.5, 0, 2, 0, 0, 2, 1, 0.25};
    return p;
}
inline const std::vector<std::int32_t> kPolyConnectivity = {3, 2, 4, 0, 1, 2, 3, 1, 5, 6, 2, 4};
inline const std::vector<std::int64_t> kPolyOffsets = {3, 7, 12};
inline const std::vector<std::int64_t> kStripConnectivity = {1, 5, 2, 6, 0, 1, 3, 2, 4};
inline const std::vector<std::int64_t> kStripOffsets = {4, 9};
// The polygons fanned, then the strips decomposed as vtkTriangleStrip does.
inline const std::vector<std::array<std::int32_t, 3>> kPolyTriangles = {
    {3, 2, 4}, {0, 1, 2}, {0, 2, 3}, {1, 5, 6}, {1, 6, 2}, {1, 2, 4},  // polygons
    {1, 5, 2}, {2, 5, 6}, {0, 1, 3}, {3, 1, 2}, {3, 2, 4},              // strips
};
inline const std::vector<float> kScalarS = {10, 11, 12, 13, 14, 15, 16};
// Vectors with whole magnitudes 5, 2, 3, 0, 10, 7, 9.
inline const std::vector<double> kVectorU = {3, 4, 0, 0, 0, 2, 1, 2, 2, 0, 0, 0, 6, 8, 0, 2, 3, 6, 4, 4, 7};

// Cell data, in VTK's cell order: the vertex, the line, the 3 polygons, the 2 strips. "s" is also point data,
// which a field of that name takes first.
inline const std::vector<double> kCellC = {100, 101, 102, 103, 104, 105, 106};
inline const std::vector<float> kCellS = {-1, -2, -3, -4, -5, -6, -7};
// Per triangle of kPolyTriangles, the value of "c" of the cell it came from.
inline const std::vector<double> kTriangleC = {102, 103, 103, 104, 104, 104, 105, 105, 106, 106, 106};

enum class VtpStorage { Ascii, Binary, BinaryZlib, AppendedRaw, AppendedRawZlib, AppendedBase64Zlib };

inline std::string base64(const std::string& bytes) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 2]);
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back(i + 2 < bytes.size() ? kAlphabet[v & 63] : '=');
    }
    return out;
}

// Writes a VTP of the PolyData above, each array stored as `storage` says.
class VtpWriter {
public:
    VtpWriter(VtpStorage storage, bool header64) : storage_(storage), header64_(header64) {}

    std::string write() {
        std::string pieces = piece();
        std::string root = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"";
        root += header64_ ? "UInt64\"" : "UInt32\"";
        if (zlib()) root += " compressor=\"vtkZLibDataCompressor\"";
        root += ">\n<PolyData>\n" + pieces + "</PolyData>\n";
        if (appended()) {
            root += std::string("<AppendedData encoding=\"") + (storage_ == VtpStorage::AppendedBase64Zlib ? "base64" : "raw") +
                    "\">\n_" + appendedData_ + "\n</AppendedData>\n";
        }
        return root + "</VTKFile>\n";
    }

private:
    [[nodiscard]] bool zlib() const {
        return storage_ == VtpStorage::BinaryZlib || storage_ == VtpStorage::AppendedRawZlib ||
               storage_ == VtpStorage::AppendedBase64Zlib;
    }
    [[nodiscard]] bool appended() const {
        return storage_ == VtpStorage::AppendedRaw || storage_ == VtpStorage::AppendedRawZlib ||
               storage_ == VtpStorage::AppendedBase64Zlib;
    }

    std::string piece() {
        std::string s = "<Piece NumberOfPoints=\"7\" NumberOfVerts=\"1\" NumberOfLines=\"1\" NumberOfStrips=\"2\" NumberOfPolys=\"3\">\n";
        s += "<PointData Scalars=\"s\">\n" + array("Float32", "s", 1, kScalarS) + array("Float64", "U", 3, kVectorU) + "</PointData>\n";
        s += "<CellData>\n" + array("Float64", "c", 1, kCellC) + array("Float32", "s", 1, kCellS) + "</CellData>\n";
        s += "<Points>\n" + array("Float64", "Points", 3, polyPoints()) + "</Points>\n";
        // A vertex and a line, which are not read.
        const std::vector<std::int64_t> vert = {0}, vertEnd = {1}, line = {0, 6}, lineEnd = {2};
        s += "<Verts>\n" + array("Int64", "connectivity", 1, vert) + array("Int64", "offsets", 1, vertEnd) + "</Verts>\n";
        s += "<Lines>\n" + array("Int64", "connectivity", 1, line) + array("Int64", "offsets", 1, lineEnd) + "</Lines>\n";
        s += "<Strips>\n" + array("Int64", "connectivity", 1, kStripConnectivity) + array("Int64", "offsets", 1, kStripOffsets) + "</Strips>\n";
        s += "<Polys>\n" + array("Int32", "connectivity", 1, kPolyConnectivity) + array("Int64", "offsets", 1, kPolyOffsets) + "</Polys>\n";
        return s + "</Piece>\n";
    }

    template <typename T>
    std::string array(const char* type, const char* name, int components, const std::vector<T>& values) {
        std::string head = std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" +
                           std::to_string(components) + "\" format=\"";
        if (storage_ == VtpStorage::Ascii) {
            std::string text;
            for (const T v : values) text += std::to_string(v) + " ";
            return head + "ascii\">" + text + "</DataArray>\n";
        }
        std::string raw(values.size() * sizeof(T), '\0');
        if (!values.empty()) std::memcpy(raw.data(), values.data(), raw.size());
        const auto [header, payload] = block(raw);
        // VTK encodes an uncompressed array as one base64 run, a compressed one as two (header, then data).
        const std::string encoded = zlib() ? base64(header) + base64(payload) : base64(header + payload);
        if (!appended()) return head + "binary\">" + encoded + "</DataArray>\n";
        const std::size_t offset = appendedData_.size();
        appendedData_ += storage_ == VtpStorage::AppendedBase64Zlib ? encoded : header + payload;
        return head + "appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    }

    void word(std::string& s, std::uint64_t v) const {
        if (header64_) {
            s.append(reinterpret_cast<const char*>(&v), 8);
        } else {
            const auto w = static_cast<std::uint32_t>(v);
            s.append(reinterpret_cast<const char*>(&w), 4);
        }
    }

    // The header and the data of one array: [bytes] data, or one zlib block [1][size][size][csize] data.
    std::pair<std::string, std::string> block(const std::string& raw) const {
        std::string header;
        if (!zlib()) {
            word(header, raw.size());
            return {header, raw};
        }
        uLongf n = compressBound(raw.size());
        std::string packed(n, '\0');
        compress(reinterpret_cast<Bytef*>(packed.data()), &n, reinterpret_cast<const Bytef*>(raw.data()), raw.size());
        packed.resize(n);
        for (const std::uint64_t w : {std::uint64_t{1}, std::uint64_t{raw.size()}, std::uint64_t{raw.size()}, std::uint64_t{n}}) word(header, w);
        return {header, packed};
    }

    VtpStorage storage_;
    bool header64_;
    std::string appendedData_;
};

inline std::string polyVtp(VtpStorage storage, bool header64 = false) { return VtpWriter(storage, header64).write(); }

} // namespace ugvr::test
