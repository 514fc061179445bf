#pragma once
// The PNG encoder (libpng's full API), its settings in one place (png_encoder.cpp: the zlib level, strategy and
// row filter, with why): the encoded pixels are exact whatever they are; they trade file size against the
// time to encode, which the writer thread spends on every frame.
#include <cstdio>
#include <string>
#include <vector>

#include "ugvr/image.h"

namespace ugvr::output {

// Encodes `image` (RGB or RGBA, 8 bits) into `file`. Returns "" or what failed (with the system's reason for
// a failed write, e.g. "write error (No space left on device)").
[[nodiscard]] std::string encodePngToFile(const Image8& image, std::FILE* file);
// Encodes `image` into memory. Throws InputError.
std::vector<unsigned char> encodePngToMemory(const Image8& image);

} // namespace ugvr::output
