#pragma once
// Antialiased text through FreeType: one face, glyphs rendered once per pixel size and cached, UTF-8 strings
// measured and drawn into an Image8 with the glyphs' coverage as the blending weight.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "output/draw.h"
#include "ugvr/image.h"

namespace ugvr {

// A string's extent at one size, relative to the start of its baseline (y grows downwards).
struct TextExtent {
    int advance = 0;        // pen movement: where the next string would start
    int ascent = 0;         // the face's ascender: rows above the baseline a line needs
    int descent = 0;        // the face's descender: rows below it
    draw::Rect ink;         // the pixels the glyphs touch (empty for blank text)
    // Everything a line of this text occupies: the advance box between ascender and descender, and the ink.
    [[nodiscard]] draw::Rect box() const { return draw::unite({0, -ascent, advance, descent}, ink); }
};

class TextRenderer {
public:
    // Opens the font with FreeType; InputError naming the file when it cannot.
    explicit TextRenderer(const std::string& fontFile);
    ~TextRenderer();
    TextRenderer(const TextRenderer&) = delete;
    TextRenderer& operator=(const TextRenderer&) = delete;

    [[nodiscard]] const std::string& fontFile() const { return file_; }
    // Text of `pixelSize` pixels per em.
    TextExtent measure(std::string_view utf8, int pixelSize);
    // Draws with the baseline starting at pixel column x, row baseline.
    void draw(Image8& image, std::string_view utf8, int pixelSize, int x, int baseline, const draw::Color& color);

private:
    struct Glyph {
        int left = 0, top = 0, width = 0, rows = 0;  // bitmap offset from the pen (top: rows above the baseline)
        long advance = 0;                             // 26.6 fixed point
        unsigned index = 0;                           // glyph index, for kerning
        std::vector<unsigned char> coverage;          // rows x width, 0..255
    };
    const Glyph& glyph(char32_t code, int pixelSize);
    void setSize(int pixelSize);
    // Calls f(glyph, penX) for each character, kerning applied; returns the final pen position (26.6).
    template <class F> long layout(std::string_view utf8, int pixelSize, F&& f);

    struct FreeType;
    std::unique_ptr<FreeType> ft_;
    std::string file_;
    int size_ = 0;
    std::map<std::pair<int, char32_t>, Glyph> cache_;
};

// The code points of UTF-8 text; malformed sequences become U+FFFD.
std::u32string decodeUtf8(std::string_view text);

} // namespace ugvr
