#include "services/logger/recorder.hpp"

#include "common/core/utc.hpp"

#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <set>

namespace ece::logger {

namespace {

// The file-name stamp: yyyymmdd-hhmmss, UTC.
std::string fileStamp(std::int64_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns >= 0 ? ns / 1'000'000'000 : 0);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(path, ec));
}

std::uint64_t ns(std::int64_t t) { return t > 0 ? static_cast<std::uint64_t>(t) : 0; }

}  // namespace

Recorder::Recorder(RecorderOptions options, std::shared_ptr<const IdlSchemas> schemas, FileObserver observer)
    : options_(std::move(options)), schemas_(std::move(schemas)), observer_(std::move(observer)) {}

Recorder::~Recorder() {
  std::lock_guard lock(mutex_);
  if (writer_) (void)closeFile("close");
}

std::string Recorder::fileName(const std::string& dir, const std::string& prefix, std::int64_t now_ns, int n) {
  std::string name = prefix + "_" + fileStamp(now_ns);
  if (n > 0) name += "_" + std::to_string(n);
  return (std::filesystem::path(dir) / (name + ".mcap")).string();
}

Status Recorder::start(std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (started_) return Status::fail("recorder: already started");
  started_ = true;
  run_start_ns_ = now_ns;
  if (options_.flush_interval_ns <= 0) return fail(Status::fail("recorder: flush interval must be > 0"));
  if (options_.chunk_bytes == 0) return fail(Status::fail("recorder: chunk size must be > 0"));
  // The folder is made at start; one that disappears later is an error (at the next file).
  std::error_code ec;
  std::filesystem::create_directories(options_.output_dir, ec);
  if (ec) return fail(Status::fail(options_.output_dir + ": cannot create the output folder (" + ec.message() + ")"));
  return openFile(now_ns);
}

Status Recorder::fail(const Status& s) {
  if (failure_.empty()) {
    failure_ = s.error() + "; recording stopped";
    if (writer_) {
      // The writer refuses everything after a disk error; destroying it closes the
      // descriptor. What was flushed stays readable (ece::mcap::Reader, ece::mcap::recover).
      writer_.reset();
      if (observer_) observer_({FileEvent::kClosed, path_, file_messages_, "error: " + s.error()});
    }
  }
  return Status::fail(failure_);
}

Status Recorder::openFile(std::int64_t now_ns) {
  std::string path;
  for (int n = 0; n < 100000; ++n) {
    path = fileName(options_.output_dir, options_.prefix, now_ns, n);
    if (!exists(path)) break;
  }
  mcap::WriterOptions wo;
  wo.library = "ece_logger";
  wo.compression = options_.compression;
  wo.chunk_size = options_.chunk_bytes;
  auto w = mcap::Writer::open(path, wo);
  if (!w) return fail(Status::fail(w.error()));
  writer_.emplace(std::move(*w));
  const std::string previous = files_.empty() ? "" : std::filesystem::path(files_.back()).filename().string();
  path_ = path;
  files_.push_back(path);
  file_start_ns_ = now_ns;
  last_flush_ns_ = now_ns;
  file_messages_ = 0;
  file_schemas_.clear();
  dirty_ = false;
  if (observer_) observer_({FileEvent::kOpened, path_, 0, ""});
  Status s = writer_->addMetadata("ece_logger", {{"run_start_utc", formatUtc(run_start_ns_)},
                                                 {"file_index", std::to_string(files_.size() - 1)},
                                                 {"previous_file", previous}});
  if (!s) return fail(s);
  for (const auto& name : topic_order_) {
    if (!(s = declare(topics_.at(name)))) return fail(s);
  }
  // Every file names every process seen in the run, so that one file alone says who ran.
  for (const auto& [key, record] : processes_) {
    if (!(s = writer_->addMetadata("process", record))) return fail(s);
  }
  return Status::ok();
}

Status Recorder::noteProcess(const Topic& t, const mcap::Bytes& data, std::int64_t now_ns) {
  // Decision: "the configuration of each process seen" is what its heartbeats announce --
  // process name, instance, vendor, version -- plus the domain the logger records and when it was
  // first seen; one Metadata record "process" per (process, instance).
  if (t.info.type != "ece::msg::Heartbeat" || !t.wire_type) return Status::ok();
  nlohmann::json hb;
  try {
    hb = idl::decode(*t.wire_type, data.data(), data.size());
  } catch (const std::exception&) {
    return Status::ok();  // an undecodable heartbeat is still recorded as it came
  }
  const std::string process = hb.value("process", "");
  const std::string instance = hb.value("instance", "");
  // Bounded: a run has a handful of processes; past kMaxProcesses (a flood of made-up
  // heartbeats) no more records are added.
  constexpr std::size_t kMaxProcesses = 256;
  if (process.empty() || processes_.count({process, instance}) || processes_.size() >= kMaxProcesses)
    return Status::ok();
  std::map<std::string, std::string> record{{"process", process},
                                            {"instance", instance},
                                            {"vendor", hb.value("vendor", "")},
                                            {"version", hb.value("version", "")},
                                            {"topic", t.info.topic},
                                            {"first_seen_utc", formatUtc(now_ns)}};
  if (!options_.domain.empty()) record["domain"] = options_.domain;
  processes_[{process, instance}] = record;
  return writer_->addMetadata("process", record);
}

void Recorder::noteAttempt(const Topic& t, const mcap::Bytes& data, std::int64_t now_ns) {
  const bool event = t.info.type == "ece::msg::ExecutionEvent", held = t.info.type == "ece::msg::HeldObjects",
             task = t.info.type == "ece::msg::TaskStatus";
  if ((!event && !held && !task) || !t.wire_type) return;
  nlohmann::json j;
  try {
    j = idl::decode(*t.wire_type, data.data(), data.size());
  } catch (const std::exception&) {
    return;  // recorded as it came, not counted
  }
  if (event) {
    attempts_.onExecutionEvent(j, now_ns);
  } else if (held) {
    attempts_.onHeldObjects(j, now_ns);
  } else {
    attempts_.onTaskStatus(j);
  }
}

Status Recorder::writeAttempts(const std::vector<Attempt>& attempts) {
  for (const Attempt& a : attempts) {
    if (Status s = writer_->addMetadata("grasp_attempt", a.record()); !s) return s;
    dirty_ = true;
  }
  return Status::ok();
}

Status Recorder::declare(Topic& t) {
  if (t.schema_id != 0 && file_schemas_.insert(t.schema_id).second) {
    mcap::Schema schema;
    schema.id = t.schema_id;
    schema.name = t.info.type;
    if (auto pb = protobuf_schemas_.find(t.info.type); pb != protobuf_schemas_.end()) {
      schema.encoding = "protobuf";
      schema.data = pb->second;
    } else {
      schema.encoding = "omgidl";
      schema.data = mcap::toBytes(*schemas_->schemaText(t.info.type));
    }
    if (Status s = writer_->addSchema(schema); !s) return s;
  }
  mcap::Channel c;
  c.id = t.channel_id;
  c.schema_id = t.schema_id;
  c.topic = t.info.topic;
  if (t.view) {
    c.message_encoding = "protobuf";
    c.metadata["view"] = "true";
    return writer_->addChannel(c);
  }
  c.message_encoding = "cdr";
  c.metadata["type"] = t.info.type;
  c.metadata["qos"] = t.info.qos;
  if (t.info.discovered) c.metadata["discovered"] = "true";
  if (t.schema_id == 0) c.metadata["schema"] = t.schema_note + "; messages are CDR without a schema";
  if (Status s = writer_->addChannel(c); !s) return s;
  for (const auto& [guid, w] : t.writers) {
    if (Status s = declareWriter(t, guid, w); !s) return s;
  }
  return Status::ok();
}

Status Recorder::declareWriter(const Topic& t, const std::string& guid, const Topic::Writer& w) {
  mcap::Channel c;
  c.id = w.channel_id;
  c.schema_id = t.schema_id;
  c.topic = t.info.topic;
  c.message_encoding = "cdr";
  c.metadata["type"] = t.info.type;
  c.metadata["qos"] = t.info.qos;
  if (t.info.discovered) c.metadata["discovered"] = "true";
  if (t.schema_id == 0) c.metadata["schema"] = t.schema_note + "; messages are CDR without a schema";
  c.metadata["writer_guid"] = guid;
  c.metadata["writer_vendor"] = w.vendor;
  return writer_->addChannel(c);
}

Result<Recorder::Topic::Writer*> Recorder::writerChannel(Topic& t, const SampleWriter& writer) {
  using R = Result<Topic::Writer*>;
  if (writer.guid.empty() || t.view) return R::ok(nullptr);
  if (auto it = t.writers.find(writer.guid); it != t.writers.end()) return R::ok(&it->second);
  constexpr std::size_t kMaxWritersPerTopic = 256;
  if (t.writers.size() >= kMaxWritersPerTopic || channels_ >= 0xFFFF || !mcap::isUtf8(writer.guid) ||
      !mcap::isUtf8(writer.vendor))
    return R::ok(nullptr);
  std::string guid(writer.guid);
  const Topic::Writer w{static_cast<std::uint16_t>(++channels_), std::string(writer.vendor), 0};
  if (Status s = declareWriter(t, guid, w); !s) return R::fail(s.error());
  return R::ok(&t.writers.emplace(std::move(guid), w).first->second);
}

Status Recorder::addTopicLocked(const TopicInfo& info, std::vector<std::uint8_t> protobuf_schema, Topic** out) {
  if (auto it = topics_.find(info.topic); it != topics_.end()) {
    if (it->second.view != !protobuf_schema.empty()) {
      return Status::fail(info.topic + ": is " + (it->second.view ? "a view channel" : "a DDS topic") + ", not also " +
                          (it->second.view ? "a DDS topic" : "a view channel"));
    }
    if (it->second.info.type != info.type) {
      return Status::fail(info.topic + ": type '" + info.type + "' differs from the topic's '" + it->second.info.type +
                          "' (one channel, one type)");
    }
    if (out) *out = &it->second;
    return Status::ok();
  }
  if (info.topic.empty()) return Status::fail("topic: empty name");
  if (!mcap::isUtf8(info.topic)) return Status::fail("topic name is not valid UTF-8 (MCAP strings are UTF-8)");
  if (!mcap::isUtf8(info.type)) return Status::fail(info.topic + ": type name is not valid UTF-8");
  if (!mcap::isUtf8(info.qos)) return Status::fail(info.topic + ": qos is not valid UTF-8");
  if (channels_ >= 0xFFFF) return Status::fail(info.topic + ": more than 65535 channels (MCAP channel ids)");
  Topic t;
  t.info = info;
  t.view = !protobuf_schema.empty();
  t.channel_id = static_cast<std::uint16_t>(++channels_);
  if (auto sid = schema_ids_.find(info.type); sid != schema_ids_.end()) {
    t.schema_id = sid->second;
  } else if (t.view || (schemas_ && schemas_->schemaText(info.type))) {
    if (t.view) protobuf_schemas_[info.type] = std::move(protobuf_schema);
    std::uint16_t next = 1;
    for (const auto& [type, id] : schema_ids_) next = std::max<std::uint16_t>(next, std::uint16_t(id + 1));
    t.schema_id = next;
    schema_ids_[info.type] = next;
  } else {
    schema_ids_[info.type] = 0;
  }
  if (schemas_ && !t.view) t.wire_type = schemas_->type(info.type);
  if (t.schema_id == 0) {
    t.schema_note = schemas_ ? schemas_->why(info.type) : "type '" + info.type + "': no IDL was loaded";
  }
  auto [it, inserted] = topics_.emplace(info.topic, std::move(t));
  topic_order_.push_back(info.topic);
  if (writer_) {
    if (Status s = declare(it->second); !s) return fail(s);
  }
  if (out) *out = &it->second;
  return Status::ok();
}

Status Recorder::addTopic(const TopicInfo& topic, std::vector<std::uint8_t> protobuf_schema) {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) return Status::fail(failure_);
  return addTopicLocked(topic, std::move(protobuf_schema), nullptr);
}

