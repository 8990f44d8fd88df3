// ece-log: looks into the MCAP files the logger writes (and any MCAP file with omgidl + cdr
// channels, e.g. from rosbag2), repairs and labels them, and replays them over DDS.
//
//   ece-log info FILE                          topics, types, counts, time range, rates, chunks
//   ece-log cat FILE [--topic T ...] [--count N] [--max-array N]
//                                              one JSON line per message (run-time IDL codec;
//                                              protobuf channels through their own schema)
//   ece-log export FILE --topic T --csv [--out F] [--max-array N]
//                                              one CSV row per message, one column per leaf field
//   ece-log recover IN [OUT]                   a complete, indexed copy of a cut-off file
//   ece-log label FILE TEXT                    adds a Metadata record "label" (file rewritten)
//   ece-log replay FILE [--topic T ...] [--rate R] [--domain D]
//                                              republishes with the recorded timing (x R)
//
// Exit codes: 0 done, 1 failed (a damaged chunk, a write error), 2 bad input (usage, a file
// that is not MCAP, an unknown topic, a type we cannot decode).
#include "common/bus/participant.hpp"
#include "common/bus/qos.hpp"
#include "common/bus/topics.hpp"
#include "common/core/paths.hpp"
#include "common/core/result.hpp"
#include "common/core/utc.hpp"
#include "common/idl/dynamic.hpp"
#include "common/mcap/mcap.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/util/json_util.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

namespace {

using namespace ece;
namespace mc = ece::mcap;

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

// Failure with an exit code: bad input (2) or a failed operation (1).
struct Fail {
  int code;
  std::string why;
};

mc::Reader openReader(const std::string& path) {
  auto r = mc::Reader::open(path);
  if (!r) throw Fail{kExitUsage, r.error()};
  for (const auto& w : r->warnings()) std::cerr << "ece-log: " << path << ": " << w << "\n";
  return std::move(*r);
}

// The type name of a channel: what the logger wrote into its metadata, else its schema's name.
std::string typeOf(const mc::Reader& r, const mc::Channel& c) {
  if (auto it = c.metadata.find("type"); it != c.metadata.end() && !it->second.empty()) return it->second;
  if (auto s = r.schemas().find(c.schema_id); s != r.schemas().end()) return s->second.name;
  return "";
}

// Decoders per channel: the file's own omgidl schema first (the file describes itself), else
// the IDL installed with the tools; protobuf channels (the logger's Foxglove views) through
// the FileDescriptorSet of their schema.
class Decoders {
 public:
  explicit Decoders(const mc::Reader& r) : reader_(r) {}

  // One message as JSON; throws ece::Error when it does not decode (and Fail when the channel
  // has no usable schema). Protobuf: proto3 JSON (bytes fields base64, 64-bit integers as
  // strings), then arrays longer than max_array shortened as the IDL codec does.
  nlohmann::json decode(const mc::Channel& c, const mc::Message& m, std::size_t max_array) {
    if (c.message_encoding != "protobuf") return idl::decode(*find(c), m.data.data(), m.data.size(), max_array);
    const google::protobuf::Message& prototype = protobuf(c);
    std::unique_ptr<google::protobuf::Message> msg(prototype.New());
    if (!msg->ParseFromArray(m.data.data(), static_cast<int>(m.data.size())))
      throw ece::Error("not a valid " + prototype.GetTypeName() + " (protobuf)");
    std::string text;
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    if (!google::protobuf::util::MessageToJsonString(*msg, &text, o).ok())
      throw ece::Error("cannot print " + prototype.GetTypeName() + " as JSON");
    nlohmann::json j = nlohmann::json::parse(text);
    if (max_array > 0) shorten(j, max_array);
    return j;
  }

 private:
  static void shorten(nlohmann::json& j, std::size_t max_array) {
    if (j.is_array() && j.size() > max_array) {
      j = "<" + std::to_string(j.size()) + " elements>";
    } else if (j.is_structured()) {
      for (auto& x : j) shorten(x, max_array);
    }
  }

