// See ugvr/series_reader.h.
#include "ugvr/series_reader.h"

#include "io/file_bytes.h"
#include "io/io_common.h"
#include "io/vtu_reader.h"
#include "ugvr/error.h"

namespace ugvr {

SeriesReader::Step SeriesReader::read(std::size_t k, const std::vector<std::string>& arrays) {
    const TimeStep& step = series_.steps.at(k);
    // Merged points renumber the point arrays with the points: such steps are read whole.
    const bool single = step.parts.size() == 1 && !step.fileStep && !options_.mergePoints;
    if (single) {
        const std::string& file = step.parts[0];
        try {
            const io::FileBytes bytes(file, "a mesh file");
            if (io::vtkXmlRootType(bytes.bytes()) == "UnstructuredGrid") {
                io::VtuStep vtu = io::readVtuStep(bytes.bytes(), file, previousGeometry_.empty() ? nullptr : &previousGeometry_, arrays);
                if (!vtu.geometryAsPrevious) previousGeometry_ = std::move(vtu.geometryBytes);
                return {std::move(vtu.grid), vtu.geometryOmitted};
            }
        } catch (const InputError& e) {
            if (file == series_.origin) throw;  // a single file: its own message says it all
            throw InputError(series_.origin + ": step " + std::to_string(k) + ": " + e.what());
        }
    }
    previousGeometry_.clear();
    return {readTimeStep(series_, k, options_), false};
}

void takeGeometry(RawGrid& grid, const RawGrid& geometry) {
    grid.points = geometry.points;
    grid.connectivity = geometry.connectivity;
    grid.offsets = geometry.offsets;
    grid.types = geometry.types;
}

} // namespace ugvr
