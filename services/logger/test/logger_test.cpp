// The logger's domain library: the Recorder's files read back by ece::mcap::Reader (bytes,
// sequence numbers, times, channels, schemas), the omgidl schema texts parsed alone,
// flush/kill -9, rotation by size and time, disk errors, and the configuration.
#include "common/idl/dynamic.hpp"
#include "common/mcap/mcap.hpp"
#include "services/logger/idl_schema.hpp"
#include "services/logger/logger_config.hpp"
#include "services/logger/recorder.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>

namespace {

namespace fs = std::filesystem;
namespace mcap = ece::mcap;
using ece::logger::IdlSchemas;
using ece::logger::Recorder;
using ece::logger::RecorderOptions;
using ece::logger::Sample;

const std::string kIdlDir = std::string(ECE_SOURCE_DIR) + "/idl";

std::shared_ptr<const IdlSchemas> schemas() {
  static auto s = std::make_shared<const IdlSchemas>(IdlSchemas::fromDirectory(kIdlDir).value());
  return s;
}

const ece::idl::TypeRegistry& registry() {
  static auto r = ece::idl::TypeRegistry::fromDirectory(kIdlDir);
  return r;
}

std::string freshDir(const std::string& name) {
  const auto dir = fs::path(testing::TempDir()) / ("logger_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// 2024-01-02 03:04:05 UTC.
std::int64_t t0() {
  std::tm tm{};
  tm.tm_year = 124;
  tm.tm_mon = 0;
  tm.tm_mday = 2;
  tm.tm_hour = 3;
  tm.tm_min = 4;
  tm.tm_sec = 5;
  return static_cast<std::int64_t>(timegm(&tm)) * 1'000'000'000;
}

// A real sample of `type` (random values), as the bus would have put it on the wire.
std::vector<std::uint8_t> sampleOf(const std::string& type, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto* t = registry().find(type);
  EXPECT_NE(t, nullptr) << type;
  return ece::idl::encode(*t, ece::idl::randomValue(*t, rng));
}

struct Read {
  std::string topic;
  mcap::Message message;
};

std::vector<Read> readAll(const std::string& path, std::string* error = nullptr) {
  std::vector<Read> out;
  auto r = mcap::Reader::open(path);
  if (!r) {
    if (error) *error = r.error();
    return out;
  }
  ece::Status s = r->forEachMessage([&](const mcap::Channel& c, const mcap::Message& m) {
    out.push_back({c.topic, m});
  });
  if (!s && error) *error = s.error();
  return out;
}

// Structural equality of two types (names, kinds, members, bounds), recursively.
bool sameType(const ece::idl::Type* a, const ece::idl::Type* b, int depth = 0) {
  if (!a || !b) return a == b;
  if (depth > 64) return true;
  if (a->kind != b->kind || a->name != b->name || a->bound != b->bound || a->enumerators != b->enumerators ||
      a->members.size() != b->members.size())
    return false;
  for (std::size_t i = 0; i < a->members.size(); ++i) {
    if (a->members[i].name != b->members[i].name || !sameType(a->members[i].type, b->members[i].type, depth + 1))
      return false;
  }
  return sameType(a->element, b->element, depth + 1);
}

// ---------------------------------------------------------------------------------------
// Schemas

TEST(IdlSchemas, EveryTypeHasATextThatParsesAloneAndDefinesTheSameType) {
  const auto names = registry().structNames();
  ASSERT_GT(names.size(), 40u);
  for (const auto& name : names) {
    const auto text = schemas()->schemaText(name);
    ASSERT_TRUE(text.has_value()) << name << ": " << schemas()->why(name);
    EXPECT_EQ(text->find("#include"), std::string::npos) << name;
    ece::idl::TypeRegistry alone;
    ASSERT_NO_THROW(alone.parseText(*text, "<schema>", "/nonexistent")) << name;
    EXPECT_TRUE(sameType(alone.find(name), registry().find(name))) << name;
  }
}

TEST(IdlSchemas, FilesInDependencyOrderEachOnce) {
  EXPECT_EQ(schemas()->filesOf("ece::msg::EceGraph"), (std::vector<std::string>{"Common.idl", "EceGraph.idl"}));
  EXPECT_EQ(schemas()->filesOf("ece::msg::ExecutionEvent"),
            (std::vector<std::string>{"Common.idl", "Planning.idl", "Grasp.idl", "Execution.idl"}));
  EXPECT_EQ(schemas()->filesOf("sensor_msgs::msg::dds_::PointCloud2_"), (std::vector<std::string>{"ros2.idl"}));
  const auto text = *schemas()->schemaText("ece::msg::Heartbeat");
  EXPECT_LT(text.find("// ---- Common.idl ----"), text.find("// ---- Health.idl ----"));
  EXPECT_NE(text.find("@final struct Heartbeat"), std::string::npos);
  EXPECT_EQ(text.find("#ifndef"), std::string::npos);
}

TEST(IdlSchemas, UnknownTypeHasNoneAndSaysWhy) {
  EXPECT_FALSE(schemas()->schemaText("acme::Thing").has_value());
  EXPECT_NE(schemas()->why("acme::Thing").find("'acme::Thing' is not defined in the IDL"), std::string::npos);
  EXPECT_EQ(schemas()->why("ece::msg::Heartbeat"), "");
}

TEST(IdlSchemas, MissingIncludeIsAnErrorNamingTheFile) {
  const auto dir = freshDir("bad_idl");
  std::ofstream(dir + "/A.idl") << "#include \"Missing.idl\"\nmodule a { @final struct X { int32 v; }; };\n";
  auto s = IdlSchemas::fromDirectory(dir);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("A.idl: includes 'Missing.idl'"), std::string::npos) << s.error();
  EXPECT_FALSE(IdlSchemas::fromDirectory(dir + "/nope"));
}

TEST(IdlSampleSize, IsTheEncodedLengthWhateverPaddingFollows) {
  std::mt19937_64 rng(11);
  for (const auto& name : registry().structNames()) {
    const auto* t = registry().find(name);
    for (int k = 0; k < 3; ++k) {
      auto bytes = ece::idl::encode(*t, ece::idl::randomValue(*t, rng));
      const std::size_t n = bytes.size();
      auto size = ece::idl::sampleSize(*t, bytes.data(), bytes.size());
      ASSERT_TRUE(size) << name << ": " << size.error();
      EXPECT_EQ(*size, n) << name;
      bytes.insert(bytes.end(), {0xAB, 0xCD, 0xEF});
      size = ece::idl::sampleSize(*t, bytes.data(), bytes.size());
      ASSERT_TRUE(size) << name;
      EXPECT_EQ(*size, n) << name;
    }
  }
  const auto* hb = registry().find("ece::msg::Heartbeat");
  const std::vector<std::uint8_t> cut{0, 1, 0, 0, 1, 0};
  EXPECT_FALSE(ece::idl::sampleSize(*hb, cut.data(), cut.size()));
}

// ---------------------------------------------------------------------------------------
// Recorder

RecorderOptions optionsIn(const std::string& dir) {
  RecorderOptions o;
  o.output_dir = dir;
  o.prefix = "run";
  return o;
}

TEST(Recorder, FileNamesAreUtcWithACounter) {
  EXPECT_EQ(Recorder::fileName("/tmp/x", "ece", t0(), 0), "/tmp/x/ece_20240102-030405.mcap");
  EXPECT_EQ(Recorder::fileName("/tmp/x", "ece", t0() + 999'999'999, 3), "/tmp/x/ece_20240102-030405_3.mcap");
  // A name that exists is never overwritten: the next counter is taken.
  const auto dir = freshDir("names");
  std::ofstream(Recorder::fileName(dir, "run", t0(), 0)) << "keep me";
  Recorder rec(optionsIn(dir), schemas());
  ASSERT_TRUE(rec.start(t0()));
  EXPECT_EQ(rec.currentPath(), Recorder::fileName(dir, "run", t0(), 1));
  ASSERT_TRUE(rec.close());
  std::ifstream in(Recorder::fileName(dir, "run", t0(), 0));
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "keep me");
}

TEST(Recorder, TwoTopicsReadBackWithBytesSequencesTimesChannelsAndSchemas) {
  const auto dir = freshDir("two_topics");
  Recorder rec(optionsIn(dir), schemas());
  ASSERT_TRUE(rec.start(t0()));
  ASSERT_TRUE(rec.addTopic({"ece/heartbeat", "ece::msg::Heartbeat", "sensor", false}));
  ASSERT_TRUE(rec.addTopic({"ece/ece_graph", "ece::msg::EceGraph", "state", false}));
  ASSERT_TRUE(rec.addTopic({"acme/thing", "acme::Thing", "best_effort volatile keep_all", true}));
  ASSERT_TRUE(rec.addTopic({"ece/heartbeat", "ece::msg::Heartbeat", "sensor", false}));  // again: no change
  EXPECT_FALSE(rec.addTopic({"ece/heartbeat", "ece::msg::Health", "sensor", false}));    // another type

  struct Sent {
    std::string topic;
    std::vector<std::uint8_t> bytes;
    std::int64_t source_ns, log_ns;
  };
  std::vector<Sent> sent;
  for (int i = 0; i < 30; ++i) {
    const bool hb = i % 3 != 2;
    Sent s{hb ? "ece/heartbeat" : "ece/ece_graph", sampleOf(hb ? "ece::msg::Heartbeat" : "ece::msg::EceGraph", i),
           i % 5 == 0 ? 0 : t0() + i * 1'000'000, t0() + i * 1'000'000 + 50'000};
    sent.push_back(s);
    ASSERT_TRUE(rec.write({s.topic, hb ? "ece::msg::Heartbeat" : "ece::msg::EceGraph", s.bytes.data(), s.bytes.size(),
                           s.source_ns, s.log_ns}));
  }
  const std::vector<std::uint8_t> raw{0, 1, 0, 0, 42, 0, 0, 0};
  ASSERT_TRUE(rec.write({"acme/thing", "acme::Thing", raw.data(), raw.size(), 0, t0() + 31'000'000}));
  // A sample whose type is not its topic's is refused; recording goes on.
  EXPECT_FALSE(rec.write({"ece/heartbeat", "ece::msg::Health", raw.data(), raw.size(), 0, t0() + 32'000'000}));
  EXPECT_TRUE(rec.recording());
  ASSERT_TRUE(rec.close());
  EXPECT_FALSE(rec.recording());
  EXPECT_FALSE(rec.write({"acme/thing", "acme::Thing", raw.data(), raw.size(), 0, t0()}));

  const auto counts = rec.counts();
  EXPECT_EQ(counts.at("ece/heartbeat").messages, 20u);
  EXPECT_EQ(counts.at("ece/ece_graph").messages, 10u);
  EXPECT_EQ(counts.at("acme/thing").messages, 1u);

  auto r = mcap::Reader::open(rec.currentPath());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  EXPECT_EQ(r->header().library, "ece_logger");
  ASSERT_EQ(r->channels().size(), 3u);
  std::map<std::string, mcap::Channel> by_topic;
  for (const auto& [id, c] : r->channels()) by_topic[c.topic] = c;
  const auto& hb = by_topic.at("ece/heartbeat");
  EXPECT_EQ(hb.message_encoding, "cdr");
  EXPECT_EQ(hb.metadata.at("type"), "ece::msg::Heartbeat");
  EXPECT_EQ(hb.metadata.at("qos"), "sensor");
  EXPECT_EQ(hb.metadata.count("discovered"), 0u);
  EXPECT_EQ(hb.metadata.count("schema"), 0u);
  const auto& schema = r->schemas().at(hb.schema_id);
  EXPECT_EQ(schema.name, "ece::msg::Heartbeat");
  EXPECT_EQ(schema.encoding, "omgidl");
  const std::string text(schema.data.begin(), schema.data.end());
  EXPECT_EQ(text, *schemas()->schemaText("ece::msg::Heartbeat"));
  {
    // The schema in the file, alone, defines the type.
    ece::idl::TypeRegistry alone;
    alone.parseText(text, "<from the file>", "/nonexistent");
    EXPECT_TRUE(sameType(alone.find("ece::msg::Heartbeat"), registry().find("ece::msg::Heartbeat")));
  }
  const auto& graph = by_topic.at("ece/ece_graph");
  EXPECT_NE(graph.schema_id, hb.schema_id);
  EXPECT_EQ(r->schemas().at(graph.schema_id).name, "ece::msg::EceGraph");
  EXPECT_EQ(graph.metadata.at("qos"), "state");
  const auto& thing = by_topic.at("acme/thing");
  EXPECT_EQ(thing.schema_id, 0);
  EXPECT_EQ(thing.message_encoding, "cdr");
  EXPECT_EQ(thing.metadata.at("discovered"), "true");
  EXPECT_EQ(thing.metadata.at("qos"), "best_effort volatile keep_all");
  EXPECT_NE(thing.metadata.at("schema").find("'acme::Thing' is not defined in the IDL"), std::string::npos);
  ASSERT_GE(r->metadata().size(), 1u);
  EXPECT_EQ(r->metadata()[0].name, "ece_logger");
  // Then one "process" record per random heartbeat's (process, instance): at most 20.
  EXPECT_LE(r->metadata().size(), 21u);
  for (std::size_t i = 1; i < r->metadata().size(); ++i) EXPECT_EQ(r->metadata()[i].name, "process");
  EXPECT_EQ(r->metadata()[0].metadata.at("file_index"), "0");
  EXPECT_EQ(r->metadata()[0].metadata.at("run_start_utc"), "2024-01-02T03:04:05Z");

  std::vector<Read> got;
  ASSERT_TRUE(r->forEachMessage([&](const mcap::Channel& c, const mcap::Message& m) { got.push_back({c.topic, m}); }));
  ASSERT_EQ(got.size(), sent.size() + 1);
  std::map<std::string, std::uint32_t> seq;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].topic, sent[i].topic) << i;
    EXPECT_EQ(got[i].message.data, sent[i].bytes) << i;
    EXPECT_EQ(got[i].message.sequence, ++seq[sent[i].topic]) << i;
    EXPECT_EQ(got[i].message.log_time, std::uint64_t(sent[i].log_ns)) << i;
    EXPECT_EQ(got[i].message.publish_time, std::uint64_t(sent[i].source_ns ? sent[i].source_ns : sent[i].log_ns)) << i;
  }
  EXPECT_EQ(got.back().topic, "acme/thing");
  EXPECT_EQ(got.back().message.data, raw);
  EXPECT_EQ(got.back().message.sequence, 1u);
  ASSERT_TRUE(r->statistics());
  EXPECT_EQ(r->statistics()->message_count, 31u);
}

