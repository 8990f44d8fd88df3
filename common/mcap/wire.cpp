#include "wire.hpp"

#include "common/mcap/mcap.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <tuple>

namespace ece::mcap {

bool isUtf8(std::string_view s) {
  std::size_t i = 0;
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  while (i < s.size()) {
    const unsigned c = p[i];
    std::size_t extra = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (s.size() - i <= extra) return false;
    for (std::size_t k = 1; k <= extra; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    // Overlong forms, surrogates and values past U+10FFFF are not UTF-8.
    static constexpr std::uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

}  // namespace ece::mcap

namespace ece::mcap::wire {

std::string opName(std::uint8_t op) {
  const char* name = nullptr;
  switch (op) {
    case kHeader: name = "Header"; break;
    case kFooter: name = "Footer"; break;
    case kSchema: name = "Schema"; break;
    case kChannel: name = "Channel"; break;
    case kMessage: name = "Message"; break;
    case kChunk: name = "Chunk"; break;
    case kMessageIndex: name = "MessageIndex"; break;
    case kChunkIndex: name = "ChunkIndex"; break;
    case kAttachment: name = "Attachment"; break;
    case kAttachmentIndex: name = "AttachmentIndex"; break;
    case kStatistics: name = "Statistics"; break;
    case kMetadata: name = "Metadata"; break;
    case kMetadataIndex: name = "MetadataIndex"; break;
    case kSummaryOffset: name = "SummaryOffset"; break;
    case kDataEnd: name = "DataEnd"; break;
    default: break;
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", op);
  if (name) return std::string(name) + " (" + hex + ")";
  return std::string(op >= 0x80 ? "private record " : "unknown record ") + hex;
}

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  // zlib answers a null buffer with its initial value 0, which would reset a running CRC.
  if (size == 0) return crc;
  // crc32_z takes a size_t: no 4 GiB limit as with crc32().
  return std::uint32_t(::crc32_z(crc, data, size));
}

// ---- Encoder ----

void Encoder::str(std::string_view s) {
  u32(std::uint32_t(s.size()));
  raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

void Encoder::bytes32(const Bytes& b) {
  u32(std::uint32_t(b.size()));
  raw(b.data(), b.size());
}

void Encoder::stringMap(const std::map<std::string, std::string>& m) {
  std::uint64_t n = 0;
  for (const auto& [k, v] : m) n += 8 + k.size() + v.size();
  u32(std::uint32_t(n));
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
}

void Encoder::idMap(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(std::uint32_t(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

std::size_t Encoder::begin(Op op) {
  const std::size_t start = out_.size();
  u8(op);
  u64(0);
  return start;
}

void Encoder::end(std::size_t record_start) {
  const std::uint64_t len = out_.size() - record_start - kPrefixBytes;
  for (int i = 0; i < 8; ++i) out_[record_start + 1 + i] = std::uint8_t(len >> (8 * i));
}

// ---- Decoder ----

const std::uint8_t* Decoder::take(std::uint64_t n, const char* field) {
  if (failed()) return nullptr;
  if (n > n_ - pos_) {
    error_ = std::string("field ") + field + ": needs " + std::to_string(n) + " bytes, the record has " +
             std::to_string(n_ - pos_) + " left";
    return nullptr;
  }
  const std::uint8_t* p = p_ + pos_;
  pos_ += n;
  return p;
}

std::uint8_t Decoder::u8(const char* field) {
  const auto* p = take(1, field);
  return p ? p[0] : 0;
}
std::uint16_t Decoder::u16(const char* field) {
  const auto* p = take(2, field);
  return p ? std::uint16_t(p[0] | p[1] << 8) : 0;
}
std::uint32_t Decoder::u32(const char* field) {
  const auto* p = take(4, field);
  return p ? le32(p) : 0;
}
std::uint64_t Decoder::u64(const char* field) {
  const auto* p = take(8, field);
  return p ? le64(p) : 0;
}

std::string Decoder::str(const char* field) {
  const std::uint32_t n = u32(field);
  const auto* p = take(n, field);
  return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}

Bytes Decoder::bytes32(const char* field) {
  const std::uint32_t n = u32(field);
  const auto* p = take(n, field);
  return p ? Bytes(p, p + n) : Bytes();
}

std::pair<const std::uint8_t*, std::uint64_t> Decoder::bytes64View(const char* field) {
  const std::uint64_t n = u64(field);
  const auto* p = take(n, field);
  return p ? std::make_pair(p, n) : std::make_pair(p, std::uint64_t(0));
}

std::map<std::string, std::string> Decoder::stringMap(const char* field) {
  std::map<std::string, std::string> m;
  const std::uint32_t n = u32(field);
  const auto* p = take(n, field);
  if (!p) return m;
  Decoder entries(p, n);
  while (entries.left() > 0 && !entries.failed()) {
    std::string k = entries.str(field);
    std::string v = entries.str(field);
    if (!entries.failed()) m.emplace(std::move(k), std::move(v));
  }
  if (entries.failed()) error_ = entries.error();
  return m;
}

std::map<std::uint16_t, std::uint64_t> Decoder::idMap(const char* field) {
  std::map<std::uint16_t, std::uint64_t> m;
  const std::uint32_t n = u32(field);
  if (failed()) return m;
  if (n % 10 != 0) {
    error_ = std::string("field ") + field + ": byte length " + std::to_string(n) +
             " is not a multiple of 10 (uint16 key + uint64 value)";
    return m;
  }
  const auto* p = take(n, field);
  if (!p) return m;
  for (std::uint32_t i = 0; i < n; i += 10) m[std::uint16_t(p[i] | p[i + 1] << 8)] = le64(p + i + 2);
  return m;
}

Bytes Decoder::rest() {
  const std::uint64_t n = left();
  const auto* p = take(n, "data");
  return p ? Bytes(p, p + n) : Bytes();
}

// ---- records ----

void encodeHeader(Bytes& out, const Header& h) {
  Encoder e(out);
  const auto r = e.begin(kHeader);
  e.str(h.profile);
  e.str(h.library);
  e.end(r);
}

void encodeFooter(Bytes& out, const Footer& f) {
  Encoder e(out);
  const auto r = e.begin(kFooter);
  e.u64(f.summary_start);
  e.u64(f.summary_offset_start);
  e.u32(f.summary_crc);
  e.end(r);
}

void encodeSchema(Bytes& out, const Schema& s) {
  Encoder e(out);
  const auto r = e.begin(kSchema);
  e.u16(s.id);
  e.str(s.name);
  e.str(s.encoding);
  e.bytes32(s.data);
  e.end(r);
}

void encodeChannel(Bytes& out, const Channel& c) {
  Encoder e(out);
  const auto r = e.begin(kChannel);
  e.u16(c.id);
  e.u16(c.schema_id);
  e.str(c.topic);
  e.str(c.message_encoding);
  e.stringMap(c.metadata);
  e.end(r);
}

void encodeMessage(Bytes& out, const Message& m) {
  Encoder e(out);
  const auto r = e.begin(kMessage);
  e.u16(m.channel_id);
  e.u32(m.sequence);
  e.u64(m.log_time);
  e.u64(m.publish_time);
  e.raw(m.data.data(), m.data.size());
  e.end(r);
}

void encodeChunkHead(Bytes& out, const ChunkHead& c) {
  Encoder e(out);
  e.u8(kChunk);
  e.u64(8 + 8 + 8 + 4 + 4 + c.compression.size() + 8 + c.records_size);
  e.u64(c.message_start_time);
  e.u64(c.message_end_time);
  e.u64(c.uncompressed_size);
  e.u32(c.uncompressed_crc);
  e.str(c.compression);
  e.u64(c.records_size);
}

void encodeMessageIndex(Bytes& out, const MessageIndex& m) {
  Encoder e(out);
  const auto r = e.begin(kMessageIndex);
  e.u16(m.channel_id);
  e.u32(std::uint32_t(m.entries.size() * 16));
  for (const auto& [t, off] : m.entries) {
    e.u64(t);
    e.u64(off);
  }
  e.end(r);
}

void encodeChunkIndex(Bytes& out, const ChunkIndex& c) {
  Encoder e(out);
  const auto r = e.begin(kChunkIndex);
  e.u64(c.message_start_time);
  e.u64(c.message_end_time);
  e.u64(c.chunk_start_offset);
  e.u64(c.chunk_length);
  e.idMap(c.message_index_offsets);
  e.u64(c.message_index_length);
  e.str(c.compression);
  e.u64(c.compressed_size);
  e.u64(c.uncompressed_size);
  e.end(r);
}

void encodeAttachment(Bytes& out, const Attachment& a) {
  Encoder e(out);
  const auto r = e.begin(kAttachment);
  e.u64(a.log_time);
  e.u64(a.create_time);
  e.str(a.name);
  e.str(a.media_type);
  e.u64(a.data.size());
  e.raw(a.data.data(), a.data.size());
  // The CRC covers the fields before it: the body so far.
  const std::uint32_t crc = crc32(0, out.data() + r + kPrefixBytes, out.size() - r - kPrefixBytes);
  e.u32(crc);
  e.end(r);
}

void encodeAttachmentIndex(Bytes& out, const AttachmentIndex& a) {
  Encoder e(out);
  const auto r = e.begin(kAttachmentIndex);
  e.u64(a.offset);
  e.u64(a.length);
  e.u64(a.log_time);
  e.u64(a.create_time);
  e.u64(a.data_size);
  e.str(a.name);
  e.str(a.media_type);
  e.end(r);
}

void encodeStatistics(Bytes& out, const Statistics& s) {
  Encoder e(out);
  const auto r = e.begin(kStatistics);
  e.u64(s.message_count);
  e.u16(s.schema_count);
  e.u32(s.channel_count);
  e.u32(s.attachment_count);
  e.u32(s.metadata_count);
  e.u32(s.chunk_count);
  e.u64(s.message_start_time);
  e.u64(s.message_end_time);
  e.idMap(s.channel_message_counts);
  e.end(r);
}

void encodeMetadata(Bytes& out, const Metadata& m) {
  Encoder e(out);
  const auto r = e.begin(kMetadata);
  e.str(m.name);
  e.stringMap(m.metadata);
  e.end(r);
}

void encodeMetadataIndex(Bytes& out, const MetadataIndex& m) {
  Encoder e(out);
  const auto r = e.begin(kMetadataIndex);
  e.u64(m.offset);
  e.u64(m.length);
  e.str(m.name);
  e.end(r);
}

void encodeSummaryOffset(Bytes& out, const SummaryOffset& s) {
  Encoder e(out);
  const auto r = e.begin(kSummaryOffset);
  e.u8(s.group_opcode);
  e.u64(s.group_start);
  e.u64(s.group_length);
  e.end(r);
}

void encodeDataEnd(Bytes& out, std::uint32_t data_section_crc) {
  Encoder e(out);
  const auto r = e.begin(kDataEnd);
  e.u32(data_section_crc);
  e.end(r);
}

namespace {

template <class T>
Result<T> done(const Decoder& d, T v) {
  if (d.failed()) return Result<T>::fail(d.error());
  return Result<T>::ok(std::move(v));
}

}  // namespace

Result<Header> decodeHeader(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Header h;
  h.profile = d.str("profile");
  h.library = d.str("library");
  return done(d, std::move(h));
}

Result<Footer> decodeFooter(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Footer f;
  f.summary_start = d.u64("summary_start");
  f.summary_offset_start = d.u64("summary_offset_start");
  f.summary_crc = d.u32("summary_crc");
  return done(d, f);
}

Result<Schema> decodeSchema(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Schema s;
  s.id = d.u16("id");
  s.name = d.str("name");
  s.encoding = d.str("encoding");
  s.data = d.bytes32("data");
  return done(d, std::move(s));
}

Result<Channel> decodeChannel(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Channel c;
  c.id = d.u16("id");
  c.schema_id = d.u16("schema_id");
  c.topic = d.str("topic");
  c.message_encoding = d.str("message_encoding");
  c.metadata = d.stringMap("metadata");
  return done(d, std::move(c));
}

Result<Message> decodeMessage(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Message m;
  m.channel_id = d.u16("channel_id");
  m.sequence = d.u32("sequence");
  m.log_time = d.u64("log_time");
  m.publish_time = d.u64("publish_time");
  m.data = d.rest();
  return done(d, std::move(m));
}

Result<ChunkHead> decodeChunkHead(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  ChunkHead c;
  c.message_start_time = d.u64("message_start_time");
  c.message_end_time = d.u64("message_end_time");
  c.uncompressed_size = d.u64("uncompressed_size");
  c.uncompressed_crc = d.u32("uncompressed_crc");
  c.compression = d.str("compression");
  std::tie(c.records, c.records_size) = d.bytes64View("records");
  return done(d, std::move(c));
}

Result<MessageIndex> decodeMessageIndex(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  MessageIndex m;
  m.channel_id = d.u16("channel_id");
  const std::uint32_t len = d.u32("records");
  if (!d.failed() && len % 16 != 0) {
    return Result<MessageIndex>::fail("field records: byte length " + std::to_string(len) +
                                      " is not a multiple of 16 (timestamp + offset)");
  }
  for (std::uint32_t i = 0; i < len / 16 && !d.failed(); ++i) {
    const std::uint64_t t = d.u64("records");
    const std::uint64_t off = d.u64("records");
    m.entries.emplace_back(t, off);
  }
  return done(d, std::move(m));
}

Result<ChunkIndex> decodeChunkIndex(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  ChunkIndex c;
  c.message_start_time = d.u64("message_start_time");
  c.message_end_time = d.u64("message_end_time");
  c.chunk_start_offset = d.u64("chunk_start_offset");
  c.chunk_length = d.u64("chunk_length");
  c.message_index_offsets = d.idMap("message_index_offsets");
  c.message_index_length = d.u64("message_index_length");
  c.compression = d.str("compression");
  c.compressed_size = d.u64("compressed_size");
  c.uncompressed_size = d.u64("uncompressed_size");
  return done(d, std::move(c));
}

Result<Attachment> decodeAttachment(const std::uint8_t* body, std::uint64_t n, bool& crc_ok) {
  Decoder d(body, n);
  Attachment a;
  a.log_time = d.u64("log_time");
  a.create_time = d.u64("create_time");
  a.name = d.str("name");
  a.media_type = d.str("media_type");
  const auto [data, size] = d.bytes64View("data");
  if (data) a.data.assign(data, data + size);
  const std::uint64_t covered = n - d.left();
  const std::uint32_t crc = d.u32("crc");
  crc_ok = d.failed() || crc == 0 || crc == crc32(0, body, covered);
  return done(d, std::move(a));
}

Result<AttachmentIndex> decodeAttachmentIndex(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  AttachmentIndex a;
  a.offset = d.u64("offset");
  a.length = d.u64("length");
  a.log_time = d.u64("log_time");
  a.create_time = d.u64("create_time");
  a.data_size = d.u64("data_size");
  a.name = d.str("name");
  a.media_type = d.str("media_type");
  return done(d, std::move(a));
}

Result<Statistics> decodeStatistics(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Statistics s;
  s.message_count = d.u64("message_count");
  s.schema_count = d.u16("schema_count");
  s.channel_count = d.u32("channel_count");
  s.attachment_count = d.u32("attachment_count");
  s.metadata_count = d.u32("metadata_count");
  s.chunk_count = d.u32("chunk_count");
  s.message_start_time = d.u64("message_start_time");
  s.message_end_time = d.u64("message_end_time");
  s.channel_message_counts = d.idMap("channel_message_counts");
  return done(d, std::move(s));
}

Result<Metadata> decodeMetadata(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  Metadata m;
  m.name = d.str("name");
  m.metadata = d.stringMap("metadata");
  return done(d, std::move(m));
}

Result<MetadataIndex> decodeMetadataIndex(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  MetadataIndex m;
  m.offset = d.u64("offset");
  m.length = d.u64("length");
  m.name = d.str("name");
  return done(d, std::move(m));
}

Result<SummaryOffset> decodeSummaryOffset(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  SummaryOffset s;
  s.group_opcode = d.u8("group_opcode");
  s.group_start = d.u64("group_start");
  s.group_length = d.u64("group_length");
  return done(d, s);
}

Result<std::uint32_t> decodeDataEnd(const std::uint8_t* body, std::uint64_t n) {
  Decoder d(body, n);
  const std::uint32_t crc = d.u32("data_section_crc");
  return done(d, crc);
}

}  // namespace ece::mcap::wire
