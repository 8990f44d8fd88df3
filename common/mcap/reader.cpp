// The MCAP reader: summary first, a record-by-record scan of the data section when the
// summary is missing or unsound (see mcap.hpp).
#include "codec.hpp"
#include "wire.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>

namespace ece::mcap {

namespace {

constexpr std::uint64_t kMaxChunkBytes = std::uint64_t(1) << 30;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

std::string num(std::uint64_t v) { return std::to_string(v); }

// Calls f(opcode, body, body_size, offset) for each record of a chunk's records, in order.
template <class F>
Status forEachRecord(const Bytes& records, F&& f) {
  std::uint64_t off = 0;
  const std::uint64_t n = records.size();
  while (off < n) {
    if (n - off < wire::kPrefixBytes) {
      return Status::fail("record at chunk offset " + num(off) + ": " + num(n - off) +
                          " bytes left, too few for an opcode and a length");
    }
    const std::uint8_t op = records[off];
    const std::uint64_t len = wire::le64(records.data() + off + 1);
    if (len > n - off - wire::kPrefixBytes) {
      return Status::fail(wire::opName(op) + " at chunk offset " + num(off) + ": length " + num(len) +
                          " runs past the end of the chunk's records");
    }
    if (Status s = f(op, records.data() + off + wire::kPrefixBytes, len, off); !s) return s;
    off += wire::kPrefixBytes + len;
  }
  return Status::ok();
}

}  // namespace

struct Reader::Impl {
  std::string path;
  int fd = -1;
  std::uint64_t size = 0;

  Header header;
  std::uint64_t data_start = 0;  // just past the Header record
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> stats;
  std::vector<Metadata> metadata;
  std::vector<AttachmentIndex> attachments;
  std::vector<ChunkIndex> chunks;

  bool summary_used = false;
  bool truncated = false;
  std::uint64_t readable_end = 0;
  std::uint64_t data_end = 0;                // the DataEnd record, or where complete records end
  std::optional<std::uint32_t> data_crc;     // DataEnd's, when present and not 0
  std::optional<std::uint64_t> data_end_at;  // offset of the DataEnd record, when there is one
  std::vector<std::string> warnings;
  std::vector<std::string> skipped;
  std::vector<std::uint64_t> skipped_chunks;
  std::string scan_stop;  // why the scan stopped before a DataEnd record

  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  std::string at(std::uint64_t off) const { return path + ": offset " + num(off); }