// The file as a kill -9 leaves it: a copy of what is on disk at that moment.
std::string snapshot(const std::string& path, const std::string& name) {
  const auto copy = fs::path(path).parent_path() / name;
  fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

// Two writers on one topic: each gets its own channel (metadata writer_guid, writer_vendor),
// its messages carry the writer's RTPS sequence number, so a gap shows a sample that never
// arrived; samples that name no writer stay on the topic's channel, numbered by the logger.
// A rotated file declares the writers' channels again with the same ids.
TEST(Recorder, EachWriterHasAChannelAndItsSequenceNumbersShowGaps) {
  const auto dir = freshDir("writers");
  auto o = optionsIn(dir);
  o.rotate_bytes = 1;  // a new file after every sample
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));
  ASSERT_TRUE(rec.addTopic({"ece/heartbeat", "ece::msg::Heartbeat", "sensor", false}));
  const std::string a(32, 'a'), b = "0110f00dbeef0000000001c1000001c3";
  const auto hb = sampleOf("ece::msg::Heartbeat", 1);
  auto write = [&](const ece::logger::SampleWriter& w, int i) {
    ASSERT_TRUE(rec.write({"ece/heartbeat", "ece::msg::Heartbeat", hb.data(), hb.size(), 0, t0() + i}, w));
  };
  write({a, "fastdds", 1}, 1);
  write({b, "cyclonedds", 7}, 2);
  write({a, "fastdds", 2}, 3);
  write({a, "fastdds", 4}, 4);  // 3 never arrived
  write({"", "", 0}, 5);        // no writer named
  write({b, "cyclonedds", 8}, 6);
  const auto files = rec.files();
  ASSERT_TRUE(rec.close());
  EXPECT_EQ(rec.counts().at("ece/heartbeat").messages, 6u);

  std::map<std::string, std::vector<std::uint32_t>> by_writer;  // guid -> sequences, over all files
  std::map<std::string, std::uint16_t> channel_of;
  for (const auto& f : files) {
    auto r = mcap::Reader::open(f);
    ASSERT_TRUE(r) << r.error();
    // Every file declares the topic's channel and every writer seen before it was opened.
    ASSERT_TRUE(r->forEachMessage([&](const mcap::Channel& c, const mcap::Message& m) {
      const auto g = c.metadata.find("writer_guid");
      const std::string guid = g == c.metadata.end() ? "" : g->second;
      by_writer[guid].push_back(m.sequence);
      EXPECT_EQ(c.topic, "ece/heartbeat");
      EXPECT_EQ(c.metadata.at("type"), "ece::msg::Heartbeat");
      if (!guid.empty()) {
        EXPECT_EQ(c.metadata.at("writer_vendor"), guid == a ? "fastdds" : "cyclonedds");
      }
      if (channel_of.count(guid)) {
        EXPECT_EQ(channel_of[guid], c.id) << "the same id in every file";
      }
      channel_of[guid] = c.id;
    }));
  }
  EXPECT_EQ(by_writer[a], (std::vector<std::uint32_t>{1, 2, 4}));
  EXPECT_EQ(by_writer[b], (std::vector<std::uint32_t>{7, 8}));
  EXPECT_EQ(by_writer[""], (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(channel_of.size(), 3u);
  auto last = mcap::Reader::open(files.back());
  ASSERT_TRUE(last);
  EXPECT_EQ(last->channels().size(), 3u);
}

TEST(Recorder, TickFlushesAtTheIntervalSoACutFileKeepsEverythingBeforeIt) {
  const auto dir = freshDir("flush");
  RecorderOptions o = optionsIn(dir);
  o.flush_interval_ns = 1'000'000'000;
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));
  const auto bytes = sampleOf("ece::msg::Heartbeat", 1);
  auto put = [&](int i) {
    return rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t0() + i * 10'000'000});
  };
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(put(i));
  ASSERT_TRUE(rec.tick(t0() + 500'000'000));  // not due yet
  EXPECT_TRUE(readAll(snapshot(rec.currentPath(), "cut0.mcap")).empty());
  ASSERT_TRUE(rec.tick(t0() + 1'000'000'000));  // due: flushed
  for (int i = 10; i < 15; ++i) ASSERT_TRUE(put(i));
  const auto cut = snapshot(rec.currentPath(), "cut1.mcap");
  std::string error;
  const auto got = readAll(cut, &error);
  ASSERT_EQ(got.size(), 10u) << error;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(got[i].message.sequence, std::uint32_t(i + 1));
  auto r = mcap::Reader::open(cut);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->truncated());
  auto rep = mcap::recover(cut, dir + "/recovered.mcap");
  ASSERT_TRUE(rep) << rep.error();
  EXPECT_EQ(rep->messages_kept, 10u);
  ASSERT_TRUE(rec.close());
  EXPECT_EQ(readAll(rec.currentPath()).size(), 15u);
}

