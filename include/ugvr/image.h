#pragma once
// A rendered image: premultiplied colour and opacity per pixel, before the background is added; row 0 is
// the top row (docs/scene-format.md, camera and image).
#include <array>
#include <string>
#include <vector>

#include "ugvr/rgba.h"

namespace ugvr {

struct Image {
    int width = 0, height = 0;
    std::vector<Rgba> pixels;  // row-major, premultiplied, opacity = 1 - transmittance

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h) {}
    Rgba& at(int i, int j) { return pixels[static_cast<std::size_t>(j) * width + i]; }
    [[nodiscard]] const Rgba& at(int i, int j) const { return pixels[static_cast<std::size_t>(j) * width + i]; }
};

// Final colour of a pixel in 0..1: accumulated colour + transmittance x background.
std::array<double, 3> finalColor(const Rgba& p, const std::array<double, 3>& background);

// A finished frame in 8 bits per channel, row 0 on top: RGB, or RGBA with un-premultiplied colour. What
// annotations (legend, labels) draw on and the encoders write.
struct Image8 {
    int width = 0, height = 0, channels = 3;
    std::vector<unsigned char> bytes;  // row-major, `channels` bytes per pixel

    Image8() = default;
    Image8(int w, int h, int c) : width(w), height(h), channels(c), bytes(static_cast<std::size_t>(w) * h * c) {}
    unsigned char* pixel(int i, int j) { return bytes.data() + (static_cast<std::size_t>(j) * width + i) * channels; }
    [[nodiscard]] const unsigned char* pixel(int i, int j) const {
        return bytes.data() + (static_cast<std::size_t>(j) * width + i) * channels;
    }
};

// The 8-bit frame: RGB over the background (or RGBA with un-premultiplied colour when `alpha`), rounded to
// nearest.
Image8 toImage8(const Image& image, const std::array<double, 3>& background, bool alpha);

// Writes a PNG through libpng to a temporary file in the same folder, then renames it over `path`, so that a
// failed run never leaves a half-written file or destroys an existing one. Throws InputError on failure.
void writePng(const std::string& path, const Image8& image);
void writePng(const std::string& path, const Image& image, const std::array<double, 3>& background, bool alpha = false);
// The same PNG bytes in memory (for `-o -`, the standard output).
std::vector<unsigned char> encodePng(const Image8& image);
// Writes an RGB frame as a baseline JPEG through libjpeg-turbo (quality 1..100, 4:2:0 chroma below 90, 4:4:4
// from 90 on), atomically as writePng. An RGBA frame is refused (JPEG has no alpha). Throws InputError.
void writeJpeg(const std::string& path, const Image8& image, int quality);
// The same JPEG bytes in memory (for `ugvr serve`).
std::vector<unsigned char> encodeJpeg(const Image8& image, int quality);

// Removes the temporary files of the outputs (PNG, JPEG, video) being written now, so that a run stopped by a
// signal leaves nothing behind: async-signal-safe, for a SIGINT/SIGTERM handler (which then ends the process).
void removeUnfinishedOutputs() noexcept;

// Reads an 8-bit RGB or RGBA PNG (for tests and comparisons).
Image8 readPng(const std::string& path);

// Image comparison in 8-bit final colour: root-mean-square and largest difference (in 1/255 units) and PSNR.
struct ImageDifference {
    double rmse = 0;      // in units of 1/255
    double maxAbs = 0;    // in units of 1/255
    double psnr = 0;      // dB, infinite when equal
};
ImageDifference compareImages(const Image& a, const Image& b, const std::array<double, 3>& background);

} // namespace ugvr
