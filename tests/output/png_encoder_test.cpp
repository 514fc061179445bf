// The PNG encoder (src/output/png_encoder.cpp): what it writes decodes to the frame's bytes exactly (RGB and
// RGBA, odd sizes), the file and the in-memory encoding are the same bytes, and the settings it documents are
// the ones in the file: every row unfiltered, a zlib stream marked as "fast" (levels 2-5), an sRGB chunk.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "ugvr/error.h"
#include "ugvr/image.h"

namespace {

namespace fs = std::filesystem;

// A frame with structure: gradients, a flat area and noise-like bytes.
ugvr::Image8 testFrame(int w, int h, int channels) {
    ugvr::Image8 img(w, h, channels);
    std::uint32_t x = 12345;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < channels; ++c) {
                x = x * 1664525u + 1013904223u;
                const bool flat = i < w / 3;
                img.bytes[(static_cast<std::size_t>(j) * w + i) * channels + c] =
                    static_cast<unsigned char>(flat ? 40 : c == 0 ? i * 3 : c == 1 ? j * 5 : (x >> 24));
            }
    return img;
}

struct Chunk {
    std::string type;
    std::string data;
};

std::vector<Chunk> chunks(const std::vector<unsigned char>& png) {
    std::vector<Chunk> out;
    for (std::size_t pos = 8; pos + 12 <= png.size();) {
        const std::uint32_t n = (std::uint32_t(png[pos]) << 24) | (std::uint32_t(png[pos + 1]) << 16) |
                                (std::uint32_t(png[pos + 2]) << 8) | png[pos + 3];
        out.push_back({std::string(png.begin() + pos + 4, png.begin() + pos + 8),
                       std::string(png.begin() + pos + 8, png.begin() + pos + 8 + n)});
        pos += 12 + n;
    }
    return out;
}

TEST(PngEncoder, DecodesToTheFrameExactly) {
    const fs::path dir = fs::temp_directory_path() / ("ugvr-png-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const int channels : {3, 4}) {
        SCOPED_TRACE(channels);
        const ugvr::Image8 frame = testFrame(37, 23, channels);
        const std::string path = (dir / "f.png").string();
        ugvr::writePng(path, frame);
        const ugvr::Image8 back = ugvr::readPng(path);
        EXPECT_EQ(back.width, 37);
        EXPECT_EQ(back.height, 23);
        EXPECT_EQ(back.channels, channels);
        EXPECT_EQ(back.bytes, frame.bytes);
        std::ifstream in(path, std::ios::binary);
        const std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        EXPECT_EQ(file, ugvr::encodePng(frame));
    }
    fs::remove_all(dir);
}

TEST(PngEncoder, WritesTheDocumentedSettings) {
    const ugvr::Image8 frame = testFrame(64, 40, 3);
    const std::vector<unsigned char> png = ugvr::encodePng(frame);
    std::string idat;
    bool srgb = false;
    for (const Chunk& c : chunks(png)) {
        if (c.type == "IDAT") idat += c.data;
        srgb = srgb || c.type == "sRGB";
    }
    EXPECT_TRUE(srgb);
    ASSERT_GE(idat.size(), 2u);
    // The zlib header's FLEVEL (RFC 1950): 1 for levels 2-5 (3 here); 0 would be 0-1, 2 the default 6.
    EXPECT_EQ((static_cast<unsigned char>(idat[1]) >> 6) & 3, 1);
    const std::size_t stride = 64 * 3 + 1;
    std::vector<unsigned char> raw(stride * 40);
    uLongf size = raw.size();
    ASSERT_EQ(uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()), Z_OK);
    ASSERT_EQ(size, raw.size());
    for (int row = 0; row < 40; ++row) EXPECT_EQ(raw[row * stride], 0) << "row " << row << " is filtered";
}

TEST(PngEncoder, RefusesFramesOfOtherChannelCounts) {
    EXPECT_THROW(ugvr::encodePng(ugvr::Image8(4, 4, 2)), ugvr::InputError);
}

} // namespace
