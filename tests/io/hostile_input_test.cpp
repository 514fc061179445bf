// Hostile input: every malformed file gives an InputError naming the file, the position and what was expected;
// never a crash, another exception type, a hang or a giant allocation.
#include <gtest/gtest.h>

#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

enum class Kind { Vtu, Legacy };

struct Outcome {
    bool ok = false;
    std::string message;  // the InputError's text
    std::string other;    // any other exception (a failure)
};

Outcome tryRead(Kind kind, const std::string& bytes, const std::string& name) {
    Outcome o;
    try {
        const RawGrid g = kind == Kind::Vtu ? readVtu(asBytes(bytes), name) : readVtkLegacy(asBytes(bytes), name);
        // Whatever a reader accepts, the conversion and the description must cope with.
        (void)buildTetMesh(g, {});
        (void)describeGrid(g);
        o.ok = true;
    } catch (const InputError& e) {
        o.message = e.what();
    } catch (const std::exception& e) {
        o.other = std::string(typeid(e).name()) + ": " + e.what();
    } catch (...) {
        o.other = "unknown exception";
    }
    return o;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    if (p == std::string::npos) throw std::runtime_error("fixture text not found: " + from);
    s.replace(p, from.size(), to);
    return s;
}

std::string fixture(const std::string& name) { return readText(meshFixturesDir() / name); }

// A small ASCII .vtu with two tetrahedra, for targeted edits.
const std::string kVtu = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt32">
  <UnstructuredGrid>
    <Piece NumberOfPoints="5" NumberOfCells="2">
      <PointData Scalars="s">
        <DataArray type="Float32" Name="s" format="ascii">1 2 3 4 5</DataArray>
      </PointData>
      <CellData>
        <DataArray type="Float64" Name="c" format="ascii">7 8</DataArray>
      </CellData>
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1 1 1 1</DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 1 2 3 4</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4 8</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">10 10</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";

const std::string kVtk =
    "# vtk DataFile Version 4.2\n"   // 1
    "small\n"                        // 2
    "ASCII\n"                        // 3
    "DATASET UNSTRUCTURED_GRID\n"    // 4
    "POINTS 5 double\n"              // 5
    "0 0 0 1 0 0 0 1 0\n"            // 6
    "0 0 1 1 1 1\n"                  // 7
    "CELLS 2 10\n"                   // 8
    "4 0 1 2 3\n"                    // 9
    "4 1 2 3 4\n"                    // 10
    "CELL_TYPES 2\n"                 // 11
    "10\n"                           // 12
    "10\n"                           // 13
    "POINT_DATA 5\n"                 // 14
    "SCALARS s float\n"              // 15
    "LOOKUP_TABLE default\n"         // 16
    "1 2 3 4 5\n";                   // 17

const std::string kVtk51 =
    "# vtk DataFile Version 5.1\n"
    "small\n"
    "ASCII\n"
    "DATASET UNSTRUCTURED_GRID\n"
    "POINTS 5 float\n"
    "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n"
    "CELLS 3 8\n"
    "OFFSETS vtktypeint64\n"
    "0 4 8\n"
    "CONNECTIVITY vtktypeint64\n"
    "0 1 2 3 1 2 3 4\n"
    "CELL_TYPES 2\n"
    "10 10\n";

// ------------------------------------------------------------------ hand-made appended zlib data

void put32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }

std::string zlibOf(const std::string& data) {
    uLongf n = compressBound(data.size());
    std::string out(n, '\0');
    compress(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(data.data()), data.size());
    out.resize(n);
    return out;
}

std::string lz4Of(const std::string& data) {
    std::string out(static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(data.size()))), '\0');
    const int n = LZ4_compress_default(data.data(), out.data(), static_cast<int>(data.size()), static_cast<int>(out.size()));
    out.resize(static_cast<std::size_t>(n));
    return out;
}

