// See block_decompress.h.
#include "io/block_decompress.h"

#include <lz4.h>
#include <lzma.h>
#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <new>

#include "ugvr/error.h"

namespace ugvr::io {

namespace {

class ZStreamHolder {
public:
    ZStreamHolder() = default;
    ZStreamHolder(const ZStreamHolder&) = delete;
    ZStreamHolder& operator=(const ZStreamHolder&) = delete;
    ~ZStreamHolder() {
        if (init_) inflateEnd(&zs_);
    }
    z_stream& get() {
        if (!init_) {
            std::memset(&zs_, 0, sizeof zs_);
            if (inflateInit(&zs_) != Z_OK) throw std::bad_alloc();
            init_ = true;
        } else {
            inflateReset(&zs_);
        }
        return zs_;
    }

private:
    z_stream zs_{};
    bool init_ = false;
};

// zlib's streaming inflate of a block libdeflate refused, for the message: it tells where the stream ends early
// and what zlib found corrupt. Throws the error.
void diagnoseZlibBlock(ZStreamHolder& stream, const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen,
                       const std::string& file, std::uint64_t inByte, std::uint64_t blockIndex, const std::string& what) {
    z_stream& zs = stream.get();
    zs.next_in = const_cast<Bytef*>(in);
    zs.next_out = out;
    std::size_t inLeft = inLen, outLeft = outLen;
    int rc = Z_OK;
    // zlib counts in uInt (32 bits): feed huge blocks in pieces. Stop at the end of the stream, on an error, or
    // when no progress is possible (input used up: truncated; output full: the block inflates to too much).
    for (;;) {
        const auto ai = static_cast<uInt>(std::min<std::size_t>(inLeft, 1u << 30));
        const auto ao = static_cast<uInt>(std::min<std::size_t>(outLeft, 1u << 30));
        zs.avail_in = ai;
        zs.avail_out = ao;
        rc = inflate(&zs, Z_NO_FLUSH);
        inLeft -= ai - zs.avail_in;
        outLeft -= ao - zs.avail_out;
        const bool progress = ai != zs.avail_in || ao != zs.avail_out;
        if (rc != Z_OK || !progress) break;
    }
    const std::string block = "zlib block " + std::to_string(blockIndex) + " of " + what;
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) {
        throw errorAtByte(file, inByte, "corrupt zlib data in " + block + ": " + (zs.msg ? zs.msg : "invalid stream"));
    }
    if (rc != Z_STREAM_END) {
        if (outLeft == 0) {
            throw errorAtByte(file, inByte,
                              "corrupt zlib data in " + block + ": it inflates to more than the " + std::to_string(outLen) +
                                  " bytes its header declares");
        }
        throw errorAtByte(file, inByte,
                          "corrupt or truncated zlib data in " + block + ": the stream ends early (" +
                              std::to_string(outLen - outLeft) + " of " + std::to_string(outLen) + " bytes)");
    }
    if (outLeft != 0) {
        throw errorAtByte(file, inByte,
                          "corrupt zlib data in " + block + ": it inflates to " + std::to_string(outLen - outLeft) +
                              " bytes, its header declares " + std::to_string(outLen));
    }
}


// Inflates one vtkZLibDataCompressor block (a zlib stream), which must fill `out` exactly. libdeflate's
// whole-buffer decompressor (each block's sizes are known) inflates faster than zlib's streaming inflate, which
// only says what is wrong with a block libdeflate refused.
void inflateBlock(libdeflate_decompressor* d, const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen,
                  const std::string& file, std::uint64_t inByte, std::uint64_t blockIndex, const std::string& what) {
    std::size_t produced = 0;
    if (libdeflate_zlib_decompress(d, in, inLen, out, outLen, &produced) == LIBDEFLATE_SUCCESS && produced == outLen) return;
    ZStreamHolder stream;
    diagnoseZlibBlock(stream, in, inLen, out, outLen, file, inByte, blockIndex, what);
    throw errorAtByte(file, inByte, "corrupt zlib data in zlib block " + std::to_string(blockIndex) + " of " + what);
}

void lz4Block(const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen, const std::string& file,
              std::uint64_t inByte, const std::string& block) {
    // LZ4 counts in int; vtkLZ4DataCompressor's blocks are far smaller.
    if (inLen > INT_MAX || outLen > INT_MAX) {
        throw errorAtByte(file, inByte, "corrupt LZ4 data in " + block + ": a block of more than 2 GB");
    }
    const int n = LZ4_decompress_safe(reinterpret_cast<const char*>(in), reinterpret_cast<char*>(out),
                                      static_cast<int>(inLen), static_cast<int>(outLen));
    if (n < 0) {
        throw errorAtByte(file, inByte,
                          "corrupt LZ4 data in " + block + " (it does not decode to at most the " +
                              std::to_string(outLen) + " bytes its header declares)");
    }
    if (static_cast<std::size_t>(n) != outLen) {
        throw errorAtByte(file, inByte,
                          "corrupt LZ4 data in " + block + ": it decodes to " + std::to_string(n) +
                              " bytes, its header declares " + std::to_string(outLen));
    }
}

// vtkLZMADataCompressor writes each block as an .xz stream (lzma_easy_buffer_encode, CRC64 check).
void lzmaBlock(const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen, const std::string& file,
               std::uint64_t inByte, const std::string& block) {
    std::uint64_t memlimit = std::uint64_t{1} << 30;  // xz's best preset needs 65 MB to decode; more is hostile
    std::size_t inPos = 0, outPos = 0;
    const lzma_ret rc = lzma_stream_buffer_decode(&memlimit, 0, nullptr, in, &inPos, inLen, out, &outPos, outLen);
    if (rc == LZMA_MEM_ERROR) throw std::bad_alloc();
    if (rc == LZMA_OK && outPos == outLen) return;
    std::string why;
    switch (rc) {
    case LZMA_OK: why = "it decodes to " + std::to_string(outPos) + " bytes, its header declares " + std::to_string(outLen); break;
    case LZMA_FORMAT_ERROR: why = "not an .xz stream"; break;
    case LZMA_OPTIONS_ERROR: why = "unsupported .xz options"; break;
    case LZMA_DATA_ERROR: why = "the data are corrupt"; break;
    case LZMA_MEMLIMIT_ERROR: why = "it needs more than 1 GB of memory to decode"; break;
    case LZMA_BUF_ERROR:
        why = "it is truncated or decodes to more than the " + std::to_string(outLen) + " bytes its header declares";
        break;
    default: why = "error " + std::to_string(static_cast<int>(rc)); break;
    }
    throw errorAtByte(file, inByte, "corrupt LZMA data in " + block + ": " + why);
}

} // namespace

