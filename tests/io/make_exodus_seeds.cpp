// Writes the side set seeds of fuzz_exodus (fuzz/corpus/exodus/) through the Exodus library (exodus_cube.h): the
// cube of hexahedra and of tetrahedra with side sets on two of its faces, and one element of each kind (with a
// shell) with a side set of every side. VTK's Exodus writer, which writes the other seeds (fuzz/make_seeds.py),
// writes no side sets.
// Usage: ugvr_make_exodus_seeds fuzz/corpus/exodus
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "exodus_cube.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
        return 2;
    }
    try {
        const std::filesystem::path out = argv[1];
        for (const bool tetra : {false, true}) {
            ugvr::test::ExoModel m = ugvr::test::exoCube(tetra);
            m.sideSets.push_back(ugvr::test::sidesWhere(m, 7, "top", [](double, double, double z) { return z == 2; }));
            m.sideSets.push_back(ugvr::test::sidesWhere(m, 3, "xmin", [](double x, double, double) { return x == 0; }));
            ugvr::test::writeExoModel((out / (tetra ? "cube-tetra-side-sets.exo" : "cube-hex-side-sets.exo")).string(), m);
        }
        ugvr::test::ExoModel kinds;
        for (int i = 0; i < 12; ++i) kinds.x.push_back(i % 2), kinds.y.push_back(i / 2 % 2), kinds.z.push_back(i / 4);
        kinds.blocks = {{1, "TETRA", 4, {1, 2, 3, 5}},
                        {2, "HEX8", 8, {1, 2, 4, 3, 5, 6, 8, 7}},
                        {3, "WEDGE", 6, {1, 2, 3, 5, 6, 7}},
                        {4, "PYRAMID", 5, {5, 6, 8, 7, 10}},
                        {5, "SHELL4", 4, {1, 2, 4, 3}}};
        ugvr::test::ExoSideSet all{11, "every side", {}, {}};
        const int sides[] = {4, 6, 5, 5, 1};
        for (int e = 0; e < 5; ++e)
            for (int s = 1; s <= sides[e]; ++s) all.elements.push_back(e + 1), all.sides.push_back(s);
        kinds.sideSets = {all};
        ugvr::test::writeExoModel((out / "every-side.exo").string(), kinds);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
