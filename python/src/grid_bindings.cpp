// Grids: read from files, built from arrays, described; the tetrahedral mesh of one of their fields.
#include <cstring>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ugvr/auto_scene.h"
#include "ugvr/mesh_io.h"

namespace ugvr::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style>;

GridHandle readGridFile(const std::string& path, bool mergePoints, std::optional<double> time,
                        std::optional<std::size_t> timeIndex) {
    ReadOptions options;
    options.mergePoints = mergePoints;
    options.time = time;
    options.timeIndex = timeIndex;
    py::gil_scoped_release release;
    return std::make_shared<RawGrid>(readGrid(path, options));
}

template <class T>
std::vector<T> copyOf(const py::array_t<T, py::array::c_style>& a) {
    return std::vector<T>(a.data(), a.data() + a.size());
}

// name -> (tuples, components) float64 arrays, already checked by the Python side.
std::vector<DataArray> dataArrays(const std::vector<std::pair<std::string, DoubleArray>>& arrays) {
    std::vector<DataArray> out;
    for (const auto& [name, values] : arrays) {
        DataArray d;
        d.name = name;
        d.components = values.ndim() == 2 ? static_cast<int>(values.shape(1)) : 1;
        d.values = copyOf(values);
        out.push_back(std::move(d));
    }
    return out;
}

// Point indices, checked in Python to lie in [0, points), narrowed to the grid's 32 bits; a mesh with more points
// than ugvr numbers is refused here.
std::vector<VertexIndex> vertexIndices(const py::array_t<std::int64_t, py::array::c_style>& connectivity, std::size_t points) {
    if (points > static_cast<std::size_t>(std::numeric_limits<VertexIndex>::max()) - 1) {
        throw py::value_error(std::to_string(points) + " points: ugvr numbers points in 32 bits (at most 2,147,483,646)");
    }
    const std::int64_t* v = connectivity.data();
    std::vector<VertexIndex> out(static_cast<std::size_t>(connectivity.size()));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<VertexIndex>(v[i]);
    return out;
}

// The arrays were validated in Python (shapes, dtypes, finite values, indices); the cells are checked again by
// buildTetMesh, as a file's are.
GridHandle gridFromArrays(const std::string& name, const DoubleArray& points,
                          const py::array_t<std::int64_t, py::array::c_style>& connectivity,
                          const py::array_t<std::int64_t, py::array::c_style>& offsets,
                          const py::array_t<std::uint8_t, py::array::c_style>& types,
                          const std::vector<std::pair<std::string, DoubleArray>>& pointData,
                          const std::vector<std::pair<std::string, DoubleArray>>& cellData,
                          const std::string& activePointScalars, const std::string& activeCellScalars) {
    auto grid = std::make_shared<RawGrid>();
    grid->source = name;
    grid->points = copyOf(points);
    grid->connectivity = vertexIndices(connectivity, grid->pointCount());
    grid->offsets = copyOf(offsets);
    grid->types = copyOf(types);
    grid->pointData = dataArrays(pointData);
    grid->cellData = dataArrays(cellData);
    grid->activePointScalars = activePointScalars;
    grid->activeCellScalars = activeCellScalars;
    return grid;
}

py::array_t<double> arrayValues(const DataArray& d) {
    py::array_t<double> out({static_cast<py::ssize_t>(d.tuples()), static_cast<py::ssize_t>(d.components)});
    if (!d.values.empty()) std::memcpy(out.mutable_data(), d.values.data(), d.values.size() * sizeof(double));
    return out;
}

const DataArray* findArray(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const DataArray& d : arrays)
        if (d.name == name) return &d;
    return nullptr;
}

py::list arrayList(const std::vector<DataArray>& arrays) {
    py::list out;
    for (const DataArray& d : arrays) out.append(py::make_tuple(d.name, d.components));
    return out;
}

PreparedHandle prepare(const GridHandle& grid, const std::string& field, int component) {
    py::gil_scoped_release release;
    auto prepared = std::make_shared<PreparedMesh>();
    prepared->mesh = buildTetMesh(*grid, FieldSelection{field, component});
    prepared->component = component;
    return prepared;
}

