// The ece-log tool (ECE_LOG_BIN) on MCAP files written here with ece::mcap and real CDR from
// the run-time IDL codec: info, cat (through the file's own omgidl schema), export --csv,
// label (a Metadata record, every message kept), recover of a cut file, and bad input with
// exit code 2 and a message naming what is wrong.
#include "common/foxglove/schema.hpp"
#include "common/idl/dynamic.hpp"
#include "common/mcap/mcap.hpp"
#include "foxglove/SceneUpdate.pb.h"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

namespace mc = ece::mcap;

struct ToolRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

ToolRun run(const std::string& args) {
  const std::string cmd = std::string(ECE_LOG_BIN) + " " + args + " 2>&1";
  ToolRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const ece::idl::TypeRegistry& idl() {
  static auto reg = ece::idl::TypeRegistry::fromDirectory(std::string(ECE_SOURCE_DIR) + "/idl");
  return reg;
}

std::string tempDir() {
  const auto d = std::filesystem::temp_directory_path() / ("ece_log_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

// 30 orders and 50 heartbeats, 0.1 s / 0.05 s apart, in small chunks; the order type's
// schema is the text of idl/Task.idl and the files it includes (what a reader needs).
std::string writeFixture(const std::string& path, std::uint64_t chunk_size = 4096) {
  auto w = mc::Writer::open(
      path,
      {.profile = "", .library = "ece_log_test", .compression = mc::Compression::kZstd, .chunk_size = chunk_size});
  EXPECT_TRUE(w) << w.error();
  std::string schema;
  for (const char* f : {"Common.idl", "Task.idl"}) {
    std::ifstream in(std::string(ECE_SOURCE_DIR) + "/idl/" + f);
    std::stringstream ss;
    ss << in.rdbuf();
    for (std::string line; std::getline(ss, line);)
      if (line.rfind("#include", 0) != 0) schema += line + "\n";
  }
  EXPECT_TRUE(w->addSchema({1, "ece::msg::TaskOrder", "omgidl", mc::toBytes(schema)}));
  EXPECT_TRUE(w->addChannel({.id = 1,
                             .schema_id = 1,
                             .topic = "ece/task/order",
                             .message_encoding = "cdr",
                             .metadata = {{"type", "ece::msg::TaskOrder"}}}));
  // No schema for the heartbeats: ece-log falls back to the installed IDL.
  EXPECT_TRUE(w->addChannel({.id = 2,
                             .schema_id = 0,
                             .topic = "ece/heartbeat",
                             .message_encoding = "cdr",
                             .metadata = {{"type", "ece::msg::Heartbeat"}}}));
  const std::uint64_t t0 = 1766000000ULL * 1000000000ULL;
  for (std::uint32_t i = 0; i < 50; ++i) {
    if (i < 30) {
      const auto cdr = ece::idl::encode(
          *idl().find("ece::msg::TaskOrder"),
          nlohmann::json{{"order_id", "o-" + std::to_string(i)}, {"object_type", "ball, red"}, {"count", i}});
      EXPECT_TRUE(w->write({1, i, t0 + i * 100000000ULL, t0 + i * 100000000ULL, cdr}));
    }
    const auto hb =
        ece::idl::encode(*idl().find("ece::msg::Heartbeat"),
                         nlohmann::json{{"process", "perception"}, {"sequence_number", i}, {"uptime", 0.05 * i}});
    EXPECT_TRUE(w->write({2, i, t0 + i * 50000000ULL, t0 + i * 50000000ULL, hb}));
  }
  EXPECT_TRUE(w->close());
  return path;
}

TEST(EceLog, InfoListsTopicsTypesCountsAndRates) {
  const std::string f = writeFixture(tempDir() + "/info.mcap");
  const ToolRun r = run("info " + f);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("messages:    80"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ece/task/order  ece::msg::TaskOrder  30 msgs  10.00 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ece/heartbeat  ece::msg::Heartbeat  50 msgs  20.00 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duration:    2.900 s"), std::string::npos) << r.out;
}

TEST(EceLog, CatDecodesEveryMessageWithTheFilesSchemaOrTheInstalledIdl) {
  const std::string f = writeFixture(tempDir() + "/cat.mcap");
  const ToolRun r = run("cat " + f + " --topic ece/task/order");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["topic"], "ece/task/order");
    EXPECT_EQ(j["sequence"], n);
    EXPECT_EQ(j["value"]["order_id"], "o-" + std::to_string(n));
    EXPECT_EQ(j["value"]["count"], n);
  }
  EXPECT_EQ(n, 30);
  const ToolRun hb = run("cat " + f + " --topic ece/heartbeat --count 3");
  ASSERT_EQ(hb.code, 0) << hb.out;
  EXPECT_EQ(std::count(hb.out.begin(), hb.out.end(), '\n'), 3);
  EXPECT_NE(hb.out.find("\"process\":\"perception\""), std::string::npos) << hb.out;
}

// The logger's Foxglove views are protobuf channels: cat and export decode them through the
// FileDescriptorSet in the file (no .proto files needed), and replay leaves them out.
TEST(EceLog, ProtobufViewChannelsDecodeThroughTheirOwnSchema) {
  const std::string path = tempDir() + "/views.mcap";
  {
    auto w = mc::Writer::open(path, {.profile = "", .library = "ece_log_test"});
    ASSERT_TRUE(w) << w.error();
    ASSERT_TRUE(w->addSchema({1, "foxglove.SceneUpdate", "protobuf",
                              ece::foxglove::fileDescriptorSet(foxglove::SceneUpdate::descriptor())}));
    ASSERT_TRUE(
        w->addChannel({.id = 1, .schema_id = 1, .topic = "foxglove/ece_graph", .message_encoding = "protobuf"}));
    for (std::uint32_t i = 0; i < 3; ++i) {
      foxglove::SceneUpdate u;
      auto* e = u.add_entities();
      e->set_id("ece_graph");
      e->mutable_timestamp()->set_seconds(1766000000 + i);
      for (std::uint32_t k = 0; k < 3; ++k) e->add_cubes()->mutable_size()->set_x(0.1 * (k + 1) + i);
      const std::string data = u.SerializeAsString();
      ASSERT_TRUE(w->write({1, i + 1, 1000 + i, 1000 + i, mc::Bytes(data.begin(), data.end())}));
    }
    ASSERT_TRUE(w->addChannel({.id = 2, .schema_id = 1, .topic = "foxglove/bad", .message_encoding = "protobuf"}));
    ASSERT_TRUE(w->write({2, 1, 2000, 2000, mc::Bytes{0xff, 0xff, 0xff}}));  // not a SceneUpdate
    ASSERT_TRUE(w->close());
  }
  ToolRun r = run("cat " + path);
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> got;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') got.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(got.size(), 4u) << r.out;
  const auto& e = got[2]["value"]["entities"][0];
  EXPECT_EQ(e["id"], "ece_graph");
  EXPECT_EQ(e["timestamp"], "2025-12-17T19:33:22Z");  // protobuf JSON of a Timestamp
  ASSERT_EQ(e["cubes"].size(), 3u);
  EXPECT_DOUBLE_EQ(e["cubes"][2]["size"]["x"].get<double>(), 2.3);
  EXPECT_NE(got[3]["error"].get<std::string>().find("not a valid foxglove.SceneUpdate"), std::string::npos) << r.out;
  r = run("cat " + path + " --max-array 2 --count 3");
  EXPECT_NE(r.out.find("\"cubes\":\"<3 elements>\""), std::string::npos) << r.out;
  r = run("export " + path + " --topic foxglove/ece_graph --csv");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("entities[0].cubes[2].size.x"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(",2.3,"), std::string::npos) << r.out;
  r = run("replay " + path + " --topic foxglove/ece_graph --domain 52 --wait 0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("topic foxglove/ece_graph: message encoding 'protobuf' is not a DDS sample"), std::string::npos)
      << r.out;
}

TEST(EceLog, ExportWritesOneCsvRowPerMessage) {
  const std::string dir = tempDir();
  const std::string f = writeFixture(dir + "/export.mcap");
  const ToolRun r = run("export " + f + " --topic ece/task/order --csv --out " + dir + "/orders.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir + "/orders.csv");
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("log_time,publish_time,sequence,", 0), 0u) << header;
  EXPECT_NE(header.find(",order_id,"), std::string::npos) << header;
  int rows = 0;
  std::string last;
  while (std::getline(in, row)) last = row, ++rows;
  EXPECT_EQ(rows, 30);
  EXPECT_EQ(last.rfind("1766000002900000000,1766000002900000000,29,29,", 0), 0u) << last;
  EXPECT_NE(last.find(",\"ball, red\",o-29,"), std::string::npos) << last;  // quoted comma
}

TEST(EceLog, LabelAddsAMetadataRecordAndKeepsEveryMessage) {
  const std::string f = writeFixture(tempDir() + "/label.mcap");
  const ToolRun r = run("label " + f + " \"grasp 3: two balls\"");
  ASSERT_EQ(r.code, 0) << r.out;
  auto reader = mc::Reader::open(f);
  ASSERT_TRUE(reader) << reader.error();
  ASSERT_EQ(reader->metadata().size(), 1u);
  EXPECT_EQ(reader->metadata()[0].name, "label");
  EXPECT_EQ(reader->metadata()[0].metadata.at("text"), "grasp 3: two balls");
  int n = 0;
  ASSERT_TRUE(reader->forEachMessage([&](const mc::Channel&, const mc::Message&) { ++n; }));
  EXPECT_EQ(n, 80);
  EXPECT_NE(run("info " + f).out.find("metadata label: text=grasp 3: two balls"), std::string::npos);
}

TEST(EceLog, RecoverRepairsACutFile) {
  const std::string dir = tempDir();
  const std::string f = writeFixture(dir + "/cut.mcap", 512);
  const auto size = std::filesystem::file_size(f);
  std::filesystem::resize_file(f, size * 2 / 5);
  EXPECT_NE(run("info " + f).out.find("truncated"), std::string::npos);
  const ToolRun r = run("recover " + f + " " + dir + "/fixed.mcap");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_TRUE(j["input_truncated"].get<bool>());
  const auto kept = j["messages_kept"].get<int>();
  EXPECT_GT(kept, 20);
  EXPECT_LT(kept, 80);
  auto fixed = mc::Reader::open(dir + "/fixed.mcap");
  ASSERT_TRUE(fixed) << fixed.error();
  EXPECT_FALSE(fixed->truncated());
  EXPECT_TRUE(fixed->summaryUsed());
  ASSERT_TRUE(fixed->statistics());
  EXPECT_EQ(static_cast<int>(fixed->statistics()->message_count), kept);
}

// Replay publishes with Fast DDS; the Cyclone DDS build of `ece topic echo` receives every
// order in order (domain 52).
TEST(EceLog, ReplayRepublishesEveryMessageToAnotherVendorsReader) {
  const std::string dir = tempDir();
  const std::string f = writeFixture(dir + "/replay.mcap");
  const std::string echo_cmd = "ECE_DOMAIN_ID=52 " + std::string(ECE_CLI_CYCLONEDDS) +
                               " topic echo ece/task/order --count 30 --timeout 30 > " + dir + "/echo.out 2>&1";
  FILE* echo = popen(echo_cmd.c_str(), "r");
  ASSERT_NE(echo, nullptr);
  const ToolRun r = run("replay " + f + " --topic ece/task/order --domain 52 --rate 2 --wait 15");
  const int echo_status = pclose(echo);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("replayed 30 message(s) on 1 topic(s) on domain 52"), std::string::npos) << r.out;
  std::ifstream in(dir + "/echo.out");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '{') continue;
    EXPECT_EQ(nlohmann::json::parse(line)["order_id"], "o-" + std::to_string(n)) << line;
    ++n;
  }
  EXPECT_EQ(n, 30);
  EXPECT_TRUE(WIFEXITED(echo_status) && WEXITSTATUS(echo_status) == 0);
}