// As vtkLZMADataCompressor writes a block: an .xz stream with a CRC64 check.
std::string lzmaOf(const std::string& data) {
    std::string out(lzma_stream_buffer_bound(data.size()), '\0');
    std::size_t n = 0;
    lzma_easy_buffer_encode(6, LZMA_CHECK_CRC64, nullptr, reinterpret_cast<const std::uint8_t*>(data.data()), data.size(),
                            reinterpret_cast<std::uint8_t*>(out.data()), &n, out.size());
    out.resize(n);
    return out;
}

enum class Packer { ZLib, LZ4, LZMA };

// One tetrahedron, appended raw, compressed (zlib by default), UInt32 headers; `mutate` may rewrite the compressed
// points block (its header words: nblocks, blocksize, lastblocksize, csize) before it is placed.
std::string appendedCompressedTet(Packer packer,
                                  const std::function<void(std::vector<std::uint32_t>& header, std::string& payload)>& mutate) {
    std::string coords;
    for (double v : {0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1.}) coords.append(reinterpret_cast<const char*>(&v), 8);
    std::string conn, offs, types = std::string(1, '\x0a');
    for (std::int32_t v : {0, 1, 2, 3}) conn.append(reinterpret_cast<const char*>(&v), 4);
    {
        std::int32_t four = 4;
        offs.append(reinterpret_cast<const char*>(&four), 4);
    }
    auto pack = [packer](const std::string& data) {
        return packer == Packer::ZLib ? zlibOf(data) : packer == Packer::LZ4 ? lz4Of(data) : lzmaOf(data);
    };
    auto block = [&](const std::string& data, const std::function<void(std::vector<std::uint32_t>&, std::string&)>* m) {
        std::string payload = pack(data);
        std::vector<std::uint32_t> h{1, static_cast<std::uint32_t>(data.size()), static_cast<std::uint32_t>(data.size()),
                                     static_cast<std::uint32_t>(payload.size())};
        if (m) (*m)(h, payload);
        std::string out;
        for (auto w : h) put32(out, w);
        return out + payload;
    };
    const std::string pts = block(coords, &mutate);
    const std::string c = block(conn, nullptr), o = block(offs, nullptr), t = block(types, nullptr);
    std::string head = "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\" "
                       "compressor=\"" +
                       std::string(packer == Packer::ZLib  ? "vtkZLibDataCompressor"
                                   : packer == Packer::LZ4 ? "vtkLZ4DataCompressor"
                                                           : "vtkLZMADataCompressor") +
                       "\"><UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">"
                       "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/></Points><Cells>"
                       "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"" +
                       std::to_string(pts.size()) +
                       "\"/><DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" +
                       std::to_string(pts.size() + c.size()) +
                       "\"/><DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
                       std::to_string(pts.size() + c.size() + o.size()) +
                       "\"/></Cells></Piece></UnstructuredGrid><AppendedData encoding=\"raw\">_";
    return head + pts + c + o + t + "</AppendedData></VTKFile>";
}
std::string appendedZlibTet(const std::function<void(std::vector<std::uint32_t>& header, std::string& payload)>& mutate) {
    return appendedCompressedTet(Packer::ZLib, mutate);
}

struct Case {
    const char* label;
    Kind kind;
    std::function<std::string()> make;
    std::vector<std::string> keywords;  // all must appear in the message
};

