#pragma once
// Internal to ece_mcap: chunk compression. "zstd" is a zstd frame, "lz4" an LZ4 frame (the
// format the reference implementations write and read), "" the records as they are.
#include "common/core/result.hpp"
#include "common/mcap/mcap.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace ece::mcap::codec {

// Holds the compression contexts, reused from chunk to chunk.
class Compressor {
 public:
  explicit Compressor(Compression c);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  // Replaces `out` with the compressed `in` (a copy for kNone).
  Status compress(const Bytes& in, Bytes& out);

 private:
  Compression c_;
  struct Contexts;
  std::unique_ptr<Contexts> ctx_;
};

// Replaces `out` with the decompressed `in`, which must be exactly `uncompressed_size`
// bytes. Fails on an unknown compression name, on damaged data and on a size mismatch.
Status decompress(std::string_view compression, const std::uint8_t* in, std::uint64_t n,
                  std::uint64_t uncompressed_size, Bytes& out);

}  // namespace ece::mcap::codec