  Status readAt(std::uint64_t off, std::uint64_t n, Bytes& out) const {
    out.resize(n);
    std::uint64_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd, out.data() + done, n - done, off_t(off + done));
      if (r < 0) {
        if (errno == EINTR) continue;
        return Status::fail(at(off + done) + ": read failed (" + std::strerror(errno) + ")");
      }
      if (r == 0) return Status::fail(at(off + done) + ": the file ended early (it shrank while being read?)");
      done += std::uint64_t(r);
    }
    return Status::ok();
  }

  // Decompresses a Chunk record body into `records` and checks its CRC. Errors are about
  // the chunk; the caller names its offset.
  static Status unpackChunk(const std::uint8_t* body, std::uint64_t n, Bytes& records, wire::ChunkHead* head_out) {
    auto head = wire::decodeChunkHead(body, n);
    if (!head) return Status::fail(head.error());
    if (head_out) *head_out = *head;
    if (head->uncompressed_size > kMaxChunkBytes) {
      return Status::fail("uncompressed_size " + num(head->uncompressed_size) + " exceeds the reader's limit of " +
                          num(kMaxChunkBytes) + " bytes");
    }
    Status s =
        codec::decompress(head->compression, head->records, head->records_size, head->uncompressed_size, records);
    if (!s) return s;
    if (head->uncompressed_crc != 0) {
      const std::uint32_t crc = wire::crc32(0, records.data(), records.size());
      if (crc != head->uncompressed_crc) {
        return Status::fail("CRC mismatch: the records have CRC " + hex32(crc) + ", the chunk says " +
                            hex32(head->uncompressed_crc));
      }
    }
    return Status::ok();
  }

  // Keeps the first definition of an id; a different second one is reported.
  void addSchema(Schema s, std::uint64_t off) {
    if (s.id == 0) return;  // spec: invalid, readers ignore it
    auto [it, added] = schemas.emplace(s.id, s);
    if (!added && (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data)) {
      warnings.push_back(at(off) + ": Schema " + num(s.id) +
                         " differs from an earlier Schema with that id (kept the first)");
    }
  }
  void addChannel(Channel c, std::uint64_t off) {
    auto [it, added] = channels.emplace(c.id, c);
    if (!added && (it->second.topic != c.topic || it->second.schema_id != c.schema_id ||
                   it->second.message_encoding != c.message_encoding || it->second.metadata != c.metadata)) {
      warnings.push_back(at(off) + ": Channel " + num(c.id) +
                         " differs from an earlier Channel with that id (kept the first)");
    }
  }

  // The Footer, when the file ends with a complete one and the closing magic.
  std::optional<wire::Footer> footer() const {
    if (size < data_start + wire::kFooterBytes + wire::kMagicBytes) return std::nullopt;
    Bytes tail;
    if (!readAt(size - wire::kFooterBytes - wire::kMagicBytes, wire::kFooterBytes + wire::kMagicBytes, tail)) {
      return std::nullopt;
    }
    if (std::memcmp(tail.data() + wire::kFooterBytes, wire::kMagic, wire::kMagicBytes) != 0) return std::nullopt;
    if (tail[0] != wire::kFooter || wire::le64(tail.data() + 1) != wire::kFooterBodyBytes) return std::nullopt;
    auto f = wire::decodeFooter(tail.data() + wire::kPrefixBytes, wire::kFooterBodyBytes);
    if (!f) return std::nullopt;
    return *f;
  }

  Status readSummary(const wire::Footer& f) {
    const std::uint64_t footer_at = size - wire::kFooterBytes - wire::kMagicBytes;
    const std::uint64_t ss = f.summary_start;
    if (ss < data_start + wire::kDataEndBytes || ss > footer_at) {
      return Status::fail("Footer summary_start " + num(ss) + " lies outside [" +
                          num(data_start + wire::kDataEndBytes) + ", " + num(footer_at) + "]");
    }
    const std::uint64_t so = f.summary_offset_start;
    if (so != 0 && (so < ss || so > footer_at)) {
      return Status::fail("Footer summary_offset_start " + num(so) + " lies outside [" + num(ss) + ", " +
                          num(footer_at) + "]");
    }
    // DataEnd, summary, summary offsets and the Footer's first fields, in one read.
    const std::uint64_t dataend_at = ss - wire::kDataEndBytes;
    Bytes buf;
    if (Status s = readAt(dataend_at, footer_at + wire::kPrefixBytes + 16 - dataend_at, buf); !s) return s;
    if (buf[0] != wire::kDataEnd || wire::le64(buf.data() + 1) != 4) {
      return Status::fail("no DataEnd record right before summary_start " + num(ss) + " (found " +
                          wire::opName(buf[0]) + ")");
    }
    const std::uint32_t dcrc = wire::le32(buf.data() + wire::kPrefixBytes);
    const std::uint8_t* summary = buf.data() + wire::kDataEndBytes;
    const std::uint64_t summary_size = footer_at - ss;
    if (f.summary_crc != 0) {
      const std::uint32_t crc = wire::crc32(0, summary, summary_size + wire::kPrefixBytes + 16);
      if (crc != f.summary_crc) {
        return Status::fail("summary CRC mismatch: computed " + hex32(crc) + ", the Footer says " +
                            hex32(f.summary_crc));
      }
    }
    std::vector<wire::MetadataIndex> metadata_indexes;
    const std::uint64_t records_end = (so != 0 ? so : footer_at) - ss;
    for (std::uint64_t off = 0; off < records_end;) {
      if (records_end - off < wire::kPrefixBytes)
        return Status::fail("summary ends inside a record prefix at offset " + num(ss + off));
      const std::uint8_t op = summary[off];
      const std::uint64_t len = wire::le64(summary + off + 1);
      if (len > records_end - off - wire::kPrefixBytes) {
        return Status::fail(wire::opName(op) + " at offset " + num(ss + off) + " runs past the summary section");
      }
      const std::uint8_t* body = summary + off + wire::kPrefixBytes;
      std::string error;
      auto fail = [&](const std::string& why) {
        error = wire::opName(op) + " at offset " + num(ss + off) + ": " + why;
      };
      switch (op) {
        case wire::kSchema: {
          auto r = wire::decodeSchema(body, len);
          if (!r)
            fail(r.error());
          else
            addSchema(std::move(*r), ss + off);
          break;
        }
        case wire::kChannel: {
          auto r = wire::decodeChannel(body, len);
          if (!r)
            fail(r.error());
          else
            addChannel(std::move(*r), ss + off);
          break;
        }
        case wire::kChunkIndex: {
          auto r = wire::decodeChunkIndex(body, len);
          if (!r)
            fail(r.error());
          else if (r->chunk_start_offset < data_start || r->chunk_length > dataend_at ||
                   r->chunk_start_offset > dataend_at - r->chunk_length) {
            fail("the chunk it points to (offset " + num(r->chunk_start_offset) + ", length " + num(r->chunk_length) +
                 ") lies outside the data section");
          } else {
            chunks.push_back(std::move(*r));
          }
          break;
        }
        case wire::kAttachmentIndex: {
          auto r = wire::decodeAttachmentIndex(body, len);
          if (!r)
            fail(r.error());
          else
            attachments.push_back(std::move(*r));
          break;
        }
        case wire::kMetadataIndex: {
          auto r = wire::decodeMetadataIndex(body, len);
          if (!r)
            fail(r.error());
          else
            metadata_indexes.push_back(std::move(*r));
          break;
        }
        case wire::kStatistics: {
          auto r = wire::decodeStatistics(body, len);
          if (!r)
            fail(r.error());
          else if (stats)
            fail("a second Statistics record (the spec allows one)");
          else
            stats = std::move(*r);
          break;
        }
        default: break;  // SummaryOffset, private and future records
      }
      if (!error.empty()) return Status::fail(error);
      off += wire::kPrefixBytes + len;
    }
    for (const auto& m : metadata_indexes) {
      if (m.offset < data_start || m.length < wire::kPrefixBytes || m.length > dataend_at ||
          m.offset > dataend_at - m.length) {
        return Status::fail("MetadataIndex '" + m.name + "' points outside the data section (offset " + num(m.offset) +
                            ")");
      }
      Bytes rec;
      if (Status s = readAt(m.offset, m.length, rec); !s) return s;
      if (rec[0] != wire::kMetadata || wire::le64(rec.data() + 1) != m.length - wire::kPrefixBytes) {
        return Status::fail("MetadataIndex '" + m.name + "' points at offset " + num(m.offset) +
                            ", which holds no Metadata record of its length");
      }
      auto r = wire::decodeMetadata(rec.data() + wire::kPrefixBytes, m.length - wire::kPrefixBytes);
      if (!r) return Status::fail("Metadata at offset " + num(m.offset) + ": " + r.error());
      metadata.push_back(std::move(*r));
    }
    data_end = dataend_at;
    data_end_at = dataend_at;
    if (dcrc != 0) data_crc = dcrc;
    return Status::ok();
  }

  // Record by record from the Header on; stops at DataEnd or at the first record that is
  // incomplete or invalid, and counts what it finds.
  void scan() {
    Statistics st;
    std::uint64_t off = data_start;
    // The chunk that the MessageIndex records being read follow (an index into `chunks`).
    constexpr std::size_t kNoChunk = SIZE_MAX;
    std::size_t chunk_before = kNoChunk;
    Bytes body, records;
    auto countMessage = [&](std::uint16_t channel_id, std::uint64_t log_time) {
      if (st.message_count == 0) st.message_start_time = st.message_end_time = log_time;
      st.message_start_time = std::min(st.message_start_time, log_time);
      st.message_end_time = std::max(st.message_end_time, log_time);
      ++st.message_count;
      ++st.channel_message_counts[channel_id];
    };
    std::string stop;  // why the scan ended before DataEnd
    while (true) {
      if (size - off < wire::kPrefixBytes) {
        stop = off == size ? "the file ends" : "the file ends inside a record prefix";
        break;
      }
      if (!readAt(off, wire::kPrefixBytes, body)) {
        stop = "unreadable";
        break;
      }
      const std::uint8_t op = body[0];
      const std::uint64_t len = wire::le64(body.data() + 1);
      if (op == 0) {
        stop = "opcode 0x00 is not a record (zeroed or damaged bytes)";
        break;
      }
      if (len > size - off - wire::kPrefixBytes) {
        stop = wire::opName(op) + " needs " + num(len) + " bytes, the file has " +
               num(size - off - wire::kPrefixBytes) + " after its prefix";
        break;
      }
      const std::uint64_t end = off + wire::kPrefixBytes + len;
      if (op == wire::kFooter) {
        warnings.push_back(at(off) + ": Footer without a DataEnd record before it");
        data_end = off;
        readable_end = off;
        break;
      }
      if (op == wire::kMessageIndex || op == wire::kSchema || op == wire::kChannel || op == wire::kMessage ||
          op == wire::kChunk || op == wire::kAttachment || op == wire::kMetadata || op == wire::kDataEnd) {
        if (Status s = readAt(off + wire::kPrefixBytes, len, body); !s) {
          stop = s.error();
          break;
        }
      }
      if (op != wire::kMessageIndex) chunk_before = kNoChunk;
      const std::string where = at(off) + ": " + wire::opName(op);
      switch (op) {
        case wire::kChunk: {
          wire::ChunkHead head;
          Status s = unpackChunk(body.data(), len, records, &head);
          if (s) {
            s = forEachRecord(records,
                              [&](std::uint8_t rop, const std::uint8_t* rb, std::uint64_t rn, std::uint64_t roff) {
                                const std::string rwhere = "record at chunk offset " + num(roff) + ": ";
                                if (rop == wire::kSchema) {
                                  auto r = wire::decodeSchema(rb, rn);
                                  if (!r) return Status::fail(rwhere + r.error());
                                  addSchema(std::move(*r), off);
                                } else if (rop == wire::kChannel) {
                                  auto r = wire::decodeChannel(rb, rn);
                                  if (!r) return Status::fail(rwhere + r.error());
                                  addChannel(std::move(*r), off);
                                } else if (rop == wire::kMessage) {
                                  if (rn < wire::kMessageFixedBytes)
                                    return Status::fail(rwhere + "Message shorter than its fixed fields");
                                  countMessage(std::uint16_t(rb[0] | rb[1] << 8), wire::le64(rb + 6));
                                }
                                return Status::ok();
                              });
          }
          // A damaged chunk is listed too (forEachMessage reports or skips it); only its
          // contents are not counted.
          if (!s) warnings.push_back(at(off) + ": chunk: " + s.error());
          ChunkIndex ci;
          ci.message_start_time = head.message_start_time;
          ci.message_end_time = head.message_end_time;
          ci.chunk_start_offset = off;
          ci.chunk_length = end - off;
          ci.compression = head.compression;
          ci.compressed_size = head.records_size;
          ci.uncompressed_size = head.uncompressed_size;
          chunks.push_back(std::move(ci));
          ++st.chunk_count;
          if (s) chunk_before = chunks.size() - 1;
          break;
        }
        case wire::kMessageIndex: {
          auto r = wire::decodeMessageIndex(body.data(), len);
          if (r && chunk_before != kNoChunk) {
            chunks[chunk_before].message_index_offsets[r->channel_id] = off;
            chunks[chunk_before].message_index_length += end - off;
          }
          break;
        }
        case wire::kSchema: {
          auto r = wire::decodeSchema(body.data(), len);
          if (!r)
            warnings.push_back(where + ": " + r.error());
          else
            addSchema(std::move(*r), off);
          break;
        }
        case wire::kChannel: {
          auto r = wire::decodeChannel(body.data(), len);
          if (!r)
            warnings.push_back(where + ": " + r.error());
          else
            addChannel(std::move(*r), off);
          break;
        }
        case wire::kMessage:
          if (len >= wire::kMessageFixedBytes)
            countMessage(std::uint16_t(body[0] | body[1] << 8), wire::le64(body.data() + 6));
          else
            warnings.push_back(where + ": shorter than its fixed fields");
          break;
        case wire::kAttachment: {
          bool crc_ok = true;
          auto r = wire::decodeAttachment(body.data(), len, crc_ok);
          if (!r) {
            warnings.push_back(where + ": " + r.error());
          } else {
            attachments.push_back(
                {off, end - off, r->log_time, r->create_time, r->data.size(), r->name, r->media_type});
            ++st.attachment_count;
          }
          break;
        }
        case wire::kMetadata: {
          auto r = wire::decodeMetadata(body.data(), len);
          if (!r) {
            warnings.push_back(where + ": " + r.error());
          } else {
            metadata.push_back(std::move(*r));
            ++st.metadata_count;
          }
          break;
        }
        case wire::kDataEnd: {
          auto r = wire::decodeDataEnd(body.data(), len);
          data_end_at = off;
          if (r && *r != 0) data_crc = *r;
          break;
        }
        default: break;  // private and future records, or summary records out of place
      }
      readable_end = end;
      if (op == wire::kDataEnd) {
        data_end = off;
        off = end;
        // Past DataEnd only the framing matters: where the last complete record ends.
        while (size - off >= wire::kPrefixBytes && readAt(off, wire::kPrefixBytes, body)) {
          const std::uint64_t l = wire::le64(body.data() + 1);
          if (body[0] == 0 || l > size - off - wire::kPrefixBytes) break;
          off += wire::kPrefixBytes + l;
          readable_end = off;
          if (body[0] == wire::kFooter) break;
        }
        break;
      }
      off = end;
    }
    if (!data_end_at && data_end == 0) {
      data_end = readable_end;
      scan_stop = stop;
      if (!truncated) warnings.push_back(at(readable_end) + ": data section unreadable from here on: " + stop);
    }
    st.schema_count = std::uint16_t(schemas.size());
    st.channel_count = std::uint32_t(channels.size());
    for (const auto& [id, c] : channels) st.channel_message_counts.emplace(id, 0);  // as the writer lists them
    stats = std::move(st);
  }
};