  const google::protobuf::Message& protobuf(const mc::Channel& c) {
    if (auto it = messages_.find(c.id); it != messages_.end()) return *it->second;
    const auto s = reader_.schemas().find(c.schema_id);
    if (s == reader_.schemas().end() || s->second.encoding != "protobuf")
      throw Fail{kExitUsage, "topic " + c.topic + ": a protobuf channel without a protobuf schema"};
    google::protobuf::FileDescriptorSet set;
    if (!set.ParseFromArray(s->second.data.data(), static_cast<int>(s->second.data.size())))
      throw Fail{kExitUsage, "topic " + c.topic + ": schema " + s->second.name + " is not a FileDescriptorSet"};
    auto pool = std::make_unique<google::protobuf::DescriptorPool>();
    for (const auto& f : set.file()) {
      if (!pool->BuildFile(f))
        throw Fail{kExitUsage, "topic " + c.topic + ": schema " + s->second.name + ": cannot build " + f.name()};
    }
    const google::protobuf::Descriptor* d = pool->FindMessageTypeByName(s->second.name);
    if (!d) throw Fail{kExitUsage, "topic " + c.topic + ": schema " + s->second.name + " does not define that message"};
    if (!factory_) factory_ = std::make_unique<google::protobuf::DynamicMessageFactory>();
    const google::protobuf::Message* prototype = factory_->GetPrototype(d);
    pools_.push_back(std::move(pool));
    return *(messages_[c.id] = prototype);
  }

  // The IDL type of a cdr channel: the file's omgidl schema, else the installed IDL.
  const idl::Type* find(const mc::Channel& c) {
    if (auto it = types_.find(c.id); it != types_.end()) return it->second;
    const std::string type = typeOf(reader_, c);
    const idl::Type* t = nullptr;
    if (auto s = reader_.schemas().find(c.schema_id); s != reader_.schemas().end() && s->second.encoding == "omgidl") {
      auto reg = std::make_unique<idl::TypeRegistry>();
      try {
        reg->parseText(std::string(s->second.data.begin(), s->second.data.end()), s->second.name + ".idl");
        t = reg->find(type);
      } catch (const std::exception& e) {
        std::cerr << "ece-log: schema " << s->second.id << " (" << s->second.name << "): " << e.what()
                  << "; using the installed IDL\n";
      }
      if (t) owned_.push_back(std::move(reg));
    }
    if (!t && !type.empty()) t = installed().find(type);
    if (!t) {
      throw Fail{kExitUsage, "topic " + c.topic + ": type '" + type + "' has no omgidl schema in the file and is not " +
                                 "in the installed IDL (" + dataPath("idl") + ")"};
    }
    return types_[c.id] = t;
  }

