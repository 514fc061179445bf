#pragma once
// The Exodus II side numbering (the Exodus II manual's side-to-node tables, as ex_get_side_set_node_list applies
// them): side s of an element is a face given by the element's local node numbers.
#include <array>
#include <cstdint>
#include <optional>

namespace ugvr::io {

struct LocalFace {
    int corners = 0;                 // 3 or 4
    std::array<int, 4> nodes{};      // 0-based local node numbers, in the manual's order around the face
};

// How many sides an element of VTK type `vtkType` (tetra, hexahedron, wedge, pyramid) has; 0 for other types.
[[nodiscard]] int exodusSideCount(std::uint8_t vtkType);
// Side `side` (1-based, as a side set stores it) of such an element; nullopt when the element has no such side.
[[nodiscard]] std::optional<LocalFace> exodusSide(std::uint8_t vtkType, std::int64_t side);

} // namespace ugvr::io
