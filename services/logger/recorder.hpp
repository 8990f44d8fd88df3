#pragma once
// The logger's domain: samples as they were on the wire, into MCAP files (common/mcap).
// No DDS here; the service (main.cpp) hands over what its raw readers receive.
//
//   auto schemas = std::make_shared<const IdlSchemas>(IdlSchemas::fromDirectory(dir).value());
//   Recorder rec(options, schemas);
//   Status s = rec.start(now_ns);                         // opens <dir>/<prefix>_<UTC>.mcap
//   s = rec.addTopic({"ece/heartbeat", "ece::msg::Heartbeat", "sensor"});
//   s = rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes, size, source_ns, log_ns});
//   s = rec.tick(now_ns);                                 // flush / rotate when due
//   s = rec.close();                                      // summary written
//
// The file: one channel per topic (message_encoding "cdr", the bytes exactly as received,
// encapsulation header included), one schema per type (encoding "omgidl", name = the type's
// registered name, data = IdlSchemas::schemaText); a type that is not in our IDL gets
// schema_id 0 and the reason in the channel's metadata. Channel metadata: "type" (the DDS
// type name), "qos" (the registry's profile name, or for a discovered topic what the reader
// asked for, e.g. "reliable transient_local keep_all"), "discovered" = "true" for a topic
// that is not in the registry, "schema" = why there is none (only when schema_id is 0).
// A view channel (addTopic with a protobuf schema) has message encoding "protobuf" and a schema
// of encoding "protobuf" named by the message's full name, as Foxglove reads them.
// Grasp attempts: one Metadata record "grasp_attempt" per run of the executor, labelled from
// ece/execution_events, ece/held_objects and ece/task/status (attempts.hpp: the rule), written to the file that
// is open when it is due (tick, or close for the last one).
// Every file also has one Metadata record "ece_logger" (run_start_utc, file_index,
// previous_file) so that the files of one run can be put in order.
//
// Bytes: each message is the sample as received (encapsulation header + CDR body), with one
// exception: RTPS pads a payload to a multiple of 4 bytes and neither vendor declares that
// padding in the encapsulation options (a Cyclone writer leaves the bytes uninitialized), so
// for a type of our IDL the 1-3 bytes past the sample's end (idl::sampleSize) are dropped:
// the message is then byte for byte what the writer serialized, whichever vendor sent it.
// Samples of other types, and samples that do not decode, are kept exactly as received.
//
// Writers: a sample that names its writer (SampleWriter: the RTPS GUID, vendor and sequence
// number the bus hands over) goes to that writer's channel: one channel per (topic, writer),
// with the topic's metadata plus "writer_guid" and "writer_vendor", declared when its first
// sample comes (and in every later file). Its messages' sequence is the writer's RTPS sequence
// number (low 32 bits): the counter "assigned by publisher" of the MCAP spec, so a gap is a
// sample the logger did not get (a best-effort topic, a late reader). The topic's own channel,
// declared at addTopic, takes the samples that name no writer, numbered by the logger (1, 2,
// ...), and keeps a topic visible before its first sample. At most 256 writer channels per
// topic and 65535 channels in all; samples of writers past that go to the topic's channel.
//
// Times: log_time = when the logger received the sample [ns since the Unix epoch, wall
// clock]; publish_time = the writer's source timestamp, or log_time when that is 0. Sequence
// numbers go on across rotated files.
//
// Crash safety: tick() flushes (closes the chunk, writes, fsyncs) once flush_interval_ns has
// passed since the last flush and something was written, so a kill -9 loses at most the
// samples of the last interval (plus the caller's tick period); ece::mcap::Reader::open
// reads the cut file up to its last complete chunk and ece::mcap::recover makes it whole.
//
// Rotation: by size once the file on disk reaches rotate_bytes (checked after each write;
// the file grows by closed chunks and the writer's 64 KiB output buffer, so a file ends up
// to about chunk_bytes + 64 KiB + its summary larger), by time once rotate_ns has passed
// since the file was opened (checked at each write and tick). The next file is opened at
// once and declares every topic known so far.
//
// Memory: samples are written as they come; the MCAP writer buffers the open chunk (up to
// chunk_bytes plus the one message that crosses it), its compressed copy, a 64 KiB output
// buffer, one message-index entry per message of the open chunk (16 B), and per file one
// chunk index per closed chunk (~100 B + 10 B per channel in it) for the summary. So:
// about 2 x (chunk_bytes + largest message) + 64 KiB + 150 B per chunk of the current file;
// a long run without rotation at one flush per second grows by ~13 MB per day.
//
// Errors: a failed write (disk full, file too large, I/O error) ends the recording: the
// file is closed as far as it can be (its descriptor; the summary cannot be written), every
// later write returns the same failure, and recording() is false. The failure names the
// file and the errno text; the file keeps what was flushed before it.
//
// Thread-safe: every method takes the recorder's mutex (DDS callbacks arrive on several
// vendor threads). A write or tick that flushes holds it during the fsync.
#include "common/core/result.hpp"
#include "common/mcap/mcap.hpp"
#include "services/logger/attempts.hpp"
#include "services/logger/idl_schema.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace ece::logger {