TEST(Recorder, RotationBySizeMakesSeveralFilesWithoutLossOrDuplicate) {
  const auto dir = freshDir("rotate_size");
  RecorderOptions o = optionsIn(dir);
  o.compression = mcap::Compression::kNone;
  o.chunk_bytes = 4096;
  o.rotate_bytes = 16384;
  std::vector<ece::logger::FileEvent> events;
  Recorder rec(o, schemas(), [&](const ece::logger::FileEvent& e) { events.push_back(e); });
  ASSERT_TRUE(rec.start(t0()));
  ASSERT_TRUE(rec.addTopic({"ece/task/order", "ece::msg::TaskOrder", "command", false}));
  const int n = 3000;
  std::vector<std::vector<std::uint8_t>> sent;
  for (int i = 0; i < n; ++i) {
    // (Not heartbeats: each random one would be a new process, a metadata record per file.)
    const bool order = i % 2 == 0;
    sent.push_back(sampleOf(order ? "ece::msg::TaskOrder" : "ece::msg::TaskStatus", 1000 + i));
    ASSERT_TRUE(
        rec.write({order ? "ece/task/order" : "ece/task/status", order ? "ece::msg::TaskOrder" : "ece::msg::TaskStatus",
                   sent.back().data(), sent.back().size(), t0() + i, t0() + i * 1000}));
  }
  ASSERT_TRUE(rec.close());
  const auto files = rec.files();
  ASSERT_GT(files.size(), 2u);
  std::vector<Read> all;
  for (std::size_t f = 0; f < files.size(); ++f) {
    auto r = mcap::Reader::open(files[f]);
    ASSERT_TRUE(r) << r.error();
    EXPECT_FALSE(r->truncated()) << files[f];
    EXPECT_EQ(r->channels().size(), 2u) << "every file defines every topic: " << files[f];
    EXPECT_EQ(r->metadata().at(0).metadata.at("file_index"), std::to_string(f));
    EXPECT_EQ(r->metadata().at(0).metadata.at("previous_file"),
              f == 0 ? "" : fs::path(files[f - 1]).filename().string());
    // Rotated once the file on disk reached rotate_bytes; it grows by closed chunks and the
    // writer's 64 KiB output buffer, so it ends up at most that and the summary larger.
    if (f + 1 < files.size()) {
      EXPECT_GE(fs::file_size(files[f]), o.rotate_bytes) << files[f];
      EXPECT_LT(fs::file_size(files[f]), o.rotate_bytes + 2 * o.chunk_bytes + 65536 + 8192) << files[f];
    }
    const auto got = readAll(files[f]);
    EXPECT_FALSE(got.empty()) << files[f];
    all.insert(all.end(), got.begin(), got.end());
  }
  ASSERT_EQ(all.size(), std::size_t(n));
  std::map<std::string, std::uint32_t> seq;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(all[i].message.data, sent[i]) << i;
    EXPECT_EQ(all[i].message.sequence, ++seq[all[i].topic]) << i;  // goes on across files
  }
  int opened = 0, closed = 0;
  for (const auto& e : events) (e.kind == ece::logger::FileEvent::kOpened ? opened : closed)++;
  EXPECT_EQ(opened, int(files.size()));
  EXPECT_EQ(closed, int(files.size()));
  EXPECT_EQ(events.back().reason, "close");
}

