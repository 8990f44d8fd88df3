// The MCAP writer: see mcap.hpp for the layout it produces and why.
#include "codec.hpp"
#include "wire.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>

namespace ece::mcap {

std::string_view compressionName(Compression c) {
  switch (c) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

namespace {

constexpr std::size_t kOutBufferBytes = 1 << 16;  // small records are gathered up to this before a write()

Status checkUtf8(std::string_view what, std::string_view s) {
  if (isUtf8(s)) return Status::ok();
  return Status::fail(std::string(what) + " is not valid UTF-8 (the MCAP spec requires UTF-8 strings)");
}

Status checkUtf8(std::string_view what, const std::map<std::string, std::string>& m) {
  for (const auto& [k, v] : m) {
    if (!isUtf8(k)) return Status::fail(std::string(what) + ": a key is not valid UTF-8");
    if (!isUtf8(v)) return Status::fail(std::string(what) + "['" + k + "'] is not valid UTF-8");
  }
  return Status::ok();
}

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  int fd = -1;
  bool closed = false;
  std::string failure;  // the first disk error; every later call returns it

  Bytes out;                   // produced bytes not yet handed to write()
  std::uint64_t produced = 0;  // bytes produced so far: the file offset of the next record
  std::uint32_t data_crc = 0;  // over everything before DataEnd
  bool in_data_section = true;

  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::set<std::uint16_t> schemas_written;  // into the data section (a chunk or outside)
  std::set<std::uint16_t> channels_written;

  // The open chunk.
  Bytes chunk;
  bool chunk_has_messages = false;
  std::uint64_t chunk_start_time = 0;
  std::uint64_t chunk_end_time = 0;
  std::map<std::uint16_t, wire::MessageIndex> chunk_indexes;
  codec::Compressor compressor;
  Bytes compressed;

  // For the summary.
  std::vector<ChunkIndex> chunk_index_records;
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<wire::MetadataIndex> metadata_indexes;
  Statistics stats;

  Impl(std::string p, WriterOptions o) : path(std::move(p)), options(std::move(o)), compressor(options.compression) {}

  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  Status usable() const {
    if (closed) return Status::fail(path + ": writer is closed");
    if (!failure.empty()) return Status::fail(failure);
    return Status::ok();
  }

  Status diskError(const char* what, int err) {
    failure = path + ": " + what + " failed (" + std::strerror(err) + ")";
    return Status::fail(failure);
  }

  Status writeAll(const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        return diskError("write", errno);
      }
      if (w == 0) return diskError("write", ENOSPC);
      p += w;
      n -= std::size_t(w);
    }
    return Status::ok();
  }

  Status drain() {
    if (out.empty()) return Status::ok();
    Status s = writeAll(out.data(), out.size());
    out.clear();
    return s;
  }

  // Appends produced bytes: the data-section CRC sees them, large runs go straight to disk.
  Status emit(const std::uint8_t* p, std::size_t n) {
    if (in_data_section) data_crc = wire::crc32(data_crc, p, n);
    produced += n;
    if (n >= kOutBufferBytes) {
      Status s = drain();
      if (!s) return s;
      return writeAll(p, n);
    }
    out.insert(out.end(), p, p + n);
    if (out.size() >= kOutBufferBytes) return drain();
    return Status::ok();
  }
  Status emit(const Bytes& b) { return emit(b.data(), b.size()); }

