// The ece-log tool (ECE_LOG_BIN) on MCAP files written here with ece::mcap and real CDR from
// the run-time IDL codec: info, cat (through the file's own omgidl schema), export --csv,
// label (a Metadata record, every message kept), recover of a cut file, and bad input with
// exit code 2 and a message naming what is wrong.
#include "common/idl/dynamic.hpp"
#include "common/mcap/mcap.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  auto w = mc::Writer::open(path, {.profile = "", .library = "ece_log_test", .compression = mc::Compression::kZstd,
                                   .chunk_size = chunk_size});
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
  EXPECT_TRUE(w->addChannel({.id = 1, .schema_id = 1, .topic = "ece/task/order", .message_encoding = "cdr",
                             .metadata = {{"type", "ece::msg::TaskOrder"}}}));
  // No schema for the heartbeats: ece-log falls back to the installed IDL.
  EXPECT_TRUE(w->addChannel({.id = 2, .schema_id = 0, .topic = "ece/heartbeat", .message_encoding = "cdr",
                             .metadata = {{"type", "ece::msg::Heartbeat"}}}));
  const std::uint64_t t0 = 1766000000ULL * 1000000000ULL;
  for (std::uint32_t i = 0; i < 50; ++i) {
    if (i < 30) {
      const auto cdr = ece::idl::encode(
          *idl().find("ece::msg::TaskOrder"),
          nlohmann::json{{"order_id", "o-" + std::to_string(i)}, {"object_type", "ball, red"}, {"count", i}});
      EXPECT_TRUE(w->write({1, i, t0 + i * 100000000ULL, t0 + i * 100000000ULL, cdr}));
    }
    const auto hb = ece::idl::encode(*idl().find("ece::msg::Heartbeat"),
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
