#pragma once
// What the CGNS reader does with each CGNS ElementType_t (SIDS 3.4): the VTK cell a volume element becomes, read
// by its corner nodes (higher-order elements list their corners first), and which elements are skipped.
#include <cstdint>

namespace ugvr::io {

struct CgnsElementKind {
    std::uint8_t vtk = 0;       // the VTK cell (tetra, pyramid, wedge, hexahedron); 0: not read
    int corners = 0;            // nodes taken from the element's list, its first ones
    bool volume = false;        // a 3-D element: it has a cell-centred value (NFACE_n polyhedra too, though skipped)
    bool higherOrder = false;   // more nodes than corners: read by its corners, with a warning
};

// `type`: an ElementType_t value (MIXED and unknown values give a kind with nothing read).
[[nodiscard]] CgnsElementKind cgnsElementKind(int type);

// CGNS's PENTA_6 turns its first triangle towards the second, VTK's wedge the other way.
inline constexpr int kPentaToWedge[6] = {0, 2, 1, 3, 5, 4};

} // namespace ugvr::io