struct RecorderOptions {
  std::string output_dir = ".";
  std::string prefix = "ece";
  mcap::Compression compression = mcap::Compression::kZstd;
  std::uint64_t chunk_bytes = std::uint64_t(1) << 20;  // uncompressed bytes at which a chunk is closed
  std::int64_t flush_interval_ns = 1'000'000'000;      // > 0
  std::uint64_t rotate_bytes = 0;                      // 0: no rotation by size
  std::int64_t rotate_ns = 0;                          // 0: no rotation by time
  std::string domain;                                  // DDS domain, for the "process" metadata
};

// What the recorder knows about a topic before (or without) its first sample.
struct TopicInfo {
  std::string topic;
  std::string type;
  std::string qos;          // "sensor", "state", ...; a discovered topic: the reader's QoS
  bool discovered = false;  // not in the topic registry, found by discovery
};

// One received sample; the bytes are only read during write().
struct Sample {
  std::string_view topic;
  std::string_view type;
  const std::uint8_t* data = nullptr;  // encapsulation header + CDR body, exactly as received
  std::size_t size = 0;
  std::int64_t source_timestamp_ns = 0;  // the writer's; 0 when unknown
  std::int64_t log_time_ns = 0;          // when the logger received it
};

// The writer of a sample, as the bus names it; views valid during write().
struct SampleWriter {
  std::string_view guid;      // 32 hex digits (bus::guidToString); "" = unknown
  std::string_view vendor;    // "fastdds", "cyclonedds", ...
  std::int64_t sequence = 0;  // RTPS sequence number; 0 = unknown (the logger numbers it)
};

struct TopicCounts {
  std::string type;
  std::uint64_t messages = 0;  // written, this run
  std::uint64_t bytes = 0;
};

struct FileEvent {
  enum Kind { kOpened, kClosed } kind;
  std::string path;
  std::uint64_t messages = 0;  // kClosed: messages in the file
  std::string reason;          // kClosed: "rotate_mb", "rotate_s", "close", ...
};

class Recorder {
 public:
  using FileObserver = std::function<void(const FileEvent&)>;
  // `schemas` may be null: then no topic has a schema. `observer` (optional) hears every
  // file opened and closed, under the recorder's lock (it must not call the recorder).
  Recorder(RecorderOptions options, std::shared_ptr<const IdlSchemas> schemas, FileObserver observer = {});
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  ~Recorder();  // closes the file when close() was not called

  // Opens the first file, named by now_ns (UTC). Fails naming the file and the reason.
  Status start(std::int64_t now_ns);
  // Declares a topic: a channel in the current and every later file. A topic already
  // declared with the same type is fine (nothing changes); another type is refused.
  // With a protobuf schema it is a view channel (a Foxglove message the logger made from other
  // topics): topic.type is the message's full name ("foxglove.SceneUpdate") and the schema its
  // serialized FileDescriptorSet; a topic is either a view or a DDS topic, never both.
  Status addTopic(const TopicInfo& topic, std::vector<std::uint8_t> protobuf_schema = {});
  // Writes one sample (declaring its topic first if needed, with an empty qos), on its
  // writer's channel when `writer` names one. Refused (without stopping) when the sample's
  // type differs from its topic's; a disk error stops the recording.
  Status write(const Sample& sample, const SampleWriter& writer = {});
  // Flushes when flush_interval_ns has passed since the last flush and something was written
  // since; rotates when rotate_ns has passed since the file was opened.
  Status tick(std::int64_t now_ns);
  // Flushes now (chunk closed, fsync).
  Status flush();
  // Closes the file (summary, footer, fsync). Later writes are refused.
  Status close();

