#pragma once
// Reads the steps of a time series one after another, as a renderer does. A solver that keeps its mesh writes the
// same points and cells again with every step's field: a step whose points and cells are stored in the very bytes
// of the step read before (compared byte for byte, before anything is decoded) is read without decoding them,
// and with only the arrays it is asked for. Such steps are single-file .vtu steps (any format, encoding and
// compressor); other steps (a .pvtu, several parts, other formats, merged points) are read whole, and so are
// steps whose geometry is stored in other bytes (the caller can still compare the decoded geometry: sameGeometry).
// The file of the step last read whole stays mapped while the reader lives, for the comparison (its geometry is
// not copied): its steps' files must not be truncated meanwhile (as no file may be while it is read).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ugvr/grid.h"
#include "ugvr/mesh_io.h"
#include "ugvr/time_series.h"

namespace ugvr {

class SeriesReader {
public:
    SeriesReader(const TimeSeries& series, ReadOptions options);
    ~SeriesReader();
    SeriesReader(const SeriesReader&) = delete;
    SeriesReader& operator=(const SeriesReader&) = delete;

    struct Step {
        RawGrid grid;
        // The grid holds no points and no cells, and only the arrays asked for: its file stores its points and
        // cells in the same bytes as the step read before did, and they are that step's (its field is made with
        // them, not with a copy: meshField(mesh, geometry, arrays, field)).
        bool geometryAsBefore = false;
    };
    // Step k, as readTimeStep reads it. `arrays`: the point or cell arrays the caller needs when the geometry is
    // as before (empty, or none of them in the step: the step is read whole).
    Step read(std::size_t k, const std::vector<std::string>& arrays);

private:
    const TimeSeries& series_;
    ReadOptions options_;
    // The step read last: its file's bytes (kept mapped, not copied) and where its geometry lies in them; none: not
    // known.
    struct Previous;
    std::unique_ptr<Previous> previous_;
};

} // namespace ugvr
