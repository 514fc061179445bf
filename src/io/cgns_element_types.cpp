// See cgns_element_types.h.
#include "io/cgns_element_types.h"

#include <cgnslib.h>

#include "ugvr/grid.h"

namespace ugvr::io {

CgnsElementKind cgnsElementKind(int type) {
    switch (type) {
    case CGNS_ENUMV(TETRA_4): return {kVtkTetra, 4, true, false};
    case CGNS_ENUMV(TETRA_10): case CGNS_ENUMV(TETRA_16): case CGNS_ENUMV(TETRA_20): case CGNS_ENUMV(TETRA_22):
    case CGNS_ENUMV(TETRA_34): case CGNS_ENUMV(TETRA_35):
        return {kVtkTetra, 4, true, true};
    case CGNS_ENUMV(PYRA_5): return {kVtkPyramid, 5, true, false};
    case CGNS_ENUMV(PYRA_13): case CGNS_ENUMV(PYRA_14): case CGNS_ENUMV(PYRA_21): case CGNS_ENUMV(PYRA_29):
    case CGNS_ENUMV(PYRA_30): case CGNS_ENUMV(PYRA_P4_29): case CGNS_ENUMV(PYRA_50): case CGNS_ENUMV(PYRA_55):
        return {kVtkPyramid, 5, true, true};
    case CGNS_ENUMV(PENTA_6): return {kVtkWedge, 6, true, false};
    case CGNS_ENUMV(PENTA_15): case CGNS_ENUMV(PENTA_18): case CGNS_ENUMV(PENTA_24): case CGNS_ENUMV(PENTA_38):
    case CGNS_ENUMV(PENTA_40): case CGNS_ENUMV(PENTA_33): case CGNS_ENUMV(PENTA_66): case CGNS_ENUMV(PENTA_75):
        return {kVtkWedge, 6, true, true};
    case CGNS_ENUMV(HEXA_8): return {kVtkHexahedron, 8, true, false};
    case CGNS_ENUMV(HEXA_20): case CGNS_ENUMV(HEXA_27): case CGNS_ENUMV(HEXA_32): case CGNS_ENUMV(HEXA_56):
    case CGNS_ENUMV(HEXA_64): case CGNS_ENUMV(HEXA_44): case CGNS_ENUMV(HEXA_98): case CGNS_ENUMV(HEXA_125):
        return {kVtkHexahedron, 8, true, true};
    case CGNS_ENUMV(NFACE_n): return {0, 0, true, false};
    default: return {};
    }
}

} // namespace ugvr::io