Status Recorder::closeFile(const std::string& reason) {
  if (!writer_) return Status::ok();
  Status s = writer_->close();
  writer_.reset();
  if (!s) return fail(s);
  if (observer_) observer_({FileEvent::kClosed, path_, file_messages_, reason});
  return Status::ok();
}

Status Recorder::rotate(std::int64_t now_ns, const std::string& reason) {
  if (Status s = closeFile(reason); !s) return s;
  return openFile(now_ns);
}

Status Recorder::write(const Sample& sample, const SampleWriter& writer) {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) return Status::fail(failure_);
  if (closed_) return Status::fail("recorder: closed");
  if (!writer_) return Status::fail("recorder: not started");
  if (options_.rotate_ns > 0 && sample.log_time_ns - file_start_ns_ >= options_.rotate_ns) {
    if (Status s = rotate(sample.log_time_ns, "rotate_s"); !s) return s;
  }
  Topic* t = nullptr;
  if (auto it = topics_.find(sample.topic); it != topics_.end() && it->second.info.type == sample.type) {
    t = &it->second;  // declared before (also the view channels)
  } else if (Status s = addTopicLocked({std::string(sample.topic), std::string(sample.type), "", false}, {}, &t); !s) {
    return s;
  }
  const Result<Topic::Writer*> w = writerChannel(*t, writer);
  if (!w) return fail(w.status());
  // A writer's RTPS sequence number (its low 32 bits) is the publisher's counter; without
  // one (unknown, or the topic's channel) the logger counts.
  std::uint32_t* counter = *w ? &(*w)->sequence : &t->sequence;
  mcap::Message m;
  m.channel_id = *w ? (*w)->channel_id : t->channel_id;
  m.sequence = *w && writer.sequence > 0 ? static_cast<std::uint32_t>(writer.sequence) : *counter + 1;
  m.log_time = ns(sample.log_time_ns);
  m.publish_time = sample.source_timestamp_ns > 0 ? ns(sample.source_timestamp_ns) : m.log_time;
  std::size_t size = sample.size;
  if (t->wire_type) {
    const auto used = idl::sampleSize(*t->wire_type, sample.data, sample.size);
    if (used && sample.size - *used < 4) size = *used;
  }
  m.data.assign(sample.data, sample.data + size);
  if (Status s = writer_->write(m); !s) return fail(s);
  if (Status s = noteProcess(*t, m.data, sample.log_time_ns); !s) return fail(s);
  noteAttempt(*t, m.data, sample.log_time_ns);
  *counter = m.sequence;
  ++t->messages;
  t->bytes += size;
  ++file_messages_;
  dirty_ = true;
  if (options_.rotate_bytes > 0) {
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && static_cast<std::uint64_t>(st.st_size) >= options_.rotate_bytes) {
      return rotate(sample.log_time_ns, "rotate_mb");
    }
  }
  return Status::ok();
}

