// Text through FreeType: the font is found, glyphs are drawn where measured, sizes scale, bad fonts are errors.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "output/font_file.h"
#include "output/legend.h"
#include "output/text_renderer.h"
#include "test_support.h"
#include "ugvr/error.h"

namespace ugvr {
namespace {

// The background-coloured frame a test draws on.
Image8 blank(int w, int h, int channels = 3, unsigned char value = 0) {
    Image8 img(w, h, channels);
    std::fill(img.bytes.begin(), img.bytes.end(), value);
    return img;
}

// Rows and columns of the pixels that differ from `value`.
draw::Rect inked(const Image8& img, unsigned char value = 0) {
    draw::Rect r{img.width, img.height, 0, 0};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.pixel(x, y)[0] != value) r = {std::min(r.x0, x), std::min(r.y0, y), std::max(r.x1, x + 1), std::max(r.y1, y + 1)};
    return r;
}

TEST(Font, DejaVuSansIsFoundInTheStandardFolders) {
    ::unsetenv("UGVR_FONT");
    const std::string file = findFont("");
    EXPECT_NE(file.find("DejaVuSans.ttf"), std::string::npos) << file;
    TextRenderer text(file);  // and FreeType opens it
    EXPECT_GT(text.measure("0", 12).advance, 0);
}

TEST(Font, AMissingOrBadFontIsAClearError) {
    test::TempDir dir;
    try {
        findFont((dir / "no-such.ttf").string());
        FAIL() << "no error for a missing --font";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--font " + (dir / "no-such.ttf").string() + ": no such font file"), std::string::npos) << e.what();
    }
    ::setenv("UGVR_FONT", (dir / "gone.ttf").c_str(), 1);
    try {
        findFont("");
        FAIL() << "no error for a missing $UGVR_FONT";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("UGVR_FONT=" + (dir / "gone.ttf").string()), std::string::npos) << e.what();
    }
    ::unsetenv("UGVR_FONT");
    std::ofstream(dir / "notes.ttf") << "not a font at all\n";
    try {
        TextRenderer text((dir / "notes.ttf").string());
        FAIL() << "no error for a file that is no font";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("not a font FreeType can read"), std::string::npos) << e.what();
    }
}

TEST(Text, InkLandsInsideTheMeasuredBoxAndTheColourIsTheOneAsked) {
    TextRenderer text(findFont(""));
    Image8 img = blank(200, 60);
    const std::string s = "Cp -0.25 Äg";
    const TextExtent e = text.measure(s, 20);
    text.draw(img, s, 20, 10, 40, {1, 1, 1});
    const draw::Rect ink = inked(img);
    ASSERT_FALSE(ink.empty());
    EXPECT_EQ(ink.x0, e.ink.x0 + 10);
    EXPECT_EQ(ink.x1, e.ink.x1 + 10);
    EXPECT_EQ(ink.y0, e.ink.y0 + 40);
    EXPECT_EQ(ink.y1, e.ink.y1 + 40);
    EXPECT_GE(-e.ink.y0, 14);  // 'Ä' and 'C' reach well above the baseline at 20 px
    EXPECT_GE(e.ink.y1, 3);    // 'g' below it
    // Antialiased: partly covered pixels as well as fully covered ones.
    int full = 0, partial = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const unsigned char v = img.pixel(x, y)[0];
            full += v == 255;
            partial += v > 0 && v < 255;
            EXPECT_EQ(v, img.pixel(x, y)[1]);  // white text: grey levels only
        }
    EXPECT_GT(full, 20);
    EXPECT_GT(partial, 20);
}

TEST(Text, LabelsScaleWithTheImage) {
    TextRenderer text(findFont(""));
    const LegendStyle small = legendStyle(400, 400), big = legendStyle(3840, 2160);
    const int h400 = text.measure("0", small.labelPx).ink.height(), h4k = text.measure("0", big.labelPx).ink.height();
    EXPECT_GE(h400, 8) << "digits at 400 x 400 must stay legible";
    const double ratio = static_cast<double>(h4k) / h400;
    EXPECT_GT(ratio, 4.3) << h400 << " vs " << h4k;  // the images' shorter sides are 5.4 times apart
    EXPECT_LT(ratio, 6.5) << h400 << " vs " << h4k;
    // A tiny image still gets labels of the smallest legible size.
    EXPECT_GE(legendStyle(64, 64).labelPx, 11);
}

TEST(Text, Utf8IsDecodedAndMalformedBytesBecomeReplacementCharacters) {
    EXPECT_EQ(decodeUtf8("a\xC3\xA9\xE2\x88\x86\xF0\x9F\x98\x80"), std::u32string(U"a\u00E9\u2206\U0001F600"));
    EXPECT_EQ(decodeUtf8("\xC3"), std::u32string(U"\uFFFD"));            // cut short
    EXPECT_EQ(decodeUtf8("\xC0\xAF"), std::u32string(U"\uFFFD"));        // overlong
    EXPECT_EQ(decodeUtf8("\xED\xA0\x80"), std::u32string(U"\uFFFD"));    // a surrogate
    EXPECT_EQ(decodeUtf8("\xFFx"), std::u32string(U"\uFFFDx"));
    EXPECT_EQ(decodeUtf8("\xE2\x88x"), std::u32string(U"\uFFFDx"));      // cut short, then a character
}

} // namespace
} // namespace ugvr
