#pragma once
// A walk of a CGNS file's node tree through the library's low-level interface (cgns_io.h), before cg_open:
// cg_open reads the whole tree and allocates for every node's declared number of children before ugvr sees
// any of it, and for the data of the nodes it reads whole (ZoneType, descriptors), exiting the process when an
// allocation fails (an ADF file stores those numbers as text in the node's header: a damaged one made the
// library allocate 4 GiB). The walk refuses what no real file of that size holds.
#include <cstdint>
#include <string>

namespace ugvr::io {

// The most nodes a file of `fileBytes` bytes is allowed: every node of an ADF file takes a header and a
// sub-node table entry (about 300 bytes), an HDF5 one a group with its attributes (more); small files get a
// floor, so that a count's allocation stays small whatever the file.
[[nodiscard]] std::uint64_t cgnsNodeBudget(std::uint64_t fileBytes);
inline constexpr int kMaxCgnsNodeDepth = 64;  // the library's cg_goto reaches 20 levels

// Throws an InputError "path: node /Base/Zone: what" when a node declares more children than the budget has
// left, data larger than the file holds (HDF5: 1032 times, deflate's best ratio), or when the tree is deeper than kMaxCgnsNodeDepth (a node that is its own ancestor: the walk follows
// links, as the library does, so a node reached twice is allowed, within the budget). Nodes the library cannot
// read are skipped: cg_open reports them in its own words. The caller holds cgnsLibraryMutex.
void checkCgnsNodeTree(const std::string& path, std::uint64_t fileBytes);

} // namespace ugvr::io
