// The library's two exceptions as Python exceptions: subclasses of ugvr.FormatError and ugvr.UsageError
// (python/ugvr/_errors.py), which the package's calls raise again as the error of their context (a scene's:
// SceneError), with the file, position and problem taken apart.
#include "bindings.h"

#include "ugvr/error.h"

namespace ugvr::python {

void bindErrors(py::module_& m) {
    const py::module_ errors = py::module_::import("ugvr._errors");
    py::register_exception<InputError>(m, "InputError", errors.attr("FormatError"));
    py::register_exception<UsageError>(m, "UsageError", errors.attr("UsageError"));
}

} // namespace ugvr::python
