#include "codec.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

namespace ece::mcap::codec {

namespace {

constexpr int kZstdLevel = 3;  // zstd's default: most of the ratio at a fraction of the time of higher levels

struct DctxFree {
  void operator()(LZ4F_dctx* d) const { LZ4F_freeDecompressionContext(d); }
};

}  // namespace

struct Compressor::Contexts {
  ZSTD_CCtx* zstd = nullptr;
  ~Contexts() { ZSTD_freeCCtx(zstd); }
};

Compressor::Compressor(Compression c) : c_(c), ctx_(std::make_unique<Contexts>()) {}
Compressor::~Compressor() = default;

Status Compressor::compress(const Bytes& in, Bytes& out) {
  switch (c_) {
    case Compression::kNone: out = in; return Status::ok();
    case Compression::kZstd: {
      if (!ctx_->zstd) ctx_->zstd = ZSTD_createCCtx();
      if (!ctx_->zstd) return Status::fail("zstd: cannot create a compression context (out of memory)");
      out.resize(ZSTD_compressBound(in.size()));
      const std::size_t n = ZSTD_compressCCtx(ctx_->zstd, out.data(), out.size(), in.data(), in.size(), kZstdLevel);
      if (ZSTD_isError(n)) return Status::fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return Status::ok();
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      prefs.frameInfo.contentSize = in.size();  // lets readers size their buffer from the frame
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) return Status::fail(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return Status::ok();
    }
  }
  return Status::fail("unknown compression");
}

Status decompress(std::string_view compression, const std::uint8_t* in, std::uint64_t n,
                  std::uint64_t uncompressed_size, Bytes& out) {
  out.resize(uncompressed_size);
  if (compression.empty()) {
    if (n != uncompressed_size) {
      return Status::fail("uncompressed chunk holds " + std::to_string(n) + " bytes of records but says " +
                          std::to_string(uncompressed_size));
    }
    if (n > 0) std::memcpy(out.data(), in, n);
    return Status::ok();
  }
  if (compression == "zstd") {
    const std::size_t got = ZSTD_decompress(out.data(), out.size(), in, n);
    if (ZSTD_isError(got)) return Status::fail(std::string("zstd decompression failed: ") + ZSTD_getErrorName(got));
    if (got != uncompressed_size) {
      return Status::fail("zstd data decompresses to " + std::to_string(got) + " bytes, the chunk says " +
                          std::to_string(uncompressed_size));
    }
    return Status::ok();
  }
  if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
      return Status::fail("lz4: cannot create a decompression context (out of memory)");
    }
    std::unique_ptr<LZ4F_dctx, DctxFree> dctx(raw);
    std::size_t in_pos = 0, out_pos = 0;
    while (true) {
      std::size_t src = n - in_pos, dst = out.size() - out_pos;
      const std::size_t hint = LZ4F_decompress(dctx.get(), out.data() + out_pos, &dst, in + in_pos, &src, nullptr);
      if (LZ4F_isError(hint)) return Status::fail(std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint));
      in_pos += src;
      out_pos += dst;
      if (hint == 0) {
        // End of a frame; further frames may follow (concatenated frames are one stream).
        if (in_pos == n) break;
        continue;
      }
      if (src == 0 && dst == 0) {
        // No progress: input ended inside a frame, or the output is full but the frame is not.
        return Status::fail(in_pos == n ? "lz4 data ends inside a frame"
                                        : "lz4 data decompresses to more than the chunk's " +
                                              std::to_string(uncompressed_size) + " bytes");
      }
    }
    if (out_pos != uncompressed_size) {
      return Status::fail("lz4 data decompresses to " + std::to_string(out_pos) + " bytes, the chunk says " +
                          std::to_string(uncompressed_size));
    }
    return Status::ok();
  }
  return Status::fail("unsupported compression '" + std::string(compression) + "' (known: '', zstd, lz4)");
}

}  // namespace ece::mcap::codec
