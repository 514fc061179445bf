// Time series: .pvd collections, file series and patterns, the choice of one step.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/time_series.h"

namespace ugvr::test {
namespace {

// One tetrahedron whose point scalars are all `value`.
std::string tetVtu(double value) {
    const std::string v = std::to_string(value);
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
           "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<PointData Scalars=\"s\">\n"
           "<DataArray type=\"Float64\" Name=\"s\" format=\"ascii\">" + v + " " + v + " " + v + " " + v +
           "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
           "0 0 0 1 0 0 0 1 0 0 0 1</DataArray>\n</Points>\n<Cells>\n"
           "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>\n"
           "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
           "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray>\n</Cells>\n</Piece>\n"
           "</UnstructuredGrid>\n</VTKFile>\n";
}

void writeFile(const std::filesystem::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

std::string pvd(const std::string& datasets) {
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" + datasets +
           "</Collection>\n</VTKFile>\n";
}

double firstScalar(const RawGrid& g) { return g.pointData.at(0).values.at(0); }

TEST(TimeSeries, PvdStepsInTimeOrderWithParts) {
    const TempDir dir;
    std::filesystem::create_directory(dir / "data");
    for (const char* name : {"s0", "s1", "s2", "s3"}) writeFile(dir / "data" / (std::string(name) + ".vtu"), tetVtu(10 * (name[1] - '0')));
    writeFile(dir / "data" / "s1b.vtu", tetVtu(11));
    // Listed out of order; step 1 has two parts; file paths relative to the .pvd.
    writeFile(dir / "flow.pvd", pvd("<DataSet timestep=\"0.3\" part=\"0\" file=\"data/s3.vtu\"/>\n"
                                    "<DataSet timestep=\"0\" file=\"data/s0.vtu\"/>\n"
                                    "<DataSet timestep=\"0.1\" part=\"1\" file=\"data/s1b.vtu\"/>\n"
                                    "<DataSet timestep=\"0.1\" part=\"0\" file=\"data/s1.vtu\"/>\n"
                                    "<DataSet timestep=\"0.2\" file=\"data/s2.vtu\"/>\n"));
    const std::string path = (dir / "flow.pvd").string();
    const TimeSeries s = openTimeSeries({path});
    ASSERT_EQ(s.steps.size(), 4u);
    EXPECT_EQ(s.steps[1].time, 0.1);
    ASSERT_EQ(s.steps[1].parts.size(), 2u);
    EXPECT_NE(s.steps[1].parts[0].find("s1.vtu"), std::string::npos);  // by part number
    for (std::size_t k = 0; k < 4; ++k) {
        const RawGrid g = readTimeStep(s, k);
        EXPECT_EQ(firstScalar(g), 10.0 * static_cast<double>(k));
        EXPECT_EQ(g.cellCount(), k == 1 ? 2u : 1u);
    }
    EXPECT_EQ(selectTimeStep(s, std::nullopt, std::nullopt), 0u);
    EXPECT_EQ(selectTimeStep(s, 0.26, std::nullopt), 3u);
    EXPECT_EQ(selectTimeStep(s, 0.15, std::nullopt), 1u);  // as near to 0.1 as to 0.2: the earlier
    EXPECT_EQ(selectTimeStep(s, -5.0, std::nullopt), 0u);
    EXPECT_EQ(selectTimeStep(s, std::nullopt, 2), 2u);
    EXPECT_NE(inputErrorOf([&] { (void)selectTimeStep(s, std::nullopt, 4); }).find("4 time steps (0 to 3)"), std::string::npos);
    // readGrid on the .pvd: the step the options choose, else the first.
    EXPECT_EQ(firstScalar(readGrid(path)), 0.0);
    ReadOptions o;
    o.time = 0.19;
    EXPECT_EQ(firstScalar(readGrid(path, o)), 20.0);
    ReadOptions merge;
    merge.timeIndex = 1;
    merge.mergePoints = true;
    EXPECT_EQ(readGrid(path, merge).pointCount(), 4u);  // the two parts' tetrahedra share their points
    const std::string listing = describeTimeSeries(s);
    EXPECT_NE(listing.find("time steps   4"), std::string::npos) << listing;
    EXPECT_NE(listing.find("t = 0.3"), std::string::npos) << listing;
}

TEST(TimeSeries, FileSeriesSortNumericallyByTheLastNumber) {
    const TempDir dir;
    for (const char* k : {"1", "9", "10", "100"}) writeFile(dir / (std::string("flow_") + k + ".vtu"), tetVtu(std::stod(k)));
    writeFile(dir / "other.vtu", tetVtu(-1));
    const TimeSeries byPattern = openTimeSeries({(dir / "flow_*.vtu").string()});
    ASSERT_EQ(byPattern.steps.size(), 4u);
    std::vector<double> values;
    for (std::size_t k = 0; k < 4; ++k) values.push_back(firstScalar(readTimeStep(byPattern, k)));
    EXPECT_EQ(values, (std::vector<double>{1, 9, 10, 100}));
    EXPECT_EQ(byPattern.steps[3].time, 3.0);
    // The same files given one by one in the shell's (lexical) order.
    const TimeSeries byList = openTimeSeries({(dir / "flow_1.vtu").string(), (dir / "flow_10.vtu").string(),
                                              (dir / "flow_100.vtu").string(), (dir / "flow_9.vtu").string()});
    ASSERT_EQ(byList.steps.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(byList.steps[k].parts, byPattern.steps[k].parts);
    EXPECT_NE(inputErrorOf([&] { (void)openTimeSeries({(dir / "nothing_*.vtu").string()}); }).find("no file matches"), std::string::npos);
    // One file is a series of one step.
    EXPECT_EQ(openTimeSeries({(dir / "other.vtu").string()}).steps.size(), 1u);
}

TEST(TimeSeries, HostileCollections) {
    const TempDir dir;
    writeFile(dir / "a.vtu", tetVtu(1));
    writeFile(dir / "b.vtu", tetVtu(2).replace(tetVtu(2).find("Name=\"s\""), 8, "Name=\"q\""));
    struct Case {
        std::string text, expect;
    };
    const Case cases[] = {
        {pvd(""), "lists no <DataSet"},
        {pvd("<DataSet timestep=\"0\"/>\n"), "has no file attribute"},
        {pvd("<DataSet timestep=\"nan\" file=\"a.vtu\"/>\n"), "expected a finite number"},
        {pvd("<DataSet timestep=\"1x\" file=\"a.vtu\"/>\n"), "timestep=\"1x\""},
        {pvd("<DataSet part=\"p\" file=\"a.vtu\"/>\n"), "part=\"p\""},
        {pvd("<DataSet file=\"a.vtu\"/>\n<DataSet file=\"b.vtu\"/>\n"), "need the same arrays"},
        {pvd("<DataSet file=\"missing.vtu\"/>\n"), "missing.vtu: cannot open"},
        {pvd("<DataSet file=\"bad.pvd\"/>\n"), "is a .pvd collection itself"},
        {"<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n<Collection>\n<DataSet file=\"a.vtu\">\n", "malformed XML"},
        {"<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"></VTKFile>\n", "holds no <Collection>"},
    };
    for (const Case& c : cases) {
        writeFile(dir / "bad.pvd", c.text);
        const std::string e = inputErrorOf([&] { (void)readGrid((dir / "bad.pvd").string()); });
        EXPECT_NE(e.find("bad.pvd"), std::string::npos) << e;
        EXPECT_NE(e.find(c.expect), std::string::npos) << c.expect << "\n" << e;
    }
    writeFile(dir / "ok.pvd", pvd("<DataSet file=\"a.vtu\"/>\n"));
    // The root's attributes on lines of their own, header_type before type: still a collection.
    writeFile(dir / "lines.pvd", "<VTKFile header_type=\"UInt64\"\n  type=\"Collection\">\n<Collection>\n<DataSet file=\"a.vtu\"/>\n"
                                 "</Collection>\n</VTKFile>\n");
    EXPECT_EQ(firstScalar(readGrid((dir / "lines.pvd").string())), 1.0);
    EXPECT_NE(inputErrorOf([&] { (void)openTimeSeries({(dir / "ok.pvd").string(), (dir / "a.vtu").string()}); }).find("give it alone"),
              std::string::npos);
}

} // namespace
} // namespace ugvr::test