std::vector<Case> cases() {
    const auto F = [](const char* f) { return [f] { return fixture(f); }; };
    return {
        // ---- .vtu
        {"valid small vtu (sanity)", Kind::Vtu, [] { return kVtu; }, {}},
        {"malformed XML", Kind::Vtu, [] { return replaced(kVtu, "</PointData>", "</PointDatum>"); }, {"malformed XML", "byte "}},
        {"not XML at all", Kind::Vtu, [] { return std::string("\x01\x02 binary junk"); }, {"malformed XML"}},
        {"not a VTKFile", Kind::Vtu, [] { return std::string("<?xml version=\"1.0\"?><foo/>"); }, {"not a VTK XML file", "<foo>"}},
        {"PolyData", Kind::Vtu, F("wrong-polydata.vtp"), {"PolyData", "UnstructuredGrid"}},
        {"ImageData", Kind::Vtu, F("wrong-imagedata.vti"), {"ImageData", "UnstructuredGrid"}},
        {"pvtu", Kind::Vtu, [] { return replaced(kVtu, "type=\"UnstructuredGrid\"", "type=\"PUnstructuredGrid\""); }, {"parallel"}},
        {"unknown compressor", Kind::Vtu, [] { return replaced(kVtu, "header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkFoo\""); }, {"unknown compressor", "vtkFoo"}},
        {"bad byte_order", Kind::Vtu, [] { return replaced(kVtu, "LittleEndian", "MiddleEndian"); }, {"byte_order", "MiddleEndian"}},
        {"bad header_type", Kind::Vtu, [] { return replaced(kVtu, "UInt32", "UInt16"); }, {"header_type", "UInt16"}},
        {"huge NumberOfCells", Kind::Vtu, [] { return replaced(kVtu, "NumberOfCells=\"2\"", "NumberOfCells=\"4000000000\""); }, {"4000000000", "byte "}},
        {"huge NumberOfPoints", Kind::Vtu, [] { return replaced(kVtu, "NumberOfPoints=\"5\"", "NumberOfPoints=\"18446744073709551615\""); }, {"18446744073709551615"}},
        {"moderately large NumberOfCells", Kind::Vtu, [] { return replaced(kVtu, "NumberOfCells=\"2\"", "NumberOfCells=\"200000\""); }, {"types", "200000 values expected"}},
        {"bad NumberOfPoints", Kind::Vtu, [] { return replaced(kVtu, "NumberOfPoints=\"5\"", "NumberOfPoints=\"-5\""); }, {"NumberOfPoints"}},
        {"decreasing offsets", Kind::Vtu, [] { return replaced(kVtu, ">4 8<", ">4 3<"); }, {"offsets decrease", "cell 1"}},
        {"offsets overrun connectivity", Kind::Vtu, [] { return replaced(kVtu, ">4 8<", ">4 9<"); }, {"connectivity", "9 values expected"}},
        {"index out of range", Kind::Vtu, [] { return replaced(kVtu, "0 1 2 3 1 2 3 4", "0 1 2 3 1 2 3 120034"); }, {"index 120034 is out of range (5 points)", "cell 1", "byte "}},
        {"negative index", Kind::Vtu, [] { return replaced(kVtu, "0 1 2 3 1 2 3 4", "0 -1 2 3 1 2 3 4"); }, {"index -1 is out of range"}},
        {"unknown cell type", Kind::Vtu, [] { return replaced(kVtu, ">10 10<", ">10 99<"); }, {"cell type 99", "not a VTK cell type"}},
        {"cell type over 255", Kind::Vtu, [] { return replaced(kVtu, ">10 10<", ">10 300<"); }, {"cell type 300"}},
        {"wrong vertex count", Kind::Vtu, [] { return replaced(kVtu, ">10 10<", ">10 12<"); }, {"hexahedron", "4 vertices, expected 8"}},
        {"NaN coordinate", Kind::Vtu, [] { return replaced(kVtu, "0 0 0 1 0 0", "0 0 0 1 nan 0"); }, {"non-finite", "point 1", "y coordinate"}},
        {"Inf coordinate", Kind::Vtu, [] { return replaced(kVtu, "0 0 0 1 0 0", "0 0 0 1 0 inf"); }, {"non-finite", "point 1"}},
        {"short point data (long text)", Kind::Vtu, [] { return replaced(kVtu, ">1 2 3 4 5<", ">1   2   3   4    <"); }, {"'s'", "ends after 4 values, expected 5"}},
        {"short point data", Kind::Vtu, [] { return replaced(kVtu, ">1 2 3 4 5<", ">1 2 3 4<"); }, {"'s'", "5 values expected"}},
        {"long cell data", Kind::Vtu, [] { return replaced(kVtu, ">7 8<", ">7 8 9<"); }, {"'c'", "more values than the 2 expected"}},
        {"bad number", Kind::Vtu, [] { return replaced(kVtu, ">7 8<", ">7 8x<"); }, {"invalid number", "8x"}},
        {"float connectivity", Kind::Vtu, [] { return replaced(kVtu, "type=\"Int64\" Name=\"connectivity\"", "type=\"Float32\" Name=\"connectivity\""); }, {"integer type"}},
        {"two-component points", Kind::Vtu, [] { return replaced(kVtu, "NumberOfComponents=\"3\"", "NumberOfComponents=\"2\""); }, {"2 components, expected 3"}},
        {"missing types array", Kind::Vtu, [] { return replaced(kVtu, "Name=\"types\"", "Name=\"typez\""); }, {"types"}},
        {"unknown format", Kind::Vtu, [] { return replaced(kVtu, "format=\"ascii\">7 8", "format=\"hex\">7 8"); }, {"unknown format", "hex"}},
        {"invalid base64", Kind::Vtu, [] { return replaced(fixture("mixed-binary-none-u32.vtu"), "IAAAA", "IA*AA"); }, {"invalid base64", "'*'"}},
        {"base64 ends inside a group", Kind::Vtu, [] { return replaced(fixture("mixed-binary-none-u32.vtu"), "IAAAA", "IAA\n"); }, {"base64"}},
        {"corrupt zlib stream", Kind::Vtu, [] { return replaced(fixture("mixed-binary-zlib-u32.vtu"), "==eF", "==AA"); }, {"corrupt zlib data", "block 0"}},
        {"truncated appended data", Kind::Vtu, [] {
             std::string s = fixture("mixed-appended-raw-zlib-u64.vtu");
             const auto start = s.find("_", s.find("<AppendedData"));
             return s.substr(0, start + (s.size() - start) / 2);
         }, {"truncated", "</AppendedData>"}},
        {"appended data without end tag", Kind::Vtu, [] {
             std::string s = fixture("mixed-appended-raw-none-u32.vtu");
             return replaced(s, "</AppendedData>", "</AppendedDatum>");
         }, {"truncated"}},
        {"appended offset past the end", Kind::Vtu, [] { return replaced(fixture("mixed-appended-raw-none-u32.vtu"), "offset=\"0\"", "offset=\"99999999\""); }, {"past the end"}},
        {"appended without marker", Kind::Vtu, [] { return replaced(fixture("mixed-appended-raw-none-u32.vtu"), "\n   _", "\n   X"); }, {"'_'"}},
        {"bad appended encoding", Kind::Vtu, [] { return replaced(fixture("mixed-appended-raw-none-u32.vtu"), "encoding=\"raw\"", "encoding=\"hex\""); }, {"encoding", "hex"}},
        {"appended array in an inline file", Kind::Vtu, [] { return replaced(kVtu, "format=\"ascii\">7 8", "format=\"appended\" offset=\"0\">7 8"); }, {"no <AppendedData>"}},
        {"pieces with other arrays", Kind::Vtu, [] { return replaced(fixture("pieces-ascii.vtu"), "Name=\"material\"", "Name=\"materials\""); }, {"piece 1", "same arrays"}},
        {"uncompressed header size mismatch", Kind::Vtu, [] {
             // 'label' (16 Int32): its base64 text starts with the byte count 64 = "QAAAA..."; 'R' makes it 68.
             std::string s = fixture("mixed-binary-none-u32.vtu");
             auto p = s.find('>', s.find("Name=\"label\"")) + 1;
             while (std::isspace(static_cast<unsigned char>(s[p]))) ++p;
             if (s.compare(p, 5, "QAAAA") != 0) throw std::runtime_error("unexpected fixture text");
             s[p] = 'R';
             return s;
         }, {"'label'", "declares 68 bytes, expected 64 (16 values of Int32)"}},
        {"hand-made zlib tet (sanity)", Kind::Vtu, [] { return appendedZlibTet([](auto&, auto&) {}); }, {}},
        {"zlib: billions of blocks", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto&) { h[0] = 4000000000u; }); }, {"blocks declared"}},
        {"zlib: uncompressed size mismatch", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto&) { h[2] = 90; h[1] = 96; }); }, {"declares 90 uncompressed bytes, expected 96"}},
        {"zlib: impossible ratio", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto&) { h[0] = 1; h[1] = 4000000000u; h[2] = 0; }); }, {"expected 96"}},
        {"zlib: block larger than the file", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto&) { h[3] = 1u << 30; }); }, {"truncated data", "compressed bytes"}},
        {"zlib: corrupt stream", Kind::Vtu, [] { return appendedZlibTet([](auto&, auto& p) { p[p.size() / 2] ^= 0x55; p[p.size() / 2 + 1] ^= 0x33; }); }, {"zlib", "points array"}},
        {"zlib: stream too short", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto& p) { p.resize(p.size() - 6); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"zlib", "ends early"}},
        {"zlib: stream inflates to more", Kind::Vtu, [] { return appendedZlibTet([](auto& h, auto& p) {
             std::string more(200, 'x');
             p = zlibOf(more);
             h[3] = static_cast<std::uint32_t>(p.size());
         }); }, {"zlib", "more than the 96 bytes"}},
        {"LZ4 tet (sanity)", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto&, auto&) {}); }, {}},
        {"LZMA tet (sanity)", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto&, auto&) {}); }, {}},
        {"LZ4: empty block", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto& h, auto& p) {
             p.clear(); h[3] = 0; }); }, {"corrupt LZ4 data in LZ4 block 0"}},
        {"LZ4: garbage", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto&, auto& p) {
             for (auto& c : p) c = '\xff'; }); }, {"corrupt LZ4 data in LZ4 block 0 of the points array"}},
        {"LZ4: decodes to less", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto& h, auto& p) {
             p = lz4Of(std::string(88, 'x')); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"LZ4", "decodes to 88 bytes", "declares 96"}},
        {"LZ4: decodes to more", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto& h, auto& p) {
             p = lz4Of(std::string(200, 'x')); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"corrupt LZ4 data", "96 bytes"}},
        {"LZ4: truncated block", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZ4, [](auto& h, auto& p) {
             p.resize(p.size() - 3); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"corrupt LZ4 data"}},
        {"LZMA: flipped byte (CRC)", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto&, auto& p) {
             p[p.size() / 2] ^= 0x10; }); }, {"corrupt LZMA data in LZMA block 0 of the points array"}},
        {"LZMA: not xz", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto&, auto& p) {
             p[0] = 'x'; }); }, {"LZMA", "not an .xz stream"}},
        {"LZMA: truncated block", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto& h, auto& p) {
             p.resize(p.size() - 5); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"corrupt LZMA data", "truncated"}},
        {"LZMA: decodes to more", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto& h, auto& p) {
             p = lzmaOf(std::string(200, 'x')); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"corrupt LZMA data", "96 bytes"}},
        {"LZMA: decodes to less", Kind::Vtu, [] { return appendedCompressedTet(Packer::LZMA, [](auto& h, auto& p) {
             p = lzmaOf(std::string(88, 'x')); h[3] = static_cast<std::uint32_t>(p.size()); }); }, {"LZMA", "decodes to 88 bytes"}},
        // ---- legacy
        {"valid small vtk (sanity)", Kind::Legacy, [] { return kVtk; }, {}},
        {"valid small 5.1 vtk (sanity)", Kind::Legacy, [] { return kVtk51; }, {}},
        {"not a legacy file", Kind::Legacy, [] { return std::string("hello\n"); }, {"not a legacy VTK file", "line 1"}},
        {"bad format line", Kind::Legacy, [] { return replaced(kVtk, "ASCII", "ASCI"); }, {"ASCII or BINARY", "line 3"}},
        {"POLYDATA", Kind::Legacy, F("wrong-polydata.vtk"), {"POLYDATA", "UNSTRUCTURED_GRID"}},
        {"STRUCTURED_POINTS", Kind::Legacy, F("wrong-structured-points.vtk"), {"STRUCTURED_POINTS", "UNSTRUCTURED_GRID"}},
        {"huge POINTS", Kind::Legacy, [] { return replaced(kVtk, "POINTS 5", "POINTS 4000000000"); }, {"4000000000", "truncated or corrupt"}},
        {"huge CELLS", Kind::Legacy, [] { return replaced(kVtk, "CELLS 2 10", "CELLS 2 4000000000"); }, {"4000000000", "truncated or corrupt"}},
        {"huge binary POINTS", Kind::Legacy, [] { return replaced(fixture("mixed-legacy-binary-42.vtk"), "POINTS 16", "POINTS 1600000000"); }, {"1600000000", "byte "}},
        {"truncated binary", Kind::Legacy, [] {
             std::string s = fixture("mixed-legacy-binary-42.vtk");
             return s.substr(0, s.find("CELLS") + 40);
         }, {"truncated", "byte "}},
        {"truncated ascii", Kind::Legacy, [] { return kVtk.substr(0, kVtk.find("CELL_TYPES") + 15); }, {"truncated"}},
        {"index out of range", Kind::Legacy, [] { return replaced(kVtk, "4 1 2 3 4\n", "4 1 2 3 5\n"); }, {"line 10", "index 5 is out of range (5 points)", "cell 1"}},
        {"index out of range 5.1", Kind::Legacy, [] { return replaced(kVtk51, "0 1 2 3 1 2 3 4", "0 1 2 3 1 2 3 -4"); }, {"index -4 is out of range"}},
        {"unknown cell type", Kind::Legacy, [] { return replaced(kVtk, "10\n10\n", "10\n99\n"); }, {"line 13", "cell type 99"}},
        {"wrong vertex count", Kind::Legacy, [] { return replaced(kVtk, "10\n10\n", "10\n14\n"); }, {"pyramid", "4 vertices, expected 5"}},
        {"cell count overruns list", Kind::Legacy, [] { return replaced(kVtk, "4 1 2 3 4\n", "9 1 2 3 4\n"); }, {"declares 9 vertices", "line 10"}},
        {"cell list longer than cells", Kind::Legacy, [] { return replaced(kVtk, "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\n", "CELLS 2 11\n4 0 1 2 3\n4 1 2 3 4 0\n"); }, {"use 10 integers, but the size is 11"}},
        {"decreasing OFFSETS", Kind::Legacy, [] { return replaced(kVtk51, "0 4 8\n", "0 9 8\n"); }, {"decrease"}},
        {"OFFSETS not from 0", Kind::Legacy, [] { return replaced(kVtk51, "0 4 8\n", "1 4 8\n"); }, {"start at 0"}},
        {"no CONNECTIVITY", Kind::Legacy, [] { return replaced(kVtk51, "CONNECTIVITY", "CONNECTIONS"); }, {"expected CONNECTIVITY"}},
        {"NaN coordinate", Kind::Legacy, [] { return replaced(kVtk, "0 0 1 1 1 1", "0 0 1 1 nan 1"); }, {"non-finite", "point 4", "line 7"}},
        {"POINT_DATA mismatch", Kind::Legacy, [] { return replaced(kVtk, "POINT_DATA 5", "POINT_DATA 6"); }, {"does not match the 5 points", "line 14"}},
        {"CELL_TYPES mismatch", Kind::Legacy, [] { return replaced(kVtk, "CELL_TYPES 2\n10\n10\n", "CELL_TYPES 1\n10\n"); }, {"CELL_TYPES has 1 entries", "2 cells"}},
        {"CELLS without CELL_TYPES", Kind::Legacy, [] { return kVtk.substr(0, kVtk.find("CELL_TYPES")); }, {"CELL_TYPES"}},
        {"bad number", Kind::Legacy, [] { return replaced(kVtk, "1 2 3 4 5\n", "1 2 3 4 5e\n"); }, {"invalid number", "5e", "line 17"}},
        {"unknown data type", Kind::Legacy, [] { return replaced(kVtk, "POINTS 5 double", "POINTS 5 float128"); }, {"unknown data type", "float128"}},
        {"unexpected keyword", Kind::Legacy, [] { return replaced(kVtk, "SCALARS s float", "SCALERS s float"); }, {"unexpected", "SCALERS"}},
        {"short scalars", Kind::Legacy, [] { return replaced(kVtk, "1 2 3 4 5\n", "1 2 3 4\n"); }, {"truncated", "ends after 4 of 5"}},
        {"binary points not ended by newline", Kind::Legacy, [] { return replaced(fixture("mixed-legacy-binary-42.vtk"), "POINTS 16 double\n", "POINTS 16 double x"); }, {"end of the line"}},
        {"POINT_DATA before POINTS", Kind::Legacy, [] { return replaced(kVtk, "POINTS 5 double", "POINT_DATA 5\nPOINTS 5 double"); }, {"POINT_DATA before POINTS"}},
    };
}

