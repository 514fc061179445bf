#pragma once
// Which merger owns which pixel: the image is cut into square tiles (a power of two on a side) dealt out to
// the mergers in turn, so that every merger gets a share of every part of the image (load balance). A
// segment carries its merger-local pixel index: tile slot, then row and column inside the tile.
#include <cstdint>
#include <vector>

namespace ugvr {

class TileMap {
public:
    TileMap() = default;
    TileMap(int width, int height, int tileSize, int mergers) : width_(width), height_(height) {
        shift_ = 0;
        while ((1 << shift_) < tileSize) ++shift_;
        mask_ = (1 << shift_) - 1;
        tilesX_ = (width + mask_) >> shift_;
        tilesY_ = (height + mask_) >> shift_;
        owner_.resize(static_cast<std::size_t>(tilesX_) * tilesY_);
        slot_.resize(owner_.size());
        tiles_.assign(mergers, {});
        for (std::size_t t = 0; t < owner_.size(); ++t) {
            const int m = static_cast<int>(t % mergers);
            owner_[t] = static_cast<std::uint16_t>(m);
            slot_[t] = static_cast<std::uint32_t>(tiles_[m].size());
            tiles_[m].push_back(static_cast<std::uint32_t>(t));
        }
    }

    [[nodiscard]] int owner(int row, int col) const { return owner_[tileOf(row, col)]; }
    [[nodiscard]] std::uint32_t local(int row, int col) const {
        return (slot_[tileOf(row, col)] << (2 * shift_)) | (static_cast<std::uint32_t>(row & mask_) << shift_) |
               static_cast<std::uint32_t>(col & mask_);
    }
    [[nodiscard]] std::size_t localPixels(int merger) const { return tiles_[merger].size() << (2 * shift_); }
    [[nodiscard]] const std::vector<std::uint32_t>& tilesOf(int merger) const { return tiles_[merger]; }

    // Calls f(row, col, localIndex) for every image pixel the merger owns.
    template <class F>
    void forEachPixel(int merger, F&& f) const {
        const std::vector<std::uint32_t>& tiles = tiles_[merger];
        for (std::size_t slot = 0; slot < tiles.size(); ++slot) {
            const int tx = static_cast<int>(tiles[slot] % tilesX_), ty = static_cast<int>(tiles[slot] / tilesX_);
            const int size = 1 << shift_;
            for (int dy = 0; dy < size; ++dy) {
                const int row = (ty << shift_) + dy;
                if (row >= height_) break;
                for (int dx = 0; dx < size; ++dx) {
                    const int col = (tx << shift_) + dx;
                    if (col >= width_) break;
                    f(row, col, static_cast<std::uint32_t>((slot << (2 * shift_)) | (dy << shift_) | dx));
                }
            }
        }
    }

private:
    [[nodiscard]] std::size_t tileOf(int row, int col) const {
        return static_cast<std::size_t>(row >> shift_) * tilesX_ + (col >> shift_);
    }
    int width_ = 0, height_ = 0, shift_ = 4, mask_ = 15, tilesX_ = 0, tilesY_ = 0;
    std::vector<std::uint16_t> owner_;
    std::vector<std::uint32_t> slot_;
    std::vector<std::vector<std::uint32_t>> tiles_;
};

} // namespace ugvr
