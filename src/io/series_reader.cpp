// See ugvr/series_reader.h.
#include "ugvr/series_reader.h"

#include <optional>
#include <span>

#include "io/file_bytes.h"
#include "io/io_common.h"
#include "io/vtu_reader.h"
#include "ugvr/error.h"

namespace ugvr {

struct SeriesReader::Previous {
    std::unique_ptr<io::FileBytes> file;
    io::GeometryRecord geometry;  // of `file`'s bytes
};

SeriesReader::SeriesReader(const TimeSeries& series, ReadOptions options) : series_(series), options_(std::move(options)) {}

SeriesReader::~SeriesReader() = default;

SeriesReader::Step SeriesReader::read(std::size_t k, const std::vector<std::string>& arrays) {
    const TimeStep& step = series_.steps.at(k);
    // Merged points renumber the point arrays with the points: such steps are read whole.
    const bool single = step.parts.size() == 1 && !step.fileStep && !options_.mergePoints;
    if (single) {
        const std::string& file = step.parts[0];
        try {
            auto bytes = std::make_unique<io::FileBytes>(file, "a mesh file");
            // The kept file cut short by another program (its end reads as zeros): nothing to compare with.
            if (previous_ && previous_->file->truncated()) previous_.reset();
            std::optional<io::VtuStep> step = bytes->parse([&](std::span<const std::uint8_t> b) -> std::optional<io::VtuStep> {
                if (io::vtkXmlRootType(b) != "UnstructuredGrid") return std::nullopt;
                io::VtuStep s = io::readVtuStep(b, file, previous_ ? &previous_->geometry : nullptr, arrays);
                if (previous_ && previous_->file->truncated()) {  // cut short during the comparison: read it whole
                    previous_.reset();
                    s = io::readVtuStep(b, file, nullptr, arrays);
                }
                return s;
            });
            if (step) {
                io::VtuStep& vtu = *step;
                // Geometry as before: the record of the file it was first read from stays (its bytes are the same).
                if (!vtu.geometryAsPrevious) {
                    previous_.reset();  // the older file is let go before this one is kept
                    if (!vtu.geometry.empty()) previous_ = std::make_unique<Previous>(Previous{std::move(bytes), std::move(vtu.geometry)});
                }
                return {std::move(vtu.grid), vtu.geometryOmitted};
            }
        } catch (const InputError& e) {
            if (file == series_.origin) throw;  // a single file: its own message says it all
            throw InputError(series_.origin + ": step " + std::to_string(k) + ": " + e.what());
        }
    }
    previous_.reset();
    return {readTimeStep(series_, k, options_), false};
}

} // namespace ugvr