Status Recorder::tick(std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) return Status::fail(failure_);
  if (!writer_) return Status::ok();
  if (options_.rotate_ns > 0 && now_ns - file_start_ns_ >= options_.rotate_ns) return rotate(now_ns, "rotate_s");
  if (Status s = writeAttempts(attempts_.due(now_ns)); !s) return fail(s);
  if (dirty_ && now_ns - last_flush_ns_ >= options_.flush_interval_ns) {
    if (Status s = writer_->flush(); !s) return fail(s);
    dirty_ = false;
    last_flush_ns_ = now_ns;
  }
  return Status::ok();
}

Status Recorder::flush() {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) return Status::fail(failure_);
  if (!writer_) return Status::ok();
  if (Status s = writer_->flush(); !s) return fail(s);
  dirty_ = false;
  return Status::ok();
}

Status Recorder::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  if (!failure_.empty()) return Status::fail(failure_);
  // Every attempt still settling is written now, with what was seen of it.
  if (writer_) {
    if (Status s = writeAttempts(attempts_.finish(std::numeric_limits<std::int64_t>::max())); !s) return fail(s);
  }
  return closeFile("close");
}

bool Recorder::recording() const {
  std::lock_guard lock(mutex_);
  return writer_.has_value() && failure_.empty() && !closed_;
}

std::string Recorder::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

std::string Recorder::currentPath() const {
  std::lock_guard lock(mutex_);
  return path_;
}

std::vector<std::string> Recorder::files() const {
  std::lock_guard lock(mutex_);
  return files_;
}

std::map<std::string, TopicCounts> Recorder::counts() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, TopicCounts> out;
  for (const auto& [name, t] : topics_) out[name] = {t.info.type, t.messages, t.bytes};
  return out;
}

}  // namespace ece::logger
