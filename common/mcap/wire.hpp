#pragma once
// Internal to ece_mcap: the byte layout of MCAP records (spec "Records" and "Serialization"):
// <u8 opcode><u64 length><body>, little-endian integers, u32-length-prefixed strings, maps and
// arrays. Encoders append to a Bytes buffer; decoders read one record body with bounds checks.
#include "common/core/result.hpp"
#include "common/mcap/mcap.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ece::mcap::wire {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::uint64_t kMagicBytes = 8;

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline constexpr std::uint64_t kPrefixBytes = 9;              // opcode + u64 length
inline constexpr std::uint64_t kFooterBodyBytes = 8 + 8 + 4;  // Footer is never extended
inline constexpr std::uint64_t kFooterBytes = kPrefixBytes + kFooterBodyBytes;
inline constexpr std::uint64_t kDataEndBytes = kPrefixBytes + 4;    // DataEnd is never extended
inline constexpr std::uint64_t kMessageFixedBytes = 2 + 4 + 8 + 8;  // before the data

// "Chunk (0x06)"; private and unknown opcodes are named by number.
std::string opName(std::uint8_t op);

// zlib's CRC-32 (the spec's CRC32), continued from `crc` (0 to start).
std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size);

inline std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// Appends little-endian fields to a buffer.
class Encoder {
 public:
  explicit Encoder(Bytes& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(const std::uint8_t* p, std::size_t n) { out_.insert(out_.end(), p, p + n); }
  void str(std::string_view s);  // u32 length + bytes
  void bytes32(const Bytes& b);  // u32 length + bytes
  void stringMap(const std::map<std::string, std::string>& m);
  void idMap(const std::map<std::uint16_t, std::uint64_t>& m);
  // Starts a record (opcode + a length to be patched by end()); returns where it starts.
  std::size_t begin(Op op);
  void end(std::size_t record_start);

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(std::uint8_t(v >> (8 * i)));
  }
  Bytes& out_;
};

// Reads fields of one record body. The first read past the end fails the decoder (sticky):
// later reads return zeros, and error() names the field that did not fit.
class Decoder {
 public:
  Decoder(const std::uint8_t* p, std::uint64_t n) : p_(p), n_(n) {}
  std::uint8_t u8(const char* field);
  std::uint16_t u16(const char* field);
  std::uint32_t u32(const char* field);
  std::uint64_t u64(const char* field);
  std::string str(const char* field);
  Bytes bytes32(const char* field);
  // A u64-length-prefixed byte run, not copied: the pointer into the body and its size.
  std::pair<const std::uint8_t*, std::uint64_t> bytes64View(const char* field);
  std::map<std::string, std::string> stringMap(const char* field);
  std::map<std::uint16_t, std::uint64_t> idMap(const char* field);
  // The rest of the body (Message data).
  Bytes rest();

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  std::uint64_t left() const { return n_ - pos_; }

 private:
  const std::uint8_t* take(std::uint64_t n, const char* field);
  const std::uint8_t* p_;
  std::uint64_t n_;
  std::uint64_t pos_ = 0;
  std::string error_;
};

// Records that only the library sees.
struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

struct ChunkHead {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  const std::uint8_t* records = nullptr;  // into the decoded body
  std::uint64_t records_size = 0;
};

struct MessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;  // log_time, offset in the chunk's records
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

// Encoders: each appends one whole record (opcode, length, body).
void encodeHeader(Bytes& out, const Header& h);
void encodeFooter(Bytes& out, const Footer& f);
void encodeSchema(Bytes& out, const Schema& s);
void encodeChannel(Bytes& out, const Channel& c);
void encodeMessage(Bytes& out, const Message& m);
// The Chunk record up to and including the records length; the `records` bytes follow it.
void encodeChunkHead(Bytes& out, const ChunkHead& c);
void encodeMessageIndex(Bytes& out, const MessageIndex& m);
void encodeChunkIndex(Bytes& out, const ChunkIndex& c);
void encodeAttachment(Bytes& out, const Attachment& a);  // computes the record's CRC
void encodeAttachmentIndex(Bytes& out, const AttachmentIndex& a);
void encodeStatistics(Bytes& out, const Statistics& s);
void encodeMetadata(Bytes& out, const Metadata& m);
void encodeMetadataIndex(Bytes& out, const MetadataIndex& m);
void encodeSummaryOffset(Bytes& out, const SummaryOffset& s);
void encodeDataEnd(Bytes& out, std::uint32_t data_section_crc);

// Decoders of one record body (without opcode and length). Errors name the field.
Result<Header> decodeHeader(const std::uint8_t* body, std::uint64_t n);
Result<Footer> decodeFooter(const std::uint8_t* body, std::uint64_t n);
Result<Schema> decodeSchema(const std::uint8_t* body, std::uint64_t n);
Result<Channel> decodeChannel(const std::uint8_t* body, std::uint64_t n);
Result<Message> decodeMessage(const std::uint8_t* body, std::uint64_t n);
Result<ChunkHead> decodeChunkHead(const std::uint8_t* body, std::uint64_t n);  // records point into body
Result<MessageIndex> decodeMessageIndex(const std::uint8_t* body, std::uint64_t n);
Result<ChunkIndex> decodeChunkIndex(const std::uint8_t* body, std::uint64_t n);
// `crc_ok` is false when the record carries a CRC that does not match its fields.
Result<Attachment> decodeAttachment(const std::uint8_t* body, std::uint64_t n, bool& crc_ok);
Result<AttachmentIndex> decodeAttachmentIndex(const std::uint8_t* body, std::uint64_t n);
Result<Statistics> decodeStatistics(const std::uint8_t* body, std::uint64_t n);
Result<Metadata> decodeMetadata(const std::uint8_t* body, std::uint64_t n);
Result<MetadataIndex> decodeMetadataIndex(const std::uint8_t* body, std::uint64_t n);
Result<SummaryOffset> decodeSummaryOffset(const std::uint8_t* body, std::uint64_t n);
Result<std::uint32_t> decodeDataEnd(const std::uint8_t* body, std::uint64_t n);

}  // namespace ece::mcap::wire