// Record -> replay -> record: a real logger (the Cyclone DDS build) records what ece-log
// (Fast DDS) replays from the fixture on domain 50; a second logger records the replay of that
// recording on domain 51. Both recordings hold the fixture's orders byte for byte, in order,
// and the replay at --rate 1 kept the recorded timing (it cannot be faster).
TEST(EceLog, ARecordingReplayedAndRecordedAgainHasTheSameMessages) {
  const std::string dir = tempDir() + "/round_trip";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fixture = writeFixture(dir + "/fixture.mcap");
  auto orders = [](const std::string& path) {
    std::vector<mc::Message> out;
    auto r = mc::Reader::open(path);
    EXPECT_TRUE(r) << r.error();
    if (!r) return out;
    mc::ReadOptions o;
    o.topics = {"ece/task/order"};
    EXPECT_TRUE(r->forEachMessage([&](const mc::Channel&, const mc::Message& m) { out.push_back(m); }, o));
    return out;
  };
  auto record = [&](const std::string& input, int domain, const std::string& name) -> std::string {
    const std::string out = dir + "/" + name;
    std::filesystem::create_directories(out);
    ece::test::ChildProcess logger(ECE_LOGGER_BIN,
                                   {"--domain", std::to_string(domain), "--set", "output_dir=" + out, "--set",
                                    "prefix=" + name, "--set", "flush_interval_s=0.2", "--set", "live_port=0"},
                                   {}, dir + "/" + name + ".log");
    std::string path;
    for (int i = 0; i < 100 && path.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      for (const auto& e : std::filesystem::directory_iterator(out))
        if (e.path().extension() == ".mcap") path = e.path().string();
    }
    EXPECT_FALSE(path.empty()) << logger.output();
    const ToolRun r =
        run("replay " + input + " --topic ece/task/order --domain " + std::to_string(domain) + " --rate 1 --wait 15");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("replayed 30 message(s) on 1 topic(s)"), std::string::npos) << r.out;
    for (int i = 0; i < 50 && orders(path).size() < 30; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    logger.signal(SIGTERM);
    EXPECT_TRUE(logger.waitExit(std::chrono::seconds(15))) << logger.output();
    EXPECT_EQ(logger.exitCode(), 0) << logger.output();
    return path;
  };
  const std::string first = record(fixture, 50, "first");
  const std::string second = record(first, 51, "second");
  const auto want = orders(fixture);
  const auto a = orders(first);
  const auto b = orders(second);
  ASSERT_EQ(want.size(), 30u);
  ASSERT_EQ(a.size(), want.size());
  ASSERT_EQ(b.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(a[i].data, want[i].data) << i;
    EXPECT_EQ(b[i].data, want[i].data) << i;
    EXPECT_EQ(b[i].sequence, i + 1) << i;
  }
  // 29 gaps of 0.1 s in the fixture: each replay took at least that long.
  for (const auto* m : {&a, &b}) EXPECT_GE(m->back().log_time - m->front().log_time, 2'900'000'000ULL * 9 / 10);
}

TEST(EceLog, BadInputIsRefusedWithExitCode2NamingTheProblem) {
  const std::string dir = tempDir();
  const std::string f = writeFixture(dir + "/bad.mcap");
  ToolRun r = run("cat " + f + " --topic ece/nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no topic 'ece/nope' (topics: ece/heartbeat, ece/task/order)"), std::string::npos) << r.out;
  std::ofstream(dir + "/text.mcap") << "not an mcap file at all";
  r = run("info " + dir + "/text.mcap");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("text.mcap"), std::string::npos) << r.out;
  r = run("info " + dir + "/missing.mcap");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("export " + f + " --topic ece/task/order");  // --csv is required
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("label " + f + " \"\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("empty"), std::string::npos) << r.out;
}

}  // namespace