TEST(IoHostile, MalformedInputsGiveClearErrors) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.label);
        const std::string name = c.kind == Kind::Vtu ? "hostile.vtu" : "hostile.vtk";
        const Outcome o = tryRead(c.kind, c.make(), name);
        ASSERT_TRUE(o.other.empty()) << "not an InputError: " << o.other;
        if (c.keywords.empty()) {
            EXPECT_TRUE(o.ok) << o.message;
            continue;
        }
        ASSERT_FALSE(o.ok) << "accepted";
        EXPECT_EQ(o.message.rfind(name + ": ", 0), 0u) << o.message;
        for (const auto& k : c.keywords) EXPECT_NE(o.message.find(k), std::string::npos) << "'" << k << "' not in: " << o.message;
    }
}

TEST(IoHostile, PositionsAreExact) {
    // Raw appended data: the byte of the offending value itself.
    std::string s = fixture("mixed-appended-raw-none-u32.vtu");
    const RawGrid good = readVtu(asBytes(s), "x.vtu");
    ASSERT_EQ(good.cellCount(), 10u);
    // The types array is the last appended array: UInt32 byte count, then one byte per cell.
    const std::size_t underscore = s.find("\n   _") + 4;
    const std::size_t typesOffset = [&] {
        const auto p = s.find("Name=\"types\"");
        const auto o = s.find("offset=\"", p) + 8;
        return static_cast<std::size_t>(std::stoul(s.substr(o)));
    }();
    const std::size_t cell3 = underscore + 1 + typesOffset + 4 + 3;
    ASSERT_EQ(static_cast<unsigned char>(s[cell3]), good.types[3]);
    s[cell3] = static_cast<char>(200);
    const Outcome o = tryRead(Kind::Vtu, s, "x.vtu");
    EXPECT_EQ(o.message, "x.vtu: byte " + std::to_string(cell3) +
                             ": cell 3 has cell type 200, which is not a VTK cell type (see vtkCellType.h)");
}

