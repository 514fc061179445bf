#pragma once
// Writes a grid the project reads (a .vtu) as a CGNS file through the CGNS library's own API, for the CGNS
// reader's tests: the library is the writer, so the files are CGNS as the library defines it.
#include <string>
#include <vector>

#include "ugvr/grid.h"

namespace ugvr::test {

struct CgnsWriteOptions {
    int zones = 1;              // the cells cut into this many zones, each with the points its cells use
    bool mixed = false;         // one MIXED section per zone (2-D cells inside it where the grid has them)
    bool boundaryFirst = true;  // not mixed: the grid's triangles and quads in a section numbered before the volume ones
    bool higherOrder = false;   // tetrahedra as TETRA_10 (mid-edge nodes added)
    bool adf = false;           // ADF rather than HDF5
    // Point data at Vertex, cell data at CellCenter (the volume cells' values); 3-component arrays as NameX,
    // NameY, NameZ; arrays of other component counts are not written.
    bool secondSolution = false;  // also a Vertex solution "Doubled": every point array times 2
    // Time steps: when not empty, one Vertex solution per time (point data + 0.5 * k), BaseIterativeData's
    // TimeValues and ZoneIterativeData's FlowSolutionPointers.
    std::vector<double> times;
};

// Throws std::runtime_error with the library's message when the library refuses.
void writeCgns(const RawGrid& grid, const std::string& path, const CgnsWriteOptions& options = {});

} // namespace ugvr::test
