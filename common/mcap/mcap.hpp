#pragma once
// MCAP files (format major version 0, foxglove/mcap website/docs/spec): a writer that makes
// chunked, indexed files with every CRC filled, a reader that uses the summary when it is
// sound and otherwise scans the data section up to the last complete record, and recover(),
// which turns a truncated file into a complete one.
//
//   auto w = mcap::Writer::open("run.mcap", {.profile = "", .compression = mcap::Compression::kZstd});
//   if (!w) return Status::fail(w.error());            // "run.mcap: cannot create (No such file ...)"
//   Status s = w->addSchema({1, "ece::EceGraph", "omgidl", idl_bytes});
//   s = w->addChannel({.id = 1, .schema_id = 1, .topic = "ece/graph", .message_encoding = "cdr"});
//   s = w->write({.channel_id = 1, .sequence = 0, .log_time = t, .publish_time = t, .data = cdr});
//   s = w->close();                                     // DataEnd, summary, summary offsets, Footer
//
// Decisions where the spec leaves room:
// - Every Message goes into a Chunk, and every Chunk is followed by one MessageIndex per
//   channel it holds, so indexed readers (@mcap/core's McapIndexedReader) find every message.
// - A Schema and a Channel record are written once into the data section: into the chunk
//   that first holds a message on the channel, just before that message. A reader of a
//   truncated file therefore has the definitions of every message that survived, as long as
//   no chunk before it is damaged. Schemas and channels that no message uses are written
//   into the data section (outside chunks) at close(), so that the summary's copies are
//   duplicates of data-section records as the spec says. Repeating them in every chunk was
//   rejected: with frequent flush() calls (small chunks) large IDL schemas would dominate.
// - The summary holds, in this order, one group each of Schema, Channel, ChunkIndex,
//   AttachmentIndex, MetadataIndex and one Statistics record (after the Channels, as the
//   spec requires for channel_message_counts); one SummaryOffset per non-empty group follows.
//   Statistics.channel_message_counts lists every channel, with 0 for those without messages.
// - Schema ids must not be 0 (spec); channel id 0 is allowed. A second Schema or Channel
//   with an id already added is refused even when identical: ids name one thing per file.
// - Strings the writer puts into the file must be valid UTF-8 (spec); bytes are not checked.
// - Compression "lz4" is the LZ4 frame format (what the reference readers decode), "zstd" a
//   zstd frame at level 3. A chunk is compressed with the chosen algorithm even if that does
//   not make it smaller, so a file's chunks all carry one compression.
// - A chunk is closed as soon as its uncompressed records reach WriterOptions::chunk_size
//   (so it exceeds the size by at most its last message), on flush() and on close().
// - The reader's chunk CRC check always runs; the data-section CRC (DataEnd) is checked by
//   forEachMessage when it reads the whole data section (no topic filter).
// - The reader accepts unknown opcodes (skipped) and extra fields at the end of a record
//   (ignored), as the spec asks; it ignores Schema records with id 0.
// - Chunks larger than 1 GiB uncompressed are refused by the reader (a forged size would
//   otherwise allocate without bound).
#include "common/core/result.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ece::mcap {

// Whether s is valid UTF-8, as every MCAP string must be (the Writer refuses others): no
// overlong forms, surrogates or code points past U+10FFFF.
bool isUtf8(std::string_view s);

// The one byte-buffer type (schema data, message data, attachment data): the bus's CDR
// buffers are std::vector<std::uint8_t>, so a logger hands them over without converting.
using Bytes = std::vector<std::uint8_t>;
inline Bytes toBytes(std::string_view s) { return Bytes(s.begin(), s.end()); }

// Records as the spec defines them (field names and meaning are the spec's).
struct Header {
  std::string profile{};  // "" or a well-known profile ("ros2", ...)
  std::string library{};  // free-form name of the writer
};

struct Schema {
  std::uint16_t id = 0;    // never 0
  std::string name{};      // e.g. "ece::EceGraph"
  std::string encoding{};  // "omgidl", "protobuf", ...; "" means no schema (then data is empty)
  Bytes data{};
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic{};
  std::string message_encoding{};  // "cdr", "protobuf", ...
  std::map<std::string, std::string> metadata{};
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // ns since an epoch the user chose
  std::uint64_t publish_time = 0;  // ns; the spec wants log_time here when unknown
  Bytes data{};
};

struct Metadata {
  std::string name{};
  std::map<std::string, std::string> metadata{};
};

struct Attachment {
  std::uint64_t log_time = 0;     // ns
  std::uint64_t create_time = 0;  // ns; 0 when unknown
  std::string name{};
  std::string media_type{};  // e.g. "text/plain"
  Bytes data{};
};

struct AttachmentIndex {
  std::uint64_t offset = 0;  // of the Attachment record from the start of the file
  std::uint64_t length = 0;  // of the whole record, opcode and length included
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name{};
  std::string media_type{};
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;                            // of the Chunk record from the start of the file
  std::uint64_t chunk_length = 0;                                  // of the whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets{};  // channel id -> MessageIndex record offset
  std::uint64_t message_index_length = 0;
  std::string compression{};  // "", "zstd", "lz4"
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // 0 when there are no messages
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts{};
};

enum class Compression { kNone, kZstd, kLz4 };
// The name the Chunk record's compression field carries: "", "zstd", "lz4".
std::string_view compressionName(Compression c);

