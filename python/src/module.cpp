// ugvr._ugvr: the library's bindings (bindings.h).
#include "bindings.h"

PYBIND11_MODULE(_ugvr, m) {
    m.doc() = "The C++ side of the ugvr package: use `import ugvr`, not this module.";
    m.attr("__version__") = UGVR_VERSION;
    ugvr::python::bindErrors(m);
    ugvr::python::bindGrid(m);
    ugvr::python::bindScene(m);
    ugvr::python::bindRenderer(m);
    ugvr::python::bindImage(m);
}
