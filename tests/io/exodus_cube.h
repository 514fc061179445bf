#pragma once
// Exodus II files with side sets, written through the Exodus library's own API for the side set tests
// (tests/io/exodus_side_set_test.cpp, tests/cli/exodus_side_set_cli_test.cpp): a cube [0, 2]^3 of 2 x 2 x 2 unit
// hexahedra (one HEX8 block) or of the same cubes cut into 6 tetrahedra each (one TETRA block), with a nodal
// variable T = x + 2y + 3z, an element variable c (the element's number) and side sets found by geometry.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ugvr::test {

struct ExoSideSet {
    std::int64_t id = 0;
    std::string name;
    std::vector<std::int64_t> elements, sides;  // 1-based, as the file stores them
};

struct ExoBlockSpec {
    std::int64_t id = 0;
    std::string type;  // "HEX8", "TETRA", "WEDGE", "PYRAMID", "SHELL4", ...
    int nodesPerElement = 0;
    std::vector<std::int64_t> conn;  // 1-based
};

struct ExoModel {
    std::vector<double> x, y, z;
    std::vector<ExoBlockSpec> blocks;
    std::vector<ExoSideSet> sideSets;
};

// The cube of hexahedra (tetra false) or tetrahedra; no side sets yet.
ExoModel exoCube(bool tetra);
// The side set of every side (Exodus numbering, the manual's tables) of the model's elements whose corners all
// satisfy `on` (x, y, z).
ExoSideSet sidesWhere(const ExoModel& model, std::int64_t id, const std::string& name,
                      const std::function<bool(double, double, double)>& on);
// The corners (1-based local node numbers) of side `side` of an element of `type`, from the manual's tables.
std::vector<int> manualSide(const std::string& type, int side);
// Writes the model (T and c, one time step); throws std::runtime_error when the library refuses.
void writeExoModel(const std::string& path, const ExoModel& model);

} // namespace ugvr::test
