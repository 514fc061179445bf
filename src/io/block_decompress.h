#pragma once
// The compressors of VTK's XML writers (vtkZLibDataCompressor, vtkLZ4DataCompressor, vtkLZMADataCompressor): one
// compressed block into a buffer of exactly the size its header declares, never more (a block that would
// decompress to more, or less, is an error naming the file and the block).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

struct libdeflate_decompressor;  // libdeflate.h

namespace ugvr::io {

enum class Compressor { None, ZLib, LZ4, LZMA };

[[nodiscard]] const char* compressorName(Compressor c);  // "zlib", "LZ4", "LZMA"

// The best ratio of uncompressed to compressed size a compressor can reach: a block header that claims more
// is corrupt. zlib's deflate: about 1032:1; LZ4: 255:1 (a length byte per 255 bytes of a match); LZMA: about
// 7000:1 on zeros at xz's best (measured), 16384 leaves room.
[[nodiscard]] constexpr std::uint64_t maxCompressionRatio(Compressor c) {
    switch (c) {
    case Compressor::None: return 1;
    case Compressor::ZLib: return 1032;
    case Compressor::LZ4: return 256;
    case Compressor::LZMA: return 16384;
    }
    return 1;
}

// One per thread: holds the decompressor's state between blocks (libdeflate's, for zlib blocks).
class BlockDecompressor {
public:
    explicit BlockDecompressor(Compressor c);
    BlockDecompressor(const BlockDecompressor&) = delete;
    BlockDecompressor& operator=(const BlockDecompressor&) = delete;
    ~BlockDecompressor();

    // Decompresses block `blockIndex` of `what` (at byte `inByte` of `file`, for messages) into out[0, outLen),
    // which it must fill exactly.
    void decompress(const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen,
                    const std::string& file, std::uint64_t inByte, std::uint64_t blockIndex, const std::string& what);

private:
    struct FreeInflater {
        void operator()(::libdeflate_decompressor* d) const;
    };
    Compressor compressor_;
    std::unique_ptr<::libdeflate_decompressor, FreeInflater> inflater_;
};

} // namespace ugvr::io