  Status closeChunk() {
    if (chunk.empty()) return Status::ok();
    Status s = compressor.compress(chunk, compressed);
    if (!s) return Status::fail(path + ": " + s.error());
    wire::ChunkHead head;
    head.message_start_time = chunk_has_messages ? chunk_start_time : 0;
    head.message_end_time = chunk_has_messages ? chunk_end_time : 0;
    head.uncompressed_size = chunk.size();
    head.uncompressed_crc = wire::crc32(0, chunk.data(), chunk.size());
    head.compression = std::string(compressionName(options.compression));
    head.records_size = compressed.size();
    Bytes buf;
    wire::encodeChunkHead(buf, head);

    ChunkIndex index;
    index.message_start_time = head.message_start_time;
    index.message_end_time = head.message_end_time;
    index.chunk_start_offset = produced;
    index.chunk_length = buf.size() + compressed.size();
    index.compression = head.compression;
    index.compressed_size = compressed.size();
    index.uncompressed_size = chunk.size();
    if (!(s = emit(buf)) || !(s = emit(compressed))) return s;

    // One MessageIndex per channel of the chunk, right after it (spec: "Message Index").
    const std::uint64_t indexes_start = produced;
    for (const auto& [id, mi] : chunk_indexes) {
      buf.clear();
      wire::encodeMessageIndex(buf, mi);
      index.message_index_offsets[id] = produced;
      if (!(s = emit(buf))) return s;
    }
    index.message_index_length = produced - indexes_start;
    chunk_index_records.push_back(std::move(index));
    ++stats.chunk_count;

    chunk.clear();
    chunk_indexes.clear();
    chunk_has_messages = false;
    // A big chunk's buffers would otherwise stay allocated for the rest of the file.
    const std::uint64_t keep = std::min<std::uint64_t>(options.chunk_size, std::uint64_t(1) << 40) * 4 + (1 << 20);
    if (chunk.capacity() > keep) Bytes().swap(chunk);
    if (compressed.capacity() > keep) Bytes().swap(compressed);
    return Status::ok();
  }

  Status sync() {
    Status s = drain();
    if (!s) return s;
    if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
      return diskError("fsync", errno);  // EINVAL: /dev/null & co.
    return Status::ok();
  }

  Status finish() {
    Status s = closeChunk();
    if (!s) return s;
    // Schemas and channels that no message used: into the data section too, so that the
    // summary's copies duplicate data-section records (spec: "Summary Section").
    Bytes buf;
    for (const auto& [id, schema] : schemas) {
      if (!schemas_written.count(id)) wire::encodeSchema(buf, schema);
    }
    for (const auto& [id, channel] : channels) {
      if (!channels_written.count(id)) wire::encodeChannel(buf, channel);
    }
    if (!(s = emit(buf))) return s;

    // DataEnd's CRC covers every byte before the DataEnd record.
    buf.clear();
    wire::encodeDataEnd(buf, data_crc);
    in_data_section = false;
    if (!(s = emit(buf))) return s;

    // Summary: groups by opcode; Channels before Statistics (spec: "Statistics").
    const std::uint64_t summary_start = produced;
    Bytes summary;
    std::vector<wire::SummaryOffset> groups;
    auto group = [&](wire::Op op, auto&& encode_all) {
      const std::size_t before = summary.size();
      encode_all();
      if (summary.size() > before) {
        groups.push_back({op, summary_start + before, summary.size() - before});
      }
    };
    group(wire::kSchema, [&] {
      for (const auto& [id, schema] : schemas) wire::encodeSchema(summary, schema);
    });
    group(wire::kChannel, [&] {
      for (const auto& [id, channel] : channels) wire::encodeChannel(summary, channel);
    });
    group(wire::kChunkIndex, [&] {
      for (const auto& c : chunk_index_records) wire::encodeChunkIndex(summary, c);
    });
    group(wire::kAttachmentIndex, [&] {
      for (const auto& a : attachment_indexes) wire::encodeAttachmentIndex(summary, a);
    });
    group(wire::kMetadataIndex, [&] {
      for (const auto& m : metadata_indexes) wire::encodeMetadataIndex(summary, m);
    });
    stats.schema_count = std::uint16_t(schemas.size());
    stats.channel_count = std::uint32_t(channels.size());
    for (const auto& [id, channel] : channels) stats.channel_message_counts.emplace(id, 0);
    group(wire::kStatistics, [&] { wire::encodeStatistics(summary, stats); });

    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) wire::encodeSummaryOffset(summary, g);