  static const idl::TypeRegistry& installed() {
    static auto reg = idl::TypeRegistry::fromDirectory(dataPath("idl"));
    return reg;
  }
  const mc::Reader& reader_;
  std::vector<std::unique_ptr<idl::TypeRegistry>> owned_;
  std::map<std::uint16_t, const idl::Type*> types_;
  // The factory's prototypes refer to the pools' descriptors: declared first, destroyed last.
  std::vector<std::unique_ptr<google::protobuf::DescriptorPool>> pools_;
  std::unique_ptr<google::protobuf::DynamicMessageFactory> factory_;
  std::map<std::uint16_t, const google::protobuf::Message*> messages_;
};

// Topics asked for must be in the file.
void checkTopics(const mc::Reader& r, const std::vector<std::string>& topics) {
  std::set<std::string> have;
  for (const auto& [id, c] : r.channels()) have.insert(c.topic);
  for (const auto& t : topics) {
    if (have.count(t)) continue;
    std::string list;
    for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
    throw Fail{kExitUsage, r.path() + ": no topic '" + t + "' (topics: " + (list.empty() ? "none" : list) + ")"};
  }
}

void forEach(mc::Reader& r, const std::vector<std::string>& topics, const mc::MessageCallback& cb) {
  mc::ReadOptions o;
  o.topics = topics;
  if (Status s = r.forEachMessage(cb, o); !s) throw Fail{kExitFailed, s.error()};
}

// ------------------------------------------------------------------------------------ info

int info(const std::string& path) {
  mc::Reader r = openReader(path);
  struct PerTopic {
    std::string type;
    std::uint64_t count = 0, first = 0, last = 0, bytes = 0;
  };
  std::map<std::string, PerTopic> topics;
  for (const auto& [id, c] : r.channels()) topics[c.topic].type = typeOf(r, c);
  forEach(r, {}, [&](const mc::Channel& c, const mc::Message& m) {
    PerTopic& t = topics[c.topic];
    if (t.count == 0 || m.log_time < t.first) t.first = m.log_time;
    t.last = std::max(t.last, m.log_time);
    ++t.count;
    t.bytes += m.data.size();
  });
  std::uint64_t first = 0, last = 0, total = 0;
  for (const auto& [name, t] : topics) {
    if (t.count == 0) continue;
    if (total == 0 || t.first < first) first = t.first;
    last = std::max(last, t.last);
    total += t.count;
  }
  std::cout << "file:        " << path
            << (r.truncated() ? "  (truncated: no summary; `ece-log recover` repairs it)" : "") << "\n";
  std::cout << "library:     " << r.header().library << (r.header().profile.empty() ? "" : ", profile ")
            << r.header().profile << "\n";
  std::string compression = r.chunkIndexes().empty() ? "" : r.chunkIndexes().front().compression;
  std::cout << "chunks:      " << r.chunkIndexes().size() << (compression.empty() ? "" : " (" + compression + ")")
            << "\n";
  std::cout << "messages:    " << total << "\n";
  if (total > 0) {
    std::cout << "start:       " << formatUtc(static_cast<std::int64_t>(first), true)
              << "\nend:         " << formatUtc(static_cast<std::int64_t>(last), true) << "\n";
    char duration[32];
    std::snprintf(duration, sizeof duration, "%.3f", static_cast<double>(last - first) * 1e-9);
    std::cout << "duration:    " << duration << " s\n";
  }
  std::cout << "topics:\n";
  for (const auto& [name, t] : topics) {
    const double span = t.count > 1 ? static_cast<double>(t.last - t.first) * 1e-9 : 0.0;
    char rate[32] = "-";
    if (span > 0) std::snprintf(rate, sizeof rate, "%.2f Hz", static_cast<double>(t.count - 1) / span);
    std::cout << "  " << name << "  " << (t.type.empty() ? "(no type)" : t.type) << "  " << t.count << " msgs  " << rate
              << "  " << t.bytes << " bytes\n";
  }
  for (const auto& m : r.metadata()) {
    std::cout << "metadata " << m.name << ":";
    for (const auto& [k, v] : m.metadata) std::cout << " " << k << "=" << v;
    std::cout << "\n";
  }
  return 0;
}

// ------------------------------------------------------------------------------------ cat

int cat(const std::string& path, const std::vector<std::string>& topics, long count, std::size_t max_array) {
  mc::Reader r = openReader(path);
  checkTopics(r, topics);
  Decoders decoders(r);
  long n = 0;
  forEach(r, topics, [&](const mc::Channel& c, const mc::Message& m) {
    if (count > 0 && n >= count) return;
    nlohmann::json line;
    line["topic"] = c.topic;
    line["log_time"] = m.log_time;
    line["publish_time"] = m.publish_time;
    line["sequence"] = m.sequence;
    try {
      line["value"] = decoders.decode(c, m, max_array);
    } catch (const ece::Error& e) {
      line["error"] = e.what();  // one undecodable sample does not hide the others
    }
    std::cout << line.dump() << "\n";
    ++n;
  });
  return 0;
}

// ------------------------------------------------------------------------------------ export

// Leaf fields of a decoded sample as (path, value): "pose.position.x", "q[3]".
void flatten(const nlohmann::json& v, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>* out) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) flatten(x, prefix.empty() ? k : prefix + "." + k, out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) flatten(v[i], prefix + "[" + std::to_string(i) + "]", out);
  } else if (v.is_string()) {
    out->emplace_back(prefix, v.get<std::string>());
  } else {
    out->emplace_back(prefix, v.dump());
  }
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

int exportCsv(const std::string& path, const std::string& topic, const std::string& out_path, std::size_t max_array) {
  mc::Reader r = openReader(path);
  checkTopics(r, {topic});
  Decoders decoders(r);
  // Two passes over the rows in memory would double the memory of a large log; the columns
  // are the first message's fields, and a later message with other fields (a longer
  // sequence) is an error naming it -- pass --max-array to fold long sequences.
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) throw Fail{kExitUsage, out_path + ": cannot create"};
  }
  std::ostream& out = out_path.empty() ? std::cout : file;
  std::vector<std::string> columns;
  std::uint64_t rows = 0;
  forEach(r, {topic}, [&](const mc::Channel& c, const mc::Message& m) {
    std::vector<std::pair<std::string, std::string>> fields;
    flatten(decoders.decode(c, m, max_array), "", &fields);
    if (columns.empty()) {
      out << "log_time,publish_time,sequence";
      for (const auto& [k, v] : fields) {
        columns.push_back(k);
        out << "," << csvField(k);
      }
      out << "\n";
    }
    bool same = fields.size() == columns.size();
    for (std::size_t i = 0; same && i < fields.size(); ++i) same = fields[i].first == columns[i];
    if (!same)
      throw Fail{kExitFailed, topic + ": message " + std::to_string(rows + 1) + " (sequence " +
                                  std::to_string(m.sequence) + ") has other fields than the first (" +
                                  std::to_string(fields.size()) + " against " + std::to_string(columns.size()) +
                                  "); pass --max-array to fold sequences"};
    out << m.log_time << "," << m.publish_time << "," << m.sequence;
    for (const auto& [k, v] : fields) out << "," << csvField(v);
    out << "\n";
    ++rows;
  });
  out.flush();
  if (!out) throw Fail{kExitFailed, (out_path.empty() ? std::string("stdout") : out_path) + ": write failed"};
  std::cerr << "ece-log: " << rows << " row(s) of " << topic << (out_path.empty() ? "" : " to " + out_path) << "\n";
  return 0;
}

