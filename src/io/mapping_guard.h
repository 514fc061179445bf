#pragma once
// Guards read-only file mappings against the file being truncated in place by another program. The pages past
// the file's new end vanish from every mapping of it, and reading one raises SIGBUS: without a guard the process
// dies. The guard's handler maps zero pages over the vanished part of a guarded mapping and marks it; the reading
// goes on, on zeros, and the mapping's owner (FileBytes) then reports the file as truncated, whatever its parser
// made of the zeros. A SIGBUS elsewhere has the effect it had before the guard (the handler before it, or death).
#include <cstddef>

namespace ugvr::io {

// Guards [base, base + size), a mapping of a file; returns its slot, or -1 when every slot is taken (the caller
// then reads the file instead of mapping it).
[[nodiscard]] int guardMapping(const void* base, std::size_t size);
// Whether a read past the file's end met zeros in the mapping of `slot` since it was guarded.
[[nodiscard]] bool mappingTruncated(int slot);
// Stops guarding `slot` (before the mapping is unmapped).
void unguardMapping(int slot);

} // namespace ugvr::io