    wire::Footer footer{summary_start, summary_offset_start, 0};
    Bytes footer_bytes;
    wire::encodeFooter(footer_bytes, footer);
    // The summary CRC runs from the summary start through the Footer's summary_offset_start.
    std::uint32_t crc = wire::crc32(0, summary.data(), summary.size());
    crc = wire::crc32(crc, footer_bytes.data(), wire::kPrefixBytes + 16);
    footer.summary_crc = crc;
    footer_bytes.clear();
    wire::encodeFooter(footer_bytes, footer);
    if (!(s = emit(summary)) || !(s = emit(footer_bytes)) || !(s = emit(wire::kMagic, sizeof wire::kMagic))) return s;
    return sync();
  }
};

Writer::Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_ && !impl_->closed) {
      try {
        (void)close();
      } catch (...) {
        // As in the destructor: closing the file this writer held must not throw.
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

Writer::~Writer() {
  if (!impl_ || impl_->closed) return;
  try {
    (void)close();
  } catch (...) {
    // A destructor never throws (bad_alloc while building the summary).
  }
}

Result<Writer> Writer::open(const std::string& path, WriterOptions options) {
  using R = Result<Writer>;
  if (path.empty()) return R::fail("mcap writer: the output path is empty");
  if (Status s = checkUtf8("header.profile", options.profile); !s) return R::fail(path + ": " + s.error());
  if (Status s = checkUtf8("header.library", options.library); !s) return R::fail(path + ": " + s.error());
  if (options.compression != Compression::kNone && options.compression != Compression::kZstd &&
      options.compression != Compression::kLz4) {
    return R::fail(path + ": compression: unknown value " + std::to_string(int(options.compression)));
  }
  auto impl = std::make_unique<Impl>(path, std::move(options));
  impl->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl->fd < 0) return R::fail(path + ": cannot create (" + std::strerror(errno) + ")");
  Bytes head(wire::kMagic, wire::kMagic + sizeof wire::kMagic);
  wire::encodeHeader(head, Header{impl->options.profile, impl->options.library});
  // Written at once, so that an unwritable target (a full disk) fails here.
  Status s = impl->emit(head);
  if (s) s = impl->drain();
  if (!s) return R::fail(s);
  return R::ok(Writer(std::move(impl)));
}

const std::string& Writer::path() const {
  static const std::string kNone;
  return impl_ ? impl_->path : kNone;
}

#define ECE_MCAP_USABLE()                                                       \
  if (!impl_) return Status::fail("mcap writer: used after it was moved from"); \
  if (Status u = impl_->usable(); !u) return u

Status Writer::addSchema(const Schema& schema) {
  ECE_MCAP_USABLE();
  const std::string where = impl_->path + ": schema " + std::to_string(schema.id);
  if (schema.id == 0)
    return Status::fail(impl_->path + ": schema '" + schema.name + "': id 0 is reserved (spec: must not be zero)");
  if (impl_->schemas.count(schema.id))
    return Status::fail(where + ": id already added (as '" + impl_->schemas[schema.id].name + "')");
  if (Status s = checkUtf8("name", schema.name); !s) return Status::fail(where + ": " + s.error());
  if (Status s = checkUtf8("encoding", schema.encoding); !s) return Status::fail(where + ": " + s.error());
  if (schema.encoding.empty() && !schema.data.empty()) {
    return Status::fail(where + ": data must be empty when encoding is empty (spec: no schema)");
  }
  if (schema.data.size() > 0xFFFFFFFFu) return Status::fail(where + ": data exceeds 4 GiB (uint32 length)");
  impl_->schemas.emplace(schema.id, schema);
  return Status::ok();
}

Status Writer::addChannel(const Channel& channel) {
  ECE_MCAP_USABLE();
  const std::string where = impl_->path + ": channel " + std::to_string(channel.id) + " ('" + channel.topic + "')";
  if (impl_->channels.count(channel.id)) {
    return Status::fail(where + ": id already added (topic '" + impl_->channels[channel.id].topic + "')");
  }
  if (channel.schema_id != 0 && !impl_->schemas.count(channel.schema_id)) {
    return Status::fail(where + ": schema_id " + std::to_string(channel.schema_id) +
                        " was not added (addSchema first, or 0 for none)");
  }
  if (Status s = checkUtf8("topic", channel.topic); !s) return Status::fail(where + ": " + s.error());
  if (Status s = checkUtf8("message_encoding", channel.message_encoding); !s)
    return Status::fail(where + ": " + s.error());
  if (Status s = checkUtf8("metadata", channel.metadata); !s) return Status::fail(where + ": " + s.error());
  impl_->channels.emplace(channel.id, channel);
  return Status::ok();
}

Status Writer::write(const Message& message) {
  ECE_MCAP_USABLE();
  Impl& w = *impl_;
  auto channel = w.channels.find(message.channel_id);
  if (channel == w.channels.end()) {
    return Status::fail(w.path + ": message on channel " + std::to_string(message.channel_id) +
                        ": no such channel (addChannel first)");
  }
  // First message on the channel: its Schema and Channel go into this chunk, before it.
  if (!w.channels_written.count(message.channel_id)) {
    const std::uint16_t sid = channel->second.schema_id;
    if (sid != 0 && !w.schemas_written.count(sid)) {
      wire::encodeSchema(w.chunk, w.schemas.at(sid));
      w.schemas_written.insert(sid);
    }
    wire::encodeChannel(w.chunk, channel->second);
    w.channels_written.insert(message.channel_id);
  }
  auto& mi = w.chunk_indexes[message.channel_id];
  mi.channel_id = message.channel_id;
  mi.entries.emplace_back(message.log_time, w.chunk.size());
  wire::encodeMessage(w.chunk, message);

  if (!w.chunk_has_messages) {
    w.chunk_start_time = w.chunk_end_time = message.log_time;
    w.chunk_has_messages = true;
  } else {
    w.chunk_start_time = std::min(w.chunk_start_time, message.log_time);
    w.chunk_end_time = std::max(w.chunk_end_time, message.log_time);
  }
  Statistics& st = w.stats;
  if (st.message_count == 0) {
    st.message_start_time = st.message_end_time = message.log_time;
  } else {
    st.message_start_time = std::min(st.message_start_time, message.log_time);
    st.message_end_time = std::max(st.message_end_time, message.log_time);
  }
  ++st.message_count;
  ++st.channel_message_counts[message.channel_id];

  if (w.chunk.size() >= w.options.chunk_size) return w.closeChunk();
  return Status::ok();
}

Status Writer::addMetadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  ECE_MCAP_USABLE();
  const std::string where = impl_->path + ": metadata '" + name + "'";
  if (Status s = checkUtf8("name", name); !s) return Status::fail(where + ": " + s.error());
  if (Status s = checkUtf8("metadata", metadata); !s) return Status::fail(where + ": " + s.error());
  Bytes buf;
  wire::encodeMetadata(buf, Metadata{name, metadata});
  impl_->metadata_indexes.push_back({impl_->produced, buf.size(), name});
  ++impl_->stats.metadata_count;
  return impl_->emit(buf);
}

Status Writer::addAttachment(const Attachment& attachment) {
  ECE_MCAP_USABLE();
  const std::string where = impl_->path + ": attachment '" + attachment.name + "'";
  if (Status s = checkUtf8("name", attachment.name); !s) return Status::fail(where + ": " + s.error());
  if (Status s = checkUtf8("media_type", attachment.media_type); !s) return Status::fail(where + ": " + s.error());
  Bytes buf;
  wire::encodeAttachment(buf, attachment);
  impl_->attachment_indexes.push_back({impl_->produced, buf.size(), attachment.log_time, attachment.create_time,
                                       attachment.data.size(), attachment.name, attachment.media_type});
  ++impl_->stats.attachment_count;
  return impl_->emit(buf);
}

Status Writer::flush() {
  ECE_MCAP_USABLE();
  Status s = impl_->closeChunk();
  if (!s) return s;
  return impl_->sync();
}

Status Writer::close() {
  ECE_MCAP_USABLE();
  Status s = impl_->finish();
  impl_->closed = true;
  if (::close(impl_->fd) != 0 && s) s = impl_->diskError("close", errno);
  impl_->fd = -1;
  return s;
}

#undef ECE_MCAP_USABLE

}  // namespace ece::mcap