Reader::Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;
Reader::~Reader() = default;

Result<Reader> Reader::open(const std::string& path) {
  using R = Result<Reader>;
  if (path.empty()) return R::fail("mcap reader: the input path is empty");
  auto impl = std::make_unique<Impl>();
  Impl& r = *impl;
  r.path = path;
  // O_NONBLOCK: a FIFO given by mistake is refused below instead of blocking the open.
  r.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (r.fd < 0) return R::fail(path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(r.fd, &st) != 0) return R::fail(path + ": cannot stat (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) return R::fail(path + ": not a regular file");
  r.size = std::uint64_t(st.st_size);
  if (r.size == 0) return R::fail(path + ": empty file, not an MCAP file");

  Bytes buf;
  const std::uint64_t head = std::min<std::uint64_t>(r.size, wire::kMagicBytes + wire::kPrefixBytes);
  if (Status s = r.readAt(0, head, buf); !s) return R::fail(s);
  if (r.size < wire::kMagicBytes || std::memcmp(buf.data(), wire::kMagic, wire::kMagicBytes) != 0) {
    if (r.size >= wire::kMagicBytes && std::memcmp(buf.data(), wire::kMagic, 5) == 0 && buf[5] != '0') {
      return R::fail(path + ": MCAP major version '" + std::string(1, char(buf[5])) + "' is not supported (only '0')");
    }
    return R::fail(path + ": not an MCAP file (it does not start with the MCAP magic 89 4D 43 41 50 30 0D 0A)");
  }
  if (r.size < wire::kMagicBytes + wire::kPrefixBytes) {
    return R::fail(path + ": truncated inside the Header record (the file has only " + num(r.size) + " bytes)");
  }
  if (buf[8] != wire::kHeader) {
    return R::fail(path + ": offset 8: the first record is " + wire::opName(buf[8]) + ", expected Header (0x01)");
  }
  const std::uint64_t hlen = wire::le64(buf.data() + 9);
  if (hlen > r.size - wire::kMagicBytes - wire::kPrefixBytes) {
    return R::fail(path + ": truncated inside the Header record (it needs " + num(hlen + 17) + " bytes, the file has " +
                   num(r.size) + ")");
  }
  if (Status s = r.readAt(wire::kMagicBytes + wire::kPrefixBytes, hlen, buf); !s) return R::fail(s);
  auto header = wire::decodeHeader(buf.data(), hlen);
  if (!header) return R::fail(path + ": offset 8: Header: " + header.error());
  r.header = std::move(*header);
  r.data_start = wire::kMagicBytes + wire::kPrefixBytes + hlen;

  const auto footer = r.footer();
  r.truncated = !footer;
  r.readable_end = r.size;
  if (footer && footer->summary_start != 0) {
    Status s = r.readSummary(*footer);
    if (s) {
      r.summary_used = true;
      return R::ok(Reader(std::move(impl)));
    }
    r.warnings.push_back(path + ": summary not used, scanned the data section instead: " + s.error());
    r.schemas.clear();
    r.channels.clear();
    r.stats.reset();
    r.metadata.clear();
    r.attachments.clear();
    r.chunks.clear();
    r.data_crc.reset();
    r.data_end_at.reset();
  } else if (footer) {
    r.warnings.push_back(path + ": the file has no summary (Footer summary_start is 0): scanned the data section");
  }
  r.readable_end = r.data_start;
  r.scan();
  if (r.truncated) {
    r.warnings.push_back(
        path + ": truncated (no Footer and closing magic at the end): complete records end at offset " +
        num(r.readable_end) + " of " + num(r.size) + (r.scan_stop.empty() ? "" : " (" + r.scan_stop + ")"));
  } else {
    r.readable_end = r.size;
  }
  return R::ok(Reader(std::move(impl)));
}

const std::string& Reader::path() const { return impl_->path; }
const Header& Reader::header() const { return impl_->header; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const std::optional<Statistics>& Reader::statistics() const { return impl_->stats; }
const std::vector<Metadata>& Reader::metadata() const { return impl_->metadata; }
const std::vector<AttachmentIndex>& Reader::attachments() const { return impl_->attachments; }
const std::vector<ChunkIndex>& Reader::chunkIndexes() const { return impl_->chunks; }
bool Reader::summaryUsed() const { return impl_->summary_used; }
bool Reader::truncated() const { return impl_->truncated; }
std::uint64_t Reader::readableEnd() const { return impl_->readable_end; }
const std::vector<std::string>& Reader::warnings() const { return impl_->warnings; }
const std::vector<std::string>& Reader::skipped() const { return impl_->skipped; }
const std::vector<std::uint64_t>& Reader::skippedChunks() const { return impl_->skipped_chunks; }

Result<Attachment> Reader::readAttachment(const AttachmentIndex& index) const {
  using R = Result<Attachment>;
  const Impl& r = *impl_;
  const std::string where = r.at(index.offset) + ": attachment '" + index.name + "'";
  if (index.length < wire::kPrefixBytes || index.length > r.size || index.offset > r.size - index.length) {
    return R::fail(where + ": length " + num(index.length) + " runs past the end of the file");
  }
  Bytes rec;
  if (Status s = r.readAt(index.offset, index.length, rec); !s) return R::fail(s);
  if (rec[0] != wire::kAttachment || wire::le64(rec.data() + 1) != index.length - wire::kPrefixBytes) {
    return R::fail(where + ": no Attachment record of that length there (found " + wire::opName(rec[0]) + ")");
  }
  bool crc_ok = true;
  auto a = wire::decodeAttachment(rec.data() + wire::kPrefixBytes, index.length - wire::kPrefixBytes, crc_ok);
  if (!a) return R::fail(where + ": " + a.error());
  if (!crc_ok) return R::fail(where + ": CRC mismatch (the attachment is damaged)");
  return a;
}

Status Reader::forEachMessage(const MessageCallback& callback, const ReadOptions& options) {
  Impl& r = *impl_;
  r.skipped.clear();
  r.skipped_chunks.clear();
  std::optional<std::set<std::uint16_t>> wanted;
  if (!options.topics.empty()) {
    wanted.emplace();
    for (const auto& [id, c] : r.channels) {
      for (const auto& t : options.topics) {
        if (c.topic == t) wanted->insert(id);
      }
    }
  }
  // The data-section CRC needs every byte before DataEnd: only a full read checks it.
  const bool check_crc = !wanted && r.data_crc && r.data_end_at;
  std::uint32_t crc = 0;
  Bytes rec, records;
  if (check_crc) {
    if (Status s = r.readAt(0, r.data_start, rec); !s) return s;
    crc = wire::crc32(crc, rec.data(), rec.size());
  }
  std::map<std::uint64_t, const ChunkIndex*> chunk_at;
  if (wanted) {
    for (const auto& c : r.chunks) chunk_at[c.chunk_start_offset] = &c;
  }

  auto bad = [&](const std::string& why) {
    if (!options.skip_bad_chunks) return Status::fail(why);
    r.skipped.push_back(why);
    return Status::ok();
  };
  // Schema and Channel records that the summary lacked (a writer that left some out):
  // learned on the way, so that their messages can be delivered.
  auto learn = [&](std::uint8_t op, const std::uint8_t* body, std::uint64_t n, std::uint64_t off) {
    const std::uint16_t id = n >= 2 ? std::uint16_t(body[0] | body[1] << 8) : 0;
    if (op == wire::kSchema && !r.schemas.count(id)) {
      if (auto sch = wire::decodeSchema(body, n)) r.addSchema(std::move(*sch), off);
    } else if (op == wire::kChannel && !r.channels.count(id)) {
      if (auto ch = wire::decodeChannel(body, n)) r.addChannel(std::move(*ch), off);
    }
  };
  // One message record (in a chunk or not): look up its channel, filter, deliver.
  auto deliver = [&](const std::uint8_t* body, std::uint64_t n, const std::string& where) {
    auto m = wire::decodeMessage(body, n);
    if (!m) return Status::fail(where + ": " + m.error());
    auto c = r.channels.find(m->channel_id);
    if (c == r.channels.end()) {
      return bad(where + ": message on channel " + num(m->channel_id) + ", which no Channel record defines");
    }
    if (wanted && !wanted->count(m->channel_id)) return Status::ok();
    callback(c->second, *m);
    return Status::ok();
  };

  for (std::uint64_t off = r.data_start; off < r.data_end;) {
    if (r.data_end - off < wire::kPrefixBytes)
      return Status::fail(r.at(off) + ": the data section ends inside a record prefix");
    if (Status s = r.readAt(off, wire::kPrefixBytes, rec); !s) return s;
    const std::uint8_t op = rec[0];
    const std::uint64_t len = wire::le64(rec.data() + 1);
    if (len > r.data_end - off - wire::kPrefixBytes) {
      return Status::fail(r.at(off) + ": " + wire::opName(op) + " of " + num(len) +
                          " bytes runs past the data section");
    }
    const std::uint64_t end = off + wire::kPrefixBytes + len;
    const bool interesting = op == wire::kChunk || op == wire::kMessage || op == wire::kSchema || op == wire::kChannel;
    if (op == wire::kChunk && wanted && !check_crc) {
      auto ci = chunk_at.find(off);
      if (ci != chunk_at.end() && !ci->second->message_index_offsets.empty()) {
        bool any = false;
        for (const auto& [id, o] : ci->second->message_index_offsets) any = any || wanted->count(id);
        if (!any) {
          off = end;  // none of the wanted channels in it: no need to decompress
          continue;
        }
      }
    }
    if (!interesting && !check_crc) {
      off = end;
      continue;
    }
    if (Status s = r.readAt(off, wire::kPrefixBytes + len, rec); !s) return s;
    if (check_crc) crc = wire::crc32(crc, rec.data(), rec.size());
    const std::uint8_t* body = rec.data() + wire::kPrefixBytes;
    if (op == wire::kMessage) {
      if (Status s = deliver(body, len, r.at(off) + ": Message"); !s) return s;
    } else if (op == wire::kSchema || op == wire::kChannel) {
      learn(op, body, len, off);
    } else if (op == wire::kChunk) {
      const std::string where = r.path + ": chunk at offset " + num(off);
      Status s = Impl::unpackChunk(body, len, records, nullptr);
      if (s) {
        // Checked whole before the first message is delivered, so that a chunk is all or nothing.
        s = forEachRecord(records, [](std::uint8_t rop, const std::uint8_t*, std::uint64_t rn, std::uint64_t roff) {
          if (rop == wire::kMessage && rn < wire::kMessageFixedBytes) {
            return Status::fail("Message at chunk offset " + num(roff) + " is shorter than its fixed fields");
          }
          return Status::ok();
        });
      }
      if (!s) {
        if (Status b = bad(where + ": " + s.error()); !b) return b;
        r.skipped_chunks.push_back(off);
      } else {
        s = forEachRecord(records, [&](std::uint8_t rop, const std::uint8_t* rb, std::uint64_t rn, std::uint64_t roff) {
          if (rop == wire::kSchema || rop == wire::kChannel) learn(rop, rb, rn, off);
          if (rop != wire::kMessage) return Status::ok();
          return deliver(rb, rn, where + ", record at chunk offset " + num(roff));
        });
        if (!s) return s;
      }
    }
    off = end;
  }
  if (check_crc && crc != *r.data_crc) {
    return bad(r.path + ": data section CRC mismatch: computed " + hex32(crc) + ", DataEnd at offset " +
               num(*r.data_end_at) + " says " + hex32(*r.data_crc) + " (bytes changed after writing)");
  }
  return Status::ok();
}

}  // namespace ece::mcap
