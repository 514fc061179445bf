#pragma once
// Which font file the annotations use: the one named (--font), else $UGVR_FONT, else DejaVu Sans where the
// distributions put it (Debian's fonts-dejavu-core: /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf). No
// fontconfig: the look of a figure must not depend on the machine's font settings.
#include <string>
#include <vector>

namespace ugvr {

// The folders searched for DejaVuSans.ttf, in order.
const std::vector<std::string>& standardFontFolders();

// The font file to use. Throws InputError when the named file or $UGVR_FONT does not exist, or when no
// DejaVuSans.ttf is found, saying where it looked and how to fix it.
std::string findFont(const std::string& named);

} // namespace ugvr
