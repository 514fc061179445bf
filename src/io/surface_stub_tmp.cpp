#include "ugvr/surface.h"
#include "ugvr/error.h"
namespace ugvr {
SurfaceMesh readSurface(const std::string& path, const FieldSelection&) { throw InputError(path + ": surface files not yet"); }
}