py::tuple boundsOf(const Bounds& b) {
    return py::make_tuple(b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2]);
}

} // namespace

void bindGrid(py::module_& m) {
    py::class_<RawGrid, std::shared_ptr<RawGrid>>(m, "Grid", "A grid as a file holds it: every cell type, every array.")
        .def_property_readonly("source", [](const RawGrid& g) { return g.source; })
        .def_property_readonly("n_points", &RawGrid::pointCount)
        .def_property_readonly("n_cells", &RawGrid::cellCount)
        .def_property_readonly("point_arrays", [](const RawGrid& g) { return arrayList(g.pointData); })
        .def_property_readonly("cell_arrays", [](const RawGrid& g) { return arrayList(g.cellData); })
        .def_property_readonly("active_point_scalars", [](const RawGrid& g) { return g.activePointScalars; })
        .def_property_readonly("active_cell_scalars", [](const RawGrid& g) { return g.activeCellScalars; })
        .def_property_readonly("warnings", [](const RawGrid& g) { return g.warnings; })
        .def_property_readonly("cell_types",
                               [](const RawGrid& g) {
                                   py::array_t<std::uint8_t> out(static_cast<py::ssize_t>(g.types.size()));
                                   if (!g.types.empty()) std::memcpy(out.mutable_data(), g.types.data(), g.types.size());
                                   return out;
                               })
        .def_property_readonly("points",
                               [](const RawGrid& g) {
                                   py::array_t<double> out({static_cast<py::ssize_t>(g.pointCount()), py::ssize_t{3}});
                                   if (!g.points.empty()) std::memcpy(out.mutable_data(), g.points.data(), g.points.size() * sizeof(double));
                                   return out;
                               })
        .def("point_array",
             [](const RawGrid& g, const std::string& name) -> py::object {
                 const DataArray* d = findArray(g.pointData, name);
                 return d ? py::object(arrayValues(*d)) : py::none();
             })
        .def("cell_array",
             [](const RawGrid& g, const std::string& name) -> py::object {
                 const DataArray* d = findArray(g.cellData, name);
                 return d ? py::object(arrayValues(*d)) : py::none();
             })
        .def("describe", [](const RawGrid& g) { return describeGrid(g); })
        .def("choose_field", [](const RawGrid& g) {
            const FieldChoice c = chooseField(g);
            return py::make_tuple(c.name, c.reason);
        });
    m.def("cell_type_name", &cellTypeName);
    m.def("read_grid", &readGridFile, py::arg("path"), py::arg("merge_points") = false, py::arg("time") = py::none(),
          py::arg("time_index") = py::none());
    m.def("grid_from_arrays", &gridFromArrays);

    py::class_<PreparedMesh, std::shared_ptr<PreparedMesh>>(m, "TetMesh", "The tetrahedral mesh of one field of a grid.")
        .def_property_readonly("n_tets", [](const PreparedMesh& p) { return p.mesh.tetCount(); })
        .def_property_readonly("n_points", [](const PreparedMesh& p) { return p.mesh.pointCount(); })
        .def_property_readonly("field", [](const PreparedMesh& p) { return p.mesh.fieldName; })
        .def_property_readonly("component", [](const PreparedMesh& p) { return p.component; })
        .def_property_readonly("association",
                               [](const PreparedMesh& p) { return p.mesh.association == FieldAssociation::Point ? "point" : "cell"; })
        .def_property_readonly("range", [](const PreparedMesh& p) { return py::make_tuple(p.mesh.scalarMin, p.mesh.scalarMax); })
        .def_property_readonly("bounds", [](const PreparedMesh& p) { return boundsOf(p.mesh.bounds); })
        .def_property_readonly("warnings", [](const PreparedMesh& p) { return p.mesh.report.warnings; });
    m.def("prepare", &prepare, py::arg("grid"), py::arg("field"), py::arg("component") = -1);
}

} // namespace ugvr::python