// Each process seen on ece/heartbeat gets one Metadata record "process" (name, instance,
// vendor, domain, first seen), in every file of the run.
TEST(Recorder, EveryProcessSeenIsAMetadataRecordInEveryFile) {
  const auto dir = freshDir("processes");
  RecorderOptions o = optionsIn(dir);
  o.domain = "42";
  o.rotate_ns = 4'000'000'000;
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));
  const auto* hb = registry().find("ece::msg::Heartbeat");
  ASSERT_NE(hb, nullptr);
  auto beat = [&](const std::string& process, const std::string& instance, const std::string& vendor, int k) {
    const auto data = ece::idl::encode(
        *hb, nlohmann::json{{"process", process}, {"instance", instance}, {"vendor", vendor}, {"sequence_number", k}});
    ASSERT_TRUE(rec.write({"ece/heartbeat", "ece::msg::Heartbeat", data.data(), data.size(), 0, t0() + k}));
  };
  beat("perception", "p-1", "cyclonedds", 1);
  beat("perception", "p-1", "cyclonedds", 2);  // the same process again: no new record
  beat("task_manager", "t-1", "fastdds", 3);
  ASSERT_TRUE(rec.flush());
  // A second file (rotation) names both again.
  const auto data = sampleOf("ece::msg::TaskOrder", 7);
  ASSERT_TRUE(rec.write({"ece/task/order", "ece::msg::TaskOrder", data.data(), data.size(), 0, t0() + 5'000'000'000}));
  ASSERT_TRUE(rec.close());
  auto check = [&](const std::string& path) {
    auto r = mcap::Reader::open(path);
    ASSERT_TRUE(r) << r.error();
    std::vector<std::map<std::string, std::string>> procs;
    for (const auto& m : r->metadata())
      if (m.name == "process") procs.push_back(m.metadata);
    ASSERT_EQ(procs.size(), 2u) << path;
    EXPECT_EQ(procs[0].at("process"), "perception");
    EXPECT_EQ(procs[0].at("instance"), "p-1");
    EXPECT_EQ(procs[0].at("vendor"), "cyclonedds");
    EXPECT_EQ(procs[0].at("domain"), "42");
    EXPECT_EQ(procs[0].at("first_seen_utc"), "2024-01-02T03:04:05Z");
    EXPECT_EQ(procs[1].at("process"), "task_manager");
  };
  ASSERT_EQ(rec.files().size(), 2u);
  check(rec.files()[0]);
  check(rec.files()[1]);
}

TEST(Recorder, RotationByTime) {
  const auto dir = freshDir("rotate_time");
  RecorderOptions o = optionsIn(dir);
  o.rotate_ns = 10'000'000'000;
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));
  const auto bytes = sampleOf("ece::msg::Heartbeat", 3);
  auto put = [&](std::int64_t t) {
    return rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t});
  };
  ASSERT_TRUE(put(t0() + 1'000'000'000));
  ASSERT_TRUE(put(t0() + 9'000'000'000));
  ASSERT_TRUE(put(t0() + 10'500'000'000));  // a new file first, named by this time
  ASSERT_TRUE(rec.tick(t0() + 15'000'000'000));
  ASSERT_TRUE(rec.tick(t0() + 21'000'000'000));  // idle: the tick rotates too
  ASSERT_TRUE(rec.close());
  const auto files = rec.files();
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[1], Recorder::fileName(dir, "run", t0() + 10'500'000'000, 0));
  EXPECT_EQ(files[2], Recorder::fileName(dir, "run", t0() + 21'000'000'000, 0));
  EXPECT_EQ(readAll(files[0]).size(), 2u);
  EXPECT_EQ(readAll(files[1]).size(), 1u);
  EXPECT_EQ(readAll(files[2]).size(), 0u);
  ASSERT_EQ(readAll(files[1]).at(0).message.sequence, 3u);
}

TEST(Recorder, AFolderThatDisappearsStopsTheRecordingWithAClearError) {
  const auto dir = freshDir("vanishing") + "/out";
  RecorderOptions o = optionsIn(dir);
  o.rotate_ns = 1'000'000'000;
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));  // makes the folder
  const auto bytes = sampleOf("ece::msg::Heartbeat", 4);
  ASSERT_TRUE(rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t0() + 1}));
  const std::string first = rec.currentPath();
  // Moved away (the open file goes with it), then the rotation's new file cannot be made.
  fs::rename(dir, dir + "_moved");
  const auto s =
      rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t0() + 2'000'000'000});
  ASSERT_FALSE(s);
  const std::string next = Recorder::fileName(dir, "run", t0() + 2'000'000'000, 0);
  EXPECT_NE(s.error().find(next + ": cannot create (No such file or directory)"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("recording stopped"), std::string::npos) << s.error();
  EXPECT_FALSE(rec.recording());
  EXPECT_EQ(rec.failure(), s.error());
  EXPECT_EQ(rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t0() + 3}).error(),
            s.error());
  EXPECT_EQ(rec.tick(t0() + 5'000'000'000).error(), s.error());
  EXPECT_FALSE(rec.close());
  // The first file was closed whole before the rotation failed.
  const auto moved = dir + "_moved/" + fs::path(first).filename().string();
  auto r = mcap::Reader::open(moved);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->truncated());
  EXPECT_EQ(readAll(moved).size(), 1u);
}

TEST(Recorder, AWriteErrorEndsTheFileAndNamesItWithTheErrno) {
  // The file size limit makes write() fail with EFBIG mid-file, as a full disk does with
  // ENOSPC; SIGXFSZ would kill the process otherwise.
  const auto dir = freshDir("write_error");
  RecorderOptions o = optionsIn(dir);
  o.compression = mcap::Compression::kNone;
  o.chunk_bytes = 4096;
  Recorder rec(o, schemas());
  ASSERT_TRUE(rec.start(t0()));
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit limit = old_limit;
  limit.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  const auto bytes = sampleOf("ece::msg::TaskOrder", 5);
  ece::Status s = ece::Status::ok();
  std::uint64_t written = 0, flushed = 0;
  for (int i = 0; i < 100000 && s; ++i) {
    s = rec.write({"ece/task/order", "ece::msg::TaskOrder", bytes.data(), bytes.size(), 0, t0() + i});
    if (s) ++written;
    if (s && i % 10 == 9) {
      s = rec.flush();
      if (s) flushed = written;
    }
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find(rec.currentPath() + ": write failed (File too large)"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("recording stopped"), std::string::npos);
  EXPECT_FALSE(rec.recording());
  EXPECT_FALSE(rec.close());
  // What was flushed before the error is in the file.
  auto r = mcap::Reader::open(rec.currentPath());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->truncated());
  const auto got = readAll(rec.currentPath());
  EXPECT_GE(got.size(), flushed);
  EXPECT_LE(got.size(), written);
  EXPECT_GT(flushed, 0u);
}

TEST(Recorder, StartFailsNamingTheFolder) {
  const auto dir = freshDir("start_error");
  std::ofstream(dir + "/file") << "x";
  Recorder rec(optionsIn(dir + "/file/sub"), schemas());
  const auto s = rec.start(t0());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find(dir + "/file/sub: cannot create the output folder"), std::string::npos) << s.error();
  EXPECT_FALSE(rec.recording());
}

TEST(Recorder, TheRtpsPaddingOfKnownTypesIsDroppedEverythingElseKept) {
  const auto dir = freshDir("padding");
  Recorder rec(optionsIn(dir), schemas());
  ASSERT_TRUE(rec.start(t0()));
  // What a Cyclone writer's payload looks like: the sample, then uninitialized bytes up to a
  // multiple of 4.
  std::vector<std::uint8_t> serialized;
  for (std::uint64_t seed = 7; serialized.size() % 4 == 0; ++seed) serialized = sampleOf("ece::msg::TaskOrder", seed);
  auto padded = serialized;
  while (padded.size() % 4 != 0) padded.push_back(0x5A);
  // Only when the sample really ends before the padding: a sample of a type we do not know,
  // one that does not decode, and 4 or more trailing bytes are kept as received.
  const std::vector<std::uint8_t> unknown{0, 1, 0, 0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<std::uint8_t> broken{0, 1, 0, 0, 0xFF, 0xFF, 0xFF, 0x7F};
  auto long_tail = serialized;
  long_tail.insert(long_tail.end(), {1, 2, 3, 4, 5});
  ASSERT_TRUE(rec.write({"ece/task/order", "ece::msg::TaskOrder", padded.data(), padded.size(), 0, t0() + 1}));
  ASSERT_TRUE(rec.write({"acme/thing", "acme::Thing", unknown.data(), unknown.size(), 0, t0() + 2}));
  ASSERT_TRUE(rec.write({"ece/task/order", "ece::msg::TaskOrder", broken.data(), broken.size(), 0, t0() + 3}));
  ASSERT_TRUE(rec.write({"ece/task/order", "ece::msg::TaskOrder", long_tail.data(), long_tail.size(), 0, t0() + 4}));
  ASSERT_TRUE(rec.close());
  const auto got = readAll(rec.currentPath());
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].message.data, serialized);
  EXPECT_EQ(got[1].message.data, unknown);
  EXPECT_EQ(got[2].message.data, broken);
  EXPECT_EQ(got[3].message.data, long_tail);
}

TEST(Recorder, WithoutSchemasEveryChannelSaysWhy) {
  const auto dir = freshDir("no_schemas");
  Recorder rec(optionsIn(dir), nullptr);
  ASSERT_TRUE(rec.start(t0()));
  const auto bytes = sampleOf("ece::msg::Heartbeat", 6);
  ASSERT_TRUE(rec.write({"ece/heartbeat", "ece::msg::Heartbeat", bytes.data(), bytes.size(), 0, t0()}));
  ASSERT_TRUE(rec.close());
  auto r = mcap::Reader::open(rec.currentPath());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->channels().size(), 1u);
  EXPECT_EQ(r->channels().begin()->second.schema_id, 0);
  EXPECT_NE(r->channels().begin()->second.metadata.at("schema").find("no IDL was loaded"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Configuration

ece::Result<ece::logger::LoggerConfig> parse(const std::string& yaml) {
  return ece::logger::parseLoggerConfig(YAML::Load(yaml), "logger.yaml");
}

TEST(LoggerConfig, DefaultsAndTheShippedFileAgree) {
  auto d = parse("");
  ASSERT_TRUE(d) << d.error();
  auto shipped = ece::logger::parseLoggerConfig(
      YAML::LoadFile(std::string(ECE_SOURCE_DIR) + "/services/logger/config/logger.yaml"), "logger.yaml");
  ASSERT_TRUE(shipped) << shipped.error();
  for (const auto* c : {&*d, &*shipped}) {
    EXPECT_EQ(c->output_dir, ".");
    EXPECT_EQ(c->prefix, "ece");
    EXPECT_EQ(c->compression, "zstd");
    EXPECT_EQ(c->chunk_mb, 1.0);
    EXPECT_EQ(c->flush_interval_s, 1.0);
    EXPECT_EQ(c->rotate_mb, 0.0);
    EXPECT_EQ(c->rotate_s, 0.0);
    EXPECT_TRUE(c->topics.empty());
    EXPECT_EQ(c->discover_s, 1.0);
    EXPECT_TRUE(c->views);
    EXPECT_EQ(c->stop_drain_s, 5.0);
    EXPECT_EQ(c->live_port, 8765);
    EXPECT_EQ(c->live_host, "127.0.0.1");  // the live view is not opened to the network unless asked
    EXPECT_EQ(c->live_queue_mb, 64.0);
  }
  // The shipped file draws the demo's robot and camera; the defaults have neither.
  EXPECT_FALSE(d->has_robot);
  EXPECT_TRUE(d->frames.empty());
  EXPECT_TRUE(shipped->has_robot);
  ASSERT_EQ(shipped->frames.count("camera_depth_optical_frame"), 1u);
  EXPECT_DOUBLE_EQ(shipped->frames.at("camera_depth_optical_frame").translation().z(), 1.15);
  const auto o = ece::logger::toRecorderOptions(*d);
  EXPECT_EQ(o.chunk_bytes, 1u << 20);
  EXPECT_EQ(o.flush_interval_ns, 1'000'000'000);
  EXPECT_EQ(o.rotate_bytes, 0u);
  EXPECT_EQ(o.compression, mcap::Compression::kZstd);
}

TEST(LoggerConfig, ValuesAreRead) {
  auto c = parse(
      "output_dir: /var/log/ece\nprefix: cell\ncompression: lz4\nchunk_mb: 0.5\nflush_interval_s: 0.25\n"
      "rotate_mb: 100\nrotate_s: 3600\ntopics: [ece/heartbeat, ece/health]\ndiscover_s: 0\n");
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->topics, (std::vector<std::string>{"ece/heartbeat", "ece/health"}));
  EXPECT_TRUE(ece::logger::wanted(*c, "ece/health"));
  EXPECT_FALSE(ece::logger::wanted(*c, "ece/points"));
  const auto o = ece::logger::toRecorderOptions(*c);
  EXPECT_EQ(o.output_dir, "/var/log/ece");
  EXPECT_EQ(o.prefix, "cell");
  EXPECT_EQ(o.compression, mcap::Compression::kLz4);
  EXPECT_EQ(o.chunk_bytes, 1u << 19);
  EXPECT_EQ(o.flush_interval_ns, 250'000'000);
  EXPECT_EQ(o.rotate_bytes, 100u << 20);
  EXPECT_EQ(o.rotate_ns, 3600'000'000'000);
  EXPECT_EQ(ece::logger::toRecorderOptions(*parse("compression: none")).compression, mcap::Compression::kNone);
  EXPECT_TRUE(ece::logger::wanted(*parse("topics: []"), "ece/points"));
}

TEST(LoggerConfig, BadValuesAreRefusedNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"chunk_mb: -1", "logger.yaml: chunk_mb must be > 0 and <= 1024, got -1"},
      {"chunk_mb: 0", "logger.yaml: chunk_mb must be > 0"},
      {"chunk_mb: 4096", "logger.yaml: chunk_mb must be > 0 and <= 1024, got 4096"},
      {"chunk_mb: big", "logger.yaml: chunk_mb: expected a number, got 'big'"},
      {"flush_interval_s: 0", "logger.yaml: flush_interval_s must be >= 0.001"},
      {"flush_interval_s: .nan", "logger.yaml: flush_interval_s: expected a finite number"},
      {"rotate_mb: -5", "logger.yaml: rotate_mb must be >= 0"},
      {"rotate_s: soon", "logger.yaml: rotate_s: expected a number, got 'soon'"},
      {"rotate_s: -1", "logger.yaml: rotate_s must be >= 0"},
      {"discover_s: -1", "logger.yaml: discover_s must be >= 0"},
      {"compression: gzip", "logger.yaml: compression: expected zstd, lz4 or none, got 'gzip'"},
      {"output_dir: ''", "logger.yaml: output_dir must not be empty"},
      {"output_dir: [a]", "logger.yaml: output_dir: expected a string, got a sequence"},
      {"prefix: a/b", "logger.yaml: prefix must be a file name without '/', got 'a/b'"},
      {"prefix: ''", "logger.yaml: prefix must not be empty"},
      {"topics: ece/points", "logger.yaml: topics: expected a list of strings, got 'ece/points'"},
      {"topics: [a, a]", "logger.yaml: topics[1]: 'a' is listed twice"},
      {"topics: [a, '']", "logger.yaml: topics[1] must not be empty"},
      {"topics: [a, [b]]", "logger.yaml: topics[1]: expected a string, got a sequence"},
      {"flush_interval: 1", "logger.yaml: flush_interval: unknown key"},
      {"stop_drain_s: -1", "logger.yaml: stop_drain_s must be >= 0 and <= 3600, got -1"},
      {"live_port: 70000", "logger.yaml: live_port must be >= 0 and <= 65535 (0: no live view), got 70000"},
      {"live_port: -1", "logger.yaml: live_port must be >= 0"},
      {"live_host: ''", "logger.yaml: live_host must not be empty"},
      {"live_queue_mb: 0", "logger.yaml: live_queue_mb must be > 0"},
      {"views: maybe", "logger.yaml: views: expected"},
      {"frames: {cam: [1, 2]}", "logger.yaml: frames.cam: expected {xyz"},
      {"frames: {cam: {xyz: [0, 0, 1], look_at: [0, 0, 1]}}", "logger.yaml: frames.cam.look_at: equals xyz"},
      {"frames: [cam]", "logger.yaml: frames: expected a map"},
      {"[1, 2]", "logger.yaml: the document must be a map"},
  };
  for (const auto& [yaml, message] : cases) {
    auto c = parse(yaml);
    ASSERT_FALSE(c) << yaml;
    EXPECT_EQ(c.error().rfind(message, 0), 0u) << yaml << " -> " << c.error();
  }
}

}  // namespace