struct WriterOptions {
  std::string profile{};
  std::string library = "ece_mcap";
  Compression compression = Compression::kZstd;
  std::uint64_t chunk_size = std::uint64_t(1) << 20;  // uncompressed bytes at which a chunk is closed
};

// Writes one MCAP file. Not thread-safe. After a failed write to disk every call returns
// that first failure (the file is no longer consistent). Movable; a writer that is
// destroyed without close() closes itself, ignoring errors.
class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and the Header record.
  static Result<Writer> open(const std::string& path, WriterOptions options = {});
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  ~Writer();

  // Refuses id 0, an id already added, and strings that are not UTF-8.
  Status addSchema(const Schema& schema);
  // Refuses an id already added, a schema_id other than 0 that no addSchema named, and
  // strings that are not UTF-8.
  Status addChannel(const Channel& channel);
  // Refuses a channel_id that no addChannel named.
  Status write(const Message& message);
  // A Metadata record in the data section (outside chunks), indexed in the summary.
  Status addMetadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  // An Attachment record in the data section (outside chunks, as the spec requires), with its
  // CRC, indexed in the summary.
  Status addAttachment(const Attachment& attachment);
  // Closes the current chunk (Chunk + its MessageIndex records), writes everything buffered
  // and fsyncs, so that a crash (kill -9, power loss) after flush() keeps every message
  // written before it: Reader::open of the cut file finds them, recover() makes it whole.
  Status flush();
  // Closes the last chunk and writes DataEnd (with the data-section CRC), the summary, the
  // summary offsets and the Footer (with the summary CRC), then fsyncs and closes the file.
  // Every later call fails with "writer is closed".
  Status close();

  const std::string& path() const;

 private:
  struct Impl;
  explicit Writer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct ReadOptions {
  std::vector<std::string> topics;  // only messages on these topics; empty: all
  // A chunk that fails to decompress, fails its CRC or holds a broken record is skipped
  // (named in Reader::skipped()) instead of ending the iteration with an error.
  bool skip_bad_chunks = false;
};

using MessageCallback = std::function<void(const Channel& channel, const Message& message)>;

// Reads one MCAP file. Errors name the file and the byte offset of the record at fault.
class Reader {
 public:
  // Checks the magic and the Header. Reads the summary (Footer -> summary section, summary
  // CRC checked) when the file has a sound one; otherwise (no summary, a damaged summary, a
  // truncated file) scans the data section record by record, decompressing chunks to learn
  // schemas, channels and statistics, and stops at the end of the last complete record.
  static Result<Reader> open(const std::string& path);
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  ~Reader();

  const std::string& path() const;
  const Header& header() const;
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // The file's Statistics record, or what the scan counted when the summary was not used;
  // nullopt for a file whose (sound) summary has no Statistics record.
  const std::optional<Statistics>& statistics() const;
  const std::vector<Metadata>& metadata() const;
  const std::vector<AttachmentIndex>& attachments() const;
  // From the summary, or built by the scan (then only complete chunks are listed).
  const std::vector<ChunkIndex>& chunkIndexes() const;
  // The attachment's record, CRC checked.
  Result<Attachment> readAttachment(const AttachmentIndex& index) const;

  // True when the summary was read; false when the data section was scanned.
  bool summaryUsed() const;
  // True when the file does not end with a complete Footer and the closing magic, i.e. the
  // writer did not finish (crash, full disk, copy cut short).
  bool truncated() const;
  // The byte offset just past the last complete record (the file size when not truncated):
  // bytes from here on were dropped.
  std::uint64_t readableEnd() const;
  // What open() noticed without failing: why the summary was not used, chunks that failed
  // while scanning, ...
  const std::vector<std::string>& warnings() const;

  // Calls `callback` for each message in file order (chunk by chunk as they lie in the file,
  // records in the order written). Messages are delivered as they are read: an error (a
  // chunk's CRC, the data-section CRC at the end) ends the iteration after the messages
  // before it were delivered.
  Status forEachMessage(const MessageCallback& callback, const ReadOptions& options = {});
  // What the last forEachMessage skipped under skip_bad_chunks, one line each, and the
  // offsets of the chunks among it.
  const std::vector<std::string>& skipped() const;
  const std::vector<std::uint64_t>& skippedChunks() const;

 private:
  struct Impl;
  explicit Reader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct RecoverReport {
  std::uint64_t messages_kept = 0;
  std::uint64_t chunks_kept = 0;     // input chunks whose messages were copied
  std::uint64_t chunks_dropped = 0;  // complete input chunks skipped as damaged
  std::uint64_t bytes_dropped = 0;   // input bytes past readableEnd() plus damaged chunks
  bool input_truncated = false;
  std::vector<std::string> problems;  // each damaged chunk or attachment skipped
};

// What recover() changes in the copy besides repairing it.
struct RecoverOptions {
  std::vector<Metadata> add_metadata;  // written after the input's (ece-log label)
  std::string library;                 // Header.library; "": the input's + " (recovered by ece_mcap)"
};

// Reads `in` (possibly truncated or with damaged chunks) up to its last complete record and
// writes every message, schema, channel, metadata record and attachment it could read into a
// complete, indexed file `out` (written as `out`.partial and renamed when complete), chunks
// compressed as the input's first chunk. Fails when `in` is not an MCAP file at all, when
// `out` cannot be written, or when both name the same file.
Result<RecoverReport> recover(const std::string& in, const std::string& out, const RecoverOptions& options = {});

}  // namespace ece::mcap
