// Writes the seed corpus of fuzz_cgns (fuzz/corpus/cgns/) through the CGNS library (cgns_writer.h): a piece of
// ONERA M6 (24 tetrahedra) and the grid of every volume cell type, as HDF5 and ADF, in MIXED and per-type
// sections, in two zones, with two solutions, time steps and TETRA_10.
// Usage: ugvr_make_cgns_seeds data/onera-m6-small.vtu tests/fixtures/mesh-io/mixed-ascii.vtu fuzz/corpus/cgns
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "cgns_writer.h"
#include "ugvr/mesh_io.h"

namespace {

// Cells [first, first + count) of `g`, with all its points (the writer writes the points the cells use).
ugvr::RawGrid cells(const ugvr::RawGrid& g, std::size_t first, std::size_t count) {
    ugvr::RawGrid p = g;
    p.connectivity.clear();
    p.offsets.assign(1, 0);
    p.types.clear();
    for (std::size_t c = first; c < first + count; ++c) {
        for (auto i = g.offsets[c]; i < g.offsets[c + 1]; ++i) p.connectivity.push_back(g.connectivity[static_cast<std::size_t>(i)]);
        p.offsets.push_back(static_cast<std::int64_t>(p.connectivity.size()));
        p.types.push_back(g.types[c]);
    }
    p.cellData.clear();
    return p;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s ONERA.vtu MIXED.vtu OUT-DIR\n", argv[0]);
        return 2;
    }
    try {
        const ugvr::RawGrid onera = cells(ugvr::readGrid(argv[1]), 1000, 24), mixed = ugvr::readGrid(argv[2]);
        const std::filesystem::path out = argv[3];
        std::filesystem::create_directories(out);
        auto write = [&](const ugvr::RawGrid& g, const char* name, ugvr::test::CgnsWriteOptions o) {
            ugvr::test::writeCgns(g, (out / name).string(), o);
        };
        ugvr::test::CgnsWriteOptions o;
        write(onera, "onera-piece-hdf5.cgns", o);
        o.adf = true;
        write(onera, "onera-piece-adf.cgns", o);
        o = {};
        o.higherOrder = true;
        write(onera, "onera-piece-tetra10.cgns", o);
        o = {};
        o.mixed = true;
        write(mixed, "mixed-hdf5.cgns", o);
        o.adf = true;
        write(mixed, "mixed-adf.cgns", o);
        o = {};
        o.zones = 2;
        o.secondSolution = true;
        write(mixed, "sections-zones-solutions.cgns", o);
        o = {};
        o.times = {0.0, 0.5, 2.0};
        write(mixed, "time-steps.cgns", o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
