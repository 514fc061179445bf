// Text through FreeType (text_renderer.h).
#include "output/text_renderer.h"

#include <cmath>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "ugvr/error.h"

namespace ugvr {

struct TextRenderer::FreeType {
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    ~FreeType() {
        if (face) FT_Done_Face(face);
        if (library) FT_Done_FreeType(library);
    }
};

namespace {
std::string errorText(FT_Error e) {
    const char* s = FT_Error_String(e);  // null unless FreeType was built with its error strings
    return s ? s : "FreeType error " + std::to_string(e);
}
} // namespace

TextRenderer::TextRenderer(const std::string& fontFile) : ft_(std::make_unique<FreeType>()), file_(fontFile) {
    if (FT_Error e = FT_Init_FreeType(&ft_->library)) throw InputError("cannot start FreeType: " + errorText(e));
    if (FT_Error e = FT_New_Face(ft_->library, fontFile.c_str(), 0, &ft_->face))
        throw InputError(fontFile + ": not a font FreeType can read (" + errorText(e) + ")");
    if (!FT_IS_SCALABLE(ft_->face)) throw InputError(fontFile + ": not a scalable (TrueType or OpenType) font");
}

TextRenderer::~TextRenderer() = default;

void TextRenderer::setSize(int pixelSize) {
    if (pixelSize == size_) return;
    if (FT_Error e = FT_Set_Pixel_Sizes(ft_->face, 0, static_cast<FT_UInt>(pixelSize)))
        throw InputError(file_ + ": cannot set a size of " + std::to_string(pixelSize) + " pixels: " + errorText(e));
    size_ = pixelSize;
}

const TextRenderer::Glyph& TextRenderer::glyph(char32_t code, int pixelSize) {
    const auto key = std::make_pair(pixelSize, code);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    setSize(pixelSize);
    FT_Face face = ft_->face;
    Glyph g;
    g.index = FT_Get_Char_Index(face, code);  // 0, the font's "missing glyph" box, for what it lacks
    // Light hinting: glyphs snapped to the pixel grid vertically only, so that their shapes stay true.
    if (FT_Error e = FT_Load_Glyph(face, g.index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT))
        throw InputError(file_ + ": cannot render character U+" + std::to_string(static_cast<unsigned>(code)) + ": " + errorText(e));
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bm = slot->bitmap;
    g.left = slot->bitmap_left;
    g.top = slot->bitmap_top;
    g.width = static_cast<int>(bm.width);
    g.rows = static_cast<int>(bm.rows);
    g.advance = slot->advance.x;
    g.coverage.resize(static_cast<std::size_t>(g.width) * g.rows);
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.width; ++c) g.coverage[static_cast<std::size_t>(r) * g.width + c] = bm.buffer[r * bm.pitch + c];
    return cache_.emplace(key, std::move(g)).first->second;
}

template <class F>
long TextRenderer::layout(std::string_view utf8, int pixelSize, F&& f) {
    const bool kerning = FT_HAS_KERNING(ft_->face);
    long pen = 0;  // 26.6
    unsigned previous = 0;
    for (char32_t code : decodeUtf8(utf8)) {
        const Glyph& g = glyph(code, pixelSize);
        if (kerning && previous && g.index) {
            setSize(pixelSize);
            FT_Vector delta;
            if (!FT_Get_Kerning(ft_->face, previous, g.index, FT_KERNING_DEFAULT, &delta)) pen += delta.x;
        }
        f(g, static_cast<int>((pen + 32) >> 6));
        pen += g.advance;
        previous = g.index;
    }
    return pen;
}

TextExtent TextRenderer::measure(std::string_view utf8, int pixelSize) {
    TextExtent e;
    const long pen = layout(utf8, pixelSize, [&](const Glyph& g, int x) {
        if (g.width > 0 && g.rows > 0) e.ink = draw::unite(e.ink, {x + g.left, -g.top, x + g.left + g.width, -g.top + g.rows});
    });
    setSize(pixelSize);
    const FT_Size_Metrics& m = ft_->face->size->metrics;
    e.advance = static_cast<int>((pen + 63) >> 6);
    e.ascent = static_cast<int>((m.ascender + 63) >> 6);
    e.descent = static_cast<int>((-m.descender + 63) >> 6);
    return e;
}

void TextRenderer::draw(Image8& image, std::string_view utf8, int pixelSize, int x, int baseline, const draw::Color& color) {
    layout(utf8, pixelSize, [&](const Glyph& g, int penX) {
        const int left = x + penX + g.left, top = baseline - g.top;
        for (int r = 0; r < g.rows; ++r)
            for (int c = 0; c < g.width; ++c)
                if (const unsigned char cov = g.coverage[static_cast<std::size_t>(r) * g.width + c])
                    draw::blend(image, left + c, top + r, color, cov / 255.0);
    });
}

std::u32string decodeUtf8(std::string_view s) {
    std::u32string out;
    constexpr char32_t bad = 0xFFFD;
    for (std::size_t i = 0; i < s.size();) {
        const auto b = static_cast<unsigned char>(s[i]);
        int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
        if (extra < 0) {
            out.push_back(bad);
            ++i;
            continue;
        }
        char32_t c = extra == 0 ? b : b & (0x3F >> extra);
        std::size_t j = i + 1;
        for (; j <= i + extra; ++j) {
            if (j >= s.size() || (static_cast<unsigned char>(s[j]) & 0xC0) != 0x80) break;
            c = (c << 6) | (static_cast<unsigned char>(s[j]) & 0x3F);
        }
        static constexpr char32_t smallest[] = {0, 0x80, 0x800, 0x10000};
        const bool complete = j == i + extra + 1;
        out.push_back(complete && c >= smallest[extra] && c <= 0x10FFFF && !(c >= 0xD800 && c <= 0xDFFF) ? c : bad);
        i = complete ? j : std::max(j, i + 1);
    }
    return out;
}

} // namespace ugvr
