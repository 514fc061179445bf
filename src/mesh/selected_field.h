#pragma once
// The field buildTetMesh and meshField take from a grid: the array a FieldSelection names (or the file's active
// scalars), one value a point or a cell (a component, or the magnitude of a vector), and the errors for values
// the renderer refuses.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "ugvr/mesh_io.h"

namespace ugvr::detail {

// A grid's array as the mesh's field.
struct SelectedField {
    const DataArray* array = nullptr;
    FieldAssociation association = FieldAssociation::Point;
    int component = -1;
    bool keepNaN = false;        // NaN values stay (FieldSelection::keepNaN); infinities are still errors
    std::vector<double> values;  // one per point or per cell
};

// Whether a value of the field is refused: non-finite, but for NaN when NaN values are kept.
inline bool refused(const SelectedField& f, double v) { return !std::isfinite(v) && !(f.keepNaN && std::isnan(v)); }

// The array of `grid` that `selection` names, checked (its size against `geometry`'s point and cell counts: the
// same grid, or the points and cells of a step read without them; the component), with its values; no selection:
// no array, point scalars. A grid without arrays gives a warning in `warnings`.
SelectedField selectField(const RawGrid& grid, const RawGrid& geometry, const FieldSelection* selection, const std::string& file,
                          std::vector<std::string>& warnings);

// The error for a refused value of the field: which array, tuple and component, and how to render NaN.
[[noreturn]] void nonFinite(const std::string& file, const SelectedField& f, std::size_t tuple, double value);

} // namespace ugvr::detail
