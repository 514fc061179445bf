#pragma once
// Several .vtu files (the pieces of a .pvtu) read into one grid with no joining copy: every file's headers first
// (its pieces' counts, and its connectivity's length from that array's own header), the joined arrays sized
// once, then every array of every piece decoded straight into its slice of them, the connectivity and the
// offsets rebased as they are converted. The arrays are decoded on parallel threads, the largest first.
#include <string>
#include <vector>

#include "io/grid_join.h"
#include "ugvr/grid.h"

namespace ugvr::io {

struct PieceFile {
    std::string path;   // to open
    std::string label;  // for messages: piece 3 ("flow_3.vtu")
};

// The files' pieces joined in their order (points not merged), as joinGrids joins the files read one by one.
// Every piece must hold the arrays `pointArrays` and `cellArrays` (name, components, type). Errors name
// `indexPath` and the label of the file at fault; of several, the first file's (messages do not depend on timing).
[[nodiscard]] RawGrid readPiecesJoined(const std::vector<PieceFile>& files, const std::vector<ArraySignature>& pointArrays,
                                       const std::vector<ArraySignature>& cellArrays, const std::string& indexPath);

} // namespace ugvr::io