// An accepted truncation must be a consistent, shorter file: all of the points, all of the cells or none (a
// legacy file ends wherever a section ends), and only arrays identical to the full file's.
void expectConsistentPrefix(const RawGrid& part, const RawGrid& full, const std::string& what) {
    EXPECT_EQ(part.points, full.points) << what;
    if (part.cellCount() != 0) {
        EXPECT_EQ(part.connectivity, full.connectivity) << what;
        EXPECT_EQ(part.types, full.types) << what;
    }
    for (const auto* arrays : {&part.pointData, &part.cellData}) {
        const auto& fullArrays = arrays == &part.pointData ? full.pointData : full.cellData;
        for (const auto& a : *arrays) {
            bool found = false;
            for (const auto& b : fullArrays) found |= a.name == b.name && a.components == b.components && a.values == b.values;
            EXPECT_TRUE(found) << what << ": array '" << a.name << "' differs from the full file's";
        }
    }
}

// Truncations at every few bytes and byte flips of small valid files: only InputError or success.
void fuzzFile(const std::string& file, Kind kind, std::size_t truncStep, std::size_t flipStep) {
    const std::string good = fixture(file);
    const RawGrid full = kind == Kind::Vtu ? readVtu(asBytes(good), file) : readVtkLegacy(asBytes(good), file);
    for (std::size_t n = 0; n < good.size(); n += truncStep) {
        const std::string cut = good.substr(0, n);
        const Outcome o = tryRead(kind, cut, file);
        ASSERT_TRUE(o.other.empty()) << file << " truncated to " << n << ": " << o.other;
        if (!o.ok) {
            ASSERT_EQ(o.message.rfind(file + ": ", 0), 0u) << o.message;
        } else {
            const RawGrid part = kind == Kind::Vtu ? readVtu(asBytes(cut), file) : readVtkLegacy(asBytes(cut), file);
            expectConsistentPrefix(part, full, file + " truncated to " + std::to_string(n) + " bytes");
            if (kind == Kind::Vtu) {
                EXPECT_GE(n + 16, good.size()) << file << " truncated to " << n << " bytes was accepted";
            }
        }
    }
    for (std::size_t i = 0; i < good.size(); i += flipStep) {
        for (const unsigned char v : {static_cast<unsigned char>(good[i] ^ 0x01), static_cast<unsigned char>(good[i] ^ 0x80),
                                      static_cast<unsigned char>(0x00), static_cast<unsigned char>(0xff),
                                      static_cast<unsigned char>('9')}) {
            std::string bad = good;
            bad[i] = static_cast<char>(v);
            const Outcome o = tryRead(kind, bad, file);
            ASSERT_TRUE(o.other.empty()) << file << " byte " << i << " = " << int(v) << ": " << o.other;
            if (!o.ok) {
                ASSERT_EQ(o.message.rfind(file + ": ", 0), 0u) << o.message;
            }
        }
    }
}