  bool recording() const;
  // The first disk error ("" while none).
  std::string failure() const;
  std::string currentPath() const;
  // Every file opened so far, in order.
  std::vector<std::string> files() const;
  // Per topic, every declared topic.
  std::map<std::string, TopicCounts> counts() const;
  // The file name for `now_ns` and a counter n (0: none): <dir>/<prefix>_<yyyymmdd-hhmmss>[_<n>].mcap
  static std::string fileName(const std::string& dir, const std::string& prefix, std::int64_t now_ns, int n);

 private:
  struct Topic {
    TopicInfo info;
    bool view = false;  // a protobuf view channel
    std::uint16_t channel_id = 0;
    std::uint16_t schema_id = 0;           // 0: none
    std::string schema_note;               // why there is none
    const idl::Type* wire_type = nullptr;  // for dropping the RTPS padding; null: keep it
    std::uint32_t sequence = 0;            // of the last writer-less sample written
    struct Writer {
      std::uint16_t channel_id = 0;
      std::string vendor;
      std::uint32_t sequence = 0;  // of its last sample written
    };
    std::map<std::string, Writer, std::less<>> writers;  // by GUID (found by string_view: no copy per sample)
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0;
  };

  Status openFile(std::int64_t now_ns);
  Status closeFile(const std::string& reason);
  Status rotate(std::int64_t now_ns, const std::string& reason);
  Status declare(Topic& t);  // schema + channels (the topic's and its writers') into the open file
  Status declareWriter(const Topic& t, const std::string& guid, const Topic::Writer& w);
  // The channel of `writer`'s samples of `t` (made at its first sample); null: the topic's.
  Result<Topic::Writer*> writerChannel(Topic& t, const SampleWriter& writer);
  Status fail(const Status& s);
  // A heartbeat of a (process, instance) not seen before: a Metadata record "process".
  Status noteProcess(const Topic& t, const mcap::Bytes& data, std::int64_t now_ns);
  // Execution events and held objects feed the grasp attempts.
  void noteAttempt(const Topic& t, const mcap::Bytes& data, std::int64_t now_ns);
  Status writeAttempts(const std::vector<Attempt>& attempts);
  Status addTopicLocked(const TopicInfo& topic, std::vector<std::uint8_t> protobuf_schema, Topic** out);

  mutable std::mutex mutex_;
  RecorderOptions options_;
  std::shared_ptr<const IdlSchemas> schemas_;
  FileObserver observer_;

  std::optional<mcap::Writer> writer_;
  std::string path_;
  std::vector<std::string> files_;
  std::int64_t run_start_ns_ = 0;
  std::int64_t file_start_ns_ = 0;
  std::int64_t last_flush_ns_ = 0;
  std::uint64_t file_messages_ = 0;
  std::set<std::uint16_t> file_schemas_;  // schema ids added to the open file
  bool dirty_ = false;                    // written since the last flush
  bool started_ = false;
  bool closed_ = false;
  std::string failure_;

  std::map<std::string, Topic, std::less<>> topics_;                   // found by string_view: no copy per sample
  std::vector<std::string> topic_order_;                               // declaration order
  std::uint32_t channels_ = 0;                                         // channel ids given so far (1, 2, ...)
  std::map<std::string, std::uint16_t> schema_ids_;                    // type -> schema id (0: none)
  std::map<std::string, std::vector<std::uint8_t>> protobuf_schemas_;  // view type -> FileDescriptorSet
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::string>> processes_;  // (process, instance)
  GraspAttempts attempts_;
};

}  // namespace ece::logger
