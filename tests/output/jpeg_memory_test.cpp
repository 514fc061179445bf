// encodeJpeg (the JPEG in memory, for `ugvr serve`) against writeJpeg (the file `ugvr render -o x.jpg` writes).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "ugvr/error.h"
#include "ugvr/image.h"

namespace {

ugvr::Image8 gradient(int w, int h, int channels) {
    ugvr::Image8 image(w, h, channels);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < channels; ++c) image.pixel(i, j)[c] = static_cast<unsigned char>((i * 7 + j * 13 + c * 50) & 255);
    return image;
}

TEST(EncodeJpeg, SameBytesAsTheFileWriteJpegWrites) {
    const ugvr::Image8 image = gradient(37, 21, 3);
    const std::filesystem::path path = std::filesystem::temp_directory_path() / ("ugvr-jpeg-memory-" + std::to_string(::getpid()) + ".jpg");
    for (int quality : {50, 95}) {
        ugvr::writeJpeg(path.string(), image, quality);
        std::ifstream in(path, std::ios::binary);
        const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::vector<unsigned char> memory = ugvr::encodeJpeg(image, quality);
        ASSERT_GT(memory.size(), 100u);
        EXPECT_EQ(std::string(memory.begin(), memory.end()), file) << "quality " << quality;
    }
    std::filesystem::remove(path);
}

TEST(EncodeJpeg, RefusesAlphaAndBadQuality) {
    EXPECT_THROW(ugvr::encodeJpeg(gradient(4, 4, 4), 90), ugvr::InputError);
    EXPECT_THROW(ugvr::encodeJpeg(gradient(4, 4, 3), 0), ugvr::InputError);
}

} // namespace
