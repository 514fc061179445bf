#pragma once
// The C++ half of the Python module (ugvr._ugvr): each bind* adds one part of the library to it. The Python
// package (python/ugvr/) builds the documented API on top: validation of numpy input, exceptions with
// attributes, the Image wrapper.
#include <memory>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "ugvr/grid.h"
#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::python {

namespace py = pybind11;

// A grid as read or built from arrays; shared, never changed once made.
using GridHandle = std::shared_ptr<RawGrid>;

// The tetrahedral mesh of one field of a grid (made once per field, shared by scenes and renderers).
struct PreparedMesh {
    TetMesh mesh;
    int component = -1;  // the FieldSelection's
};
using PreparedHandle = std::shared_ptr<PreparedMesh>;

void bindErrors(py::module_& m);
void bindGrid(py::module_& m);
void bindScene(py::module_& m);
void bindRenderer(py::module_& m);
void bindImage(py::module_& m);

// The scene as `ugvr render --scene` settles it once the mesh is read (apps/ugvr/scene_setup.cpp): its colormap
// over the field's range, the camera options at their defaults, validated (InputError naming `name`), and the
// transfer function's warnings in `warnings`.
Scene sceneForMesh(const Scene& scene, const TetMesh& mesh, const std::string& name, std::vector<std::string>& warnings);

} // namespace ugvr::python
