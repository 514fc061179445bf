// See exodus_sides.h. The tables are 1-based in the manual; here 0-based.
#include "io/exodus_sides.h"

#include "ugvr/grid.h"

namespace ugvr::io {

namespace {

struct SideTable {
    int count = 0;
    std::array<LocalFace, 6> sides{};
};

const SideTable* tableOf(std::uint8_t vtkType) {
    static const SideTable kTetra{4, {{{3, {0, 1, 3}}, {3, {1, 2, 3}}, {3, {0, 3, 2}}, {3, {0, 2, 1}}}}};
    static const SideTable kHex{6, {{{4, {0, 1, 5, 4}}, {4, {1, 2, 6, 5}}, {4, {2, 3, 7, 6}}, {4, {0, 4, 7, 3}}, {4, {0, 3, 2, 1}},
                                     {4, {4, 5, 6, 7}}}}};
    static const SideTable kWedge{5, {{{4, {0, 1, 4, 3}}, {4, {1, 2, 5, 4}}, {4, {0, 3, 5, 2}}, {3, {0, 2, 1}}, {3, {3, 4, 5}}}}};
    static const SideTable kPyramid{5, {{{3, {0, 1, 4}}, {3, {1, 2, 4}}, {3, {2, 3, 4}}, {3, {0, 4, 3}}, {4, {0, 3, 2, 1}}}}};
    switch (vtkType) {
    case kVtkTetra: return &kTetra;
    case kVtkHexahedron: return &kHex;
    case kVtkWedge: return &kWedge;
    case kVtkPyramid: return &kPyramid;
    default: return nullptr;
    }
}

} // namespace

int exodusSideCount(std::uint8_t vtkType) {
    const SideTable* t = tableOf(vtkType);
    return t ? t->count : 0;
}

std::optional<LocalFace> exodusSide(std::uint8_t vtkType, std::int64_t side) {
    const SideTable* t = tableOf(vtkType);
    if (!t || side < 1 || side > t->count) return std::nullopt;
    return t->sides[static_cast<std::size_t>(side - 1)];
}

} // namespace ugvr::io