const char* compressorName(Compressor c) {
    switch (c) {
    case Compressor::None: return "none";
    case Compressor::ZLib: return "zlib";
    case Compressor::LZ4: return "LZ4";
    case Compressor::LZMA: return "LZMA";
    }
    return "none";
}

void BlockDecompressor::FreeInflater::operator()(::libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }

BlockDecompressor::BlockDecompressor(Compressor c) : compressor_(c) {
    if (c == Compressor::ZLib) {
        inflater_.reset(libdeflate_alloc_decompressor());
        if (!inflater_) throw std::bad_alloc();
    }
}

BlockDecompressor::~BlockDecompressor() = default;

void BlockDecompressor::decompress(const std::uint8_t* in, std::size_t inLen, std::uint8_t* out, std::size_t outLen,
                                   const std::string& file, std::uint64_t inByte, std::uint64_t blockIndex,
                                   const std::string& what) {
    const std::string block = std::string(compressorName(compressor_)) + " block " + std::to_string(blockIndex) + " of " + what;
    switch (compressor_) {
    case Compressor::ZLib: inflateBlock(inflater_.get(), in, inLen, out, outLen, file, inByte, blockIndex, what); return;
    case Compressor::LZ4: lz4Block(in, inLen, out, outLen, file, inByte, block); return;
    case Compressor::LZMA: lzmaBlock(in, inLen, out, outLen, file, inByte, block); return;
    case Compressor::None: break;
    }
    if (inLen != outLen) throw errorAtByte(file, inByte, "uncompressed " + block + " has the wrong size");
    std::memcpy(out, in, outLen);
}

} // namespace ugvr::io