TEST(IoHostile, TruncateAndFlipAppendedRawZlib) { fuzzFile("mixed-appended-raw-zlib-u64.vtu", Kind::Vtu, 3, 5); }
TEST(IoHostile, TruncateAndFlipAppendedRawLz4) { fuzzFile("mixed-lz4.vtu", Kind::Vtu, 3, 5); }
TEST(IoHostile, TruncateAndFlipBinaryLzma) { fuzzFile("mixed-lzma.vtu", Kind::Vtu, 5, 7); }
TEST(IoHostile, TruncateAndFlipAppendedRawNoneBigEndian) { fuzzFile("mixed-appended-raw-none-u64-be.vtu", Kind::Vtu, 5, 7); }
TEST(IoHostile, TruncateAndFlipAppendedBase64) { fuzzFile("mixed-appended-b64-zlib-u32-be.vtu", Kind::Vtu, 5, 7); }
TEST(IoHostile, TruncateAndFlipBinaryInline) { fuzzFile("mixed-binary-zlib-u64.vtu", Kind::Vtu, 5, 7); }
TEST(IoHostile, TruncateAndFlipAscii) { fuzzFile("mixed-ascii.vtu", Kind::Vtu, 5, 7); }
TEST(IoHostile, TruncateAndFlipPieces) { fuzzFile("pieces-binary.vtu", Kind::Vtu, 11, 13); }
TEST(IoHostile, TruncateAndFlipLegacyBinary) { fuzzFile("mixed-legacy-binary-42.vtk", Kind::Legacy, 1, 3); }
TEST(IoHostile, TruncateAndFlipLegacyBinary51) { fuzzFile("mixed-legacy-binary-51.vtk", Kind::Legacy, 2, 3); }
TEST(IoHostile, TruncateAndFlipLegacyAscii) { fuzzFile("mixed-legacy-ascii-51.vtk", Kind::Legacy, 2, 3); }

} // namespace
} // namespace ugvr::test