// ------------------------------------------------------------------------------------ recover

int recoverFile(const std::string& in, std::string out) {
  if (out.empty()) {
    const std::filesystem::path p(in);
    out = (p.parent_path() / (p.stem().string() + ".recovered.mcap")).string();
  }
  auto rep = mc::recover(in, out);
  if (!rep) throw Fail{kExitUsage, rep.error()};
  nlohmann::json j;
  j["input"] = in;
  j["output"] = out;
  j["input_truncated"] = rep->input_truncated;
  j["messages_kept"] = rep->messages_kept;
  j["chunks_kept"] = rep->chunks_kept;
  j["chunks_dropped"] = rep->chunks_dropped;
  j["bytes_dropped"] = rep->bytes_dropped;
  j["problems"] = rep->problems;
  std::cout << j.dump() << "\n";
  return 0;
}

// ------------------------------------------------------------------------------------ label

// MCAP files are not appended to: the file is copied (mcap::recover, to FILE.label.tmp) with
// every record it had and one Metadata record more, then renamed over it.
int label(const std::string& path, const std::string& text) {
  if (text.empty()) throw Fail{kExitUsage, "label: the text is empty"};
  mc::Reader r = openReader(path);
  if (r.truncated()) throw Fail{kExitUsage, path + ": truncated; run `ece-log recover` first and label the copy"};
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  mc::RecoverOptions o;
  o.library = r.header().library;
  o.add_metadata.push_back(
      {"label",
       {{"text", text}, {"time", formatUtc(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count(), true)}}});
  const std::string tmp = path + ".label.tmp";
  auto rep = mc::recover(path, tmp, o);
  if (!rep) throw Fail{kExitFailed, rep.error()};
  if (!rep->problems.empty()) {  // a damaged chunk or attachment: the copy would lose it
    std::remove(tmp.c_str());
    throw Fail{kExitFailed, path + ": " + rep->problems.front() + "; not labelled (ece-log recover drops the damage)"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Fail{kExitFailed, path + ": cannot replace it with the labelled copy (" + ec.message() + ")"};
  }
  std::cerr << "ece-log: labelled " << path << ": " << text << "\n";
  return 0;
}

// ------------------------------------------------------------------------------------ replay

int replay(const std::string& path, const std::vector<std::string>& topics, double rate, int domain, double wait_s) {
  mc::Reader r = openReader(path);
  checkTopics(r, topics);
  bus::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "ece-log-replay";
  auto p = bus::createParticipant(po);
  std::map<std::uint16_t, std::unique_ptr<bus::RawWriter>> writers;
  // One writer per channel: the logger's file has a channel per original writer, so the
  // replay has as many writers as the run had. Channels of other encodings are not DDS samples.
  std::vector<std::string> replayed;
  for (const auto& [id, c] : r.channels()) {
    const bool listed = std::find(topics.begin(), topics.end(), c.topic) != topics.end();
    if (!topics.empty() && !listed) continue;
    if (c.message_encoding != "cdr") {
      // The logger's Foxglove views (protobuf) are made again from their source topics.
      if (listed)
        throw Fail{kExitUsage, "topic " + c.topic + ": message encoding '" + c.message_encoding +
                                   "' is not a DDS sample (views are made again by the logger from their sources)"};
      continue;
    }
    replayed.push_back(c.topic);
    const std::string type = typeOf(r, c);
    if (type.empty()) throw Fail{kExitUsage, "topic " + c.topic + ": the file names no type for it"};
    // The registry's QoS for its topics (state topics stay transient local for late joiners),
    // reliable keep-all otherwise: a replay should lose nothing either.
    bus::Qos qos{bus::Reliability::kReliable, bus::Durability::kVolatile, bus::History::kKeepLast, 1000};
    if (const auto* spec = bus::findTopic(c.topic)) qos = bus::qosFor(spec->qos);
    writers[id] = p->createWriter(c.topic, type, qos);
  }
  if (wait_s > 0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (std::chrono::steady_clock::now() < end) {
      bool all = true;
      for (const auto& [id, w] : writers) all = all && w->matchedReaders() > 0;
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // A writer that has matched a reader is not yet known to that reader (a volatile Cyclone
    // reader drops samples of a writer it has not discovered): give discovery a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  }
  std::uint64_t first = 0, n = 0, refused = 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (replayed.empty()) throw Fail{kExitUsage, path + ": no DDS topic (cdr channel) to replay"};
  forEach(r, replayed, [&](const mc::Channel& c, const mc::Message& m) {
    if (n == 0) first = m.log_time;
    if (rate > 0 && m.log_time > first) {
      std::this_thread::sleep_until(
          t0 + std::chrono::duration<double>(static_cast<double>(m.log_time - first) * 1e-9 / rate));
    }
    if (!writers.at(c.id)->write(m.data.data(), m.data.size())) ++refused;
    ++n;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // reliable writers: acknowledgements
  const std::size_t topic_count = std::set<std::string>(replayed.begin(), replayed.end()).size();
  std::cerr << "ece-log: replayed " << n << " message(s) on " << topic_count << " topic(s) on domain " << p->domainId()
            << (refused ? ", " + std::to_string(refused) + " refused by the vendor" : "") << "\n";
  return refused ? kExitFailed : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ece-log: MCAP logs of the ECE system -- inspect, export, repair, label, replay"};
  app.require_subcommand(1);
  std::string file, out, text, topic;
  std::vector<std::string> topics;
  long count = 0;
  std::size_t max_array = 0;
  bool csv = false;
  double rate = 1.0, wait_s = 2.0;
  int domain = -1;

  auto* info_cmd = app.add_subcommand("info", "topics, types, counts, time range and rates");
  info_cmd->add_option("file", file)->required();
  auto* cat_cmd = app.add_subcommand("cat", "messages as JSON lines");
  cat_cmd->add_option("file", file)->required();
  cat_cmd->add_option("--topic", topics, "only these topics (repeatable)");
  cat_cmd->add_option("--count", count, "at most N messages")->check(CLI::NonNegativeNumber);
  cat_cmd->add_option("--max-array", max_array, "print longer sequences as \"<N elements>\"");
  auto* export_cmd = app.add_subcommand("export", "one topic as CSV");
  export_cmd->add_option("file", file)->required();
  export_cmd->add_option("--topic", topic, "the topic")->required();
  export_cmd->add_flag("--csv", csv, "CSV (the only format)")->required();
  export_cmd->add_option("--out", out, "output file (default: stdout)");
  export_cmd->add_option("--max-array", max_array, "fold longer sequences into one \"<N elements>\" column");
  auto* recover_cmd = app.add_subcommand("recover", "a complete, indexed copy of a cut-off file");
  recover_cmd->add_option("in", file)->required();
  recover_cmd->add_option("out", out, "default: IN's name with .recovered.mcap");
  auto* label_cmd = app.add_subcommand("label", "add a free-text label (a Metadata record \"label\")");
  label_cmd->add_option("file", file)->required();
  label_cmd->add_option("text", text)->required();
  auto* replay_cmd = app.add_subcommand("replay", "republish the messages over DDS with their recorded timing");
  replay_cmd->add_option("file", file)->required();
  replay_cmd->add_option("--topic", topics, "only these topics (repeatable)");
  replay_cmd->add_option("--rate", rate, "speed factor (default 1; 0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  replay_cmd->add_option("--domain", domain, "DDS domain (default: $ECE_DOMAIN_ID, $ROS_DOMAIN_ID, 0)");
  replay_cmd->add_option("--wait", wait_s, "seconds to wait for readers first (default 2)")
      ->check(CLI::NonNegativeNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
  try {
    if (info_cmd->parsed()) return info(file);
    if (cat_cmd->parsed()) return cat(file, topics, count, max_array);
    if (export_cmd->parsed()) return exportCsv(file, topic, out, max_array);
    if (recover_cmd->parsed()) return recoverFile(file, out);
    if (label_cmd->parsed()) return label(file, text);
    if (replay_cmd->parsed()) return replay(file, topics, rate, domain, wait_s);
  } catch (const Fail& f) {
    std::cerr << "ece-log: " << f.why << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "ece-log: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitUsage;
}
