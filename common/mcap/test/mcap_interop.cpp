// CTest mcap_third_party_reader: checks ece_mcap against the reference implementation,
// @mcap/core from npm, run by node on tests/node/mcap_check.mjs.
//   1. files we write (none / zstd / lz4) are read by McapIndexedReader exactly as written;
//   2. a file of ours with one damaged chunk is rejected by it with a CRC error;
//   3. a file McapWriter writes is read by our Reader exactly as it says it wrote it;
//   4. that file cut in the middle: our Reader reads the complete chunks, recover() makes a
//      complete file of them, and McapIndexedReader reads that file.
// Without node or tests/node/node_modules the test fails and says how to install them.
//
//   mcap_interop --node-dir tests/node --work-dir build/common/mcap/interop
#include "common/mcap/mcap.hpp"

#include <nlohmann/json.hpp>

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

extern char** environ;

namespace mcap = ece::mcap;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int failures = 0;

void fail(const std::string& why) {
  std::cerr << "FAIL: " << why << "\n";
  ++failures;
}

// Runs argv (looked up on PATH); returns its exit status, 127 when it could not start.
int run(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string hex(const mcap::Bytes& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (auto c : b) s += d[c >> 4], s += d[c & 15];
  return s;
}

json stringMap(const std::map<std::string, std::string>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

json messageJson(const mcap::Message& m) {
  return {{"channel_id", m.channel_id},
          {"sequence", m.sequence},
          {"log_time", std::to_string(m.log_time)},
          {"publish_time", std::to_string(m.publish_time)},
          {"data", hex(m.data)}};
}

// What a file holds, in the JSON layout mcap_check.mjs compares against.
json describe(mcap::Reader& r, std::string* error) {
  json j;
  j["header"] = {{"profile", r.header().profile}, {"library", r.header().library}};
  j["schemas"] = json::array();
  for (const auto& [id, s] : r.schemas()) {
    j["schemas"].push_back({{"id", id}, {"name", s.name}, {"encoding", s.encoding}, {"data", hex(s.data)}});
  }
  j["channels"] = json::array();
  for (const auto& [id, c] : r.channels()) {
    j["channels"].push_back({{"id", id},
                             {"schema_id", c.schema_id},
                             {"topic", c.topic},
                             {"message_encoding", c.message_encoding},
                             {"metadata", stringMap(c.metadata)}});
  }
  if (r.statistics()) {
    const auto& s = *r.statistics();
    json counts = json::object();
    for (const auto& [id, n] : s.channel_message_counts) counts[std::to_string(id)] = std::to_string(n);
    j["statistics"] = {{"message_count", std::to_string(s.message_count)},
                       {"schema_count", s.schema_count},
                       {"channel_count", s.channel_count},
                       {"attachment_count", s.attachment_count},
                       {"metadata_count", s.metadata_count},
                       {"chunk_count", s.chunk_count},
                       {"message_start_time", std::to_string(s.message_start_time)},
                       {"message_end_time", std::to_string(s.message_end_time)},
                       {"channel_message_counts", counts}};
  }
  j["metadata"] = json::array();
  for (const auto& m : r.metadata()) j["metadata"].push_back({{"name", m.name}, {"metadata", stringMap(m.metadata)}});
  j["attachments"] = json::array();
  for (const auto& index : r.attachments()) {
    auto a = r.readAttachment(index);
    if (!a) {
      *error = a.error();
      return j;
    }
    j["attachments"].push_back({{"name", a->name},
                                {"media_type", a->media_type},
                                {"log_time", std::to_string(a->log_time)},
                                {"create_time", std::to_string(a->create_time)},
                                {"data", hex(a->data)}});
  }
  j["messages"] = json::array();
  json per_topic = json::object();
  ece::Status s = r.forEachMessage([&](const mcap::Channel& c, const mcap::Message& m) {
    json mj = messageJson(m);
    mj["topic"] = c.topic;
    j["messages"].push_back(mj);
    per_topic[c.topic] = per_topic.value(c.topic, 0) + 1;
  });
  if (!s) *error = s.error();
  j["per_topic"] = per_topic;
  return j;
}

void writeJson(const fs::path& p, const json& j) { std::ofstream(p) << j.dump(1) << "\n"; }

// A small log of ours: three channels (one without a schema), metadata, an attachment.
ece::Status writeOurs(const std::string& path, mcap::Compression c) {
  mcap::WriterOptions o;
  o.library = "ece_mcap interop";
  o.compression = c;
  o.chunk_size = 3000;
  auto w = mcap::Writer::open(path, o);
  if (!w) return ece::Status::fail(w.error());
  ece::Status s =
      w->addSchema({1, "ece::EceGraph", "omgidl", mcap::toBytes("module ece { struct EceGraph { long n; }; };")});
  if (s) s = w->addSchema({2, "foxglove.SceneUpdate", "protobuf", mcap::Bytes{0x0a, 0x03, 'a', 'b', 'c'}});
  if (s) s = w->addChannel({3, 1, "ece/graph", "cdr", {{"qos", "state"}}});
  if (s) s = w->addChannel({4, 2, "vis/scene", "protobuf", {}});
  if (s) s = w->addChannel({5, 0, "ece/log", "json", {{"a", "1"}, {"b", "2"}}});
  for (std::uint32_t i = 0; s && i < 400; ++i) {
    mcap::Message m;
    m.channel_id = std::uint16_t(3 + i % 3);
    m.sequence = i;
    m.log_time = 1'700'000'000'000'000'000ull + i * 1'000'000ull;  // past 2^53: exercises 64-bit handling
    m.publish_time = m.log_time - 500;
    m.data.resize(1 + (i * 7) % 90);
    for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = std::uint8_t(i + k * 3);
    s = w->write(m);
    if (s && i == 200) s = w->addMetadata("episode", {{"scene", "bin_pick"}, {"order", "pick 4 from bin"}});
    if (s && i == 250)
      s = w->addAttachment({9, 8, "robot.urdf", "application/xml", mcap::toBytes("<robot name=\"g\"/>")});
  }
  if (s) s = w->close();
  return s;
}

bool fileExists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path node_dir, work_dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--node-dir")
      node_dir = argv[i + 1];
    else if (a == "--work-dir")
      work_dir = argv[i + 1];
  }
  if (node_dir.empty() || work_dir.empty()) {
    std::cerr << "usage: mcap_interop --node-dir tests/node --work-dir DIR\n";
    return 2;
  }
  const fs::path script = node_dir / "mcap_check.mjs";
  if (run({"node", "--version"}) != 0) {
    std::cerr << "FAIL: node is not on PATH. Install Node.js (apt-get install nodejs npm) and run "
                 "`npm ci --prefix tests/node` (deploy/test.sh does both).\n";
    return 1;
  }
  if (!fileExists(node_dir / "node_modules" / "@mcap" / "core" / "package.json")) {
    std::cerr << "FAIL: " << (node_dir / "node_modules").string()
              << " is missing or incomplete: run `npm ci --prefix tests/node` (deploy/test.sh does it).\n";
    return 1;
  }
  fs::remove_all(work_dir);
  fs::create_directories(work_dir);
  auto node = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"node", script.string()});
    return run(args);
  };

  // 1. Ours, read by McapIndexedReader.
  std::vector<mcap::ChunkIndex> none_chunks;
  for (auto c : {mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    const std::string name = c == mcap::Compression::kNone ? "none" : std::string(mcap::compressionName(c));
    const fs::path file = work_dir / ("ours_" + name + ".mcap");
    if (ece::Status s = writeOurs(file.string(), c); !s) {
      fail("writing " + file.string() + ": " + s.error());
      continue;
    }
    auto r = mcap::Reader::open(file.string());
    if (!r) {
      fail(r.error());
      continue;
    }
    std::string error;
    const json expected = describe(*r, &error);
    if (!error.empty()) fail("our reader on our file: " + error);
    if (expected["messages"].size() != 400)
      fail(file.string() + ": our reader found " + std::to_string(expected["messages"].size()) + " messages");
    if (c == mcap::Compression::kNone) none_chunks = r->chunkIndexes();
    writeJson(work_dir / ("ours_" + name + ".json"), expected);
    if (node({"read", file.string(), (work_dir / ("ours_" + name + ".json")).string()}) != 0) {
      fail("@mcap/core did not read " + file.string() + " as written");
    }
  }

  // 2. One damaged chunk: McapIndexedReader must report a CRC error.
  if (none_chunks.size() >= 2) {
    const fs::path good = work_dir / "ours_none.mcap";
    const fs::path bad = work_dir / "ours_bad_chunk.mcap";
    fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
    const auto& victim = none_chunks[1];
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    const std::uint64_t at = victim.chunk_start_offset + 9 + 40 + victim.compressed_size / 2;
    f.seekg(std::streamoff(at));
    char byte = 0;
    f.read(&byte, 1);
    byte = char(byte ^ 0x20);
    f.seekp(std::streamoff(at));
    f.write(&byte, 1);
    f.close();
    if (node({"expect-crc-error", bad.string()}) != 0)
      fail("@mcap/core did not reject the damaged chunk of " + bad.string());
    // And ours names the chunk's offset.
    auto r = mcap::Reader::open(bad.string());
    ece::Status s = r ? r->forEachMessage([](const mcap::Channel&, const mcap::Message&) {}) : r.status();
    if (s || s.error().find("chunk at offset " + std::to_string(victim.chunk_start_offset)) == std::string::npos) {
      fail("our reader on " + bad.string() + ": expected a CRC error naming offset " +
           std::to_string(victim.chunk_start_offset) + ", got: " + (s ? "no error" : s.error()));
    }
  } else {
    fail("ours_none.mcap has fewer than 2 chunks");
  }

  // 3. Written by McapWriter, read by us.
  const fs::path theirs = work_dir / "theirs.mcap";
  const fs::path theirs_json = work_dir / "theirs.json";
  std::uint64_t theirs_size = 0;
  if (node({"write", theirs.string(), theirs_json.string()}) != 0) {
    fail("@mcap/core could not write " + theirs.string());
  } else {
    json want;
    std::ifstream(theirs_json) >> want;
    auto r = mcap::Reader::open(theirs.string());
    if (!r) {
      fail("our reader on " + theirs.string() + ": " + r.error());
    } else {
      if (!r->summaryUsed() || r->truncated() || !r->warnings().empty()) {
        fail(theirs.string() + ": expected a sound summary" + (r->warnings().empty() ? "" : ": " + r->warnings()[0]));
      }
      std::string error;
      json got = describe(*r, &error);
      if (!error.empty()) fail("our reader on " + theirs.string() + ": " + error);
      for (const char* key : {"header", "schemas", "channels", "metadata", "attachments", "messages"}) {
        if (got[key] != want[key]) {
          fail(theirs.string() + ": " + key + " differ:\n  ours:   " + got[key].dump().substr(0, 400) +
               "\n  theirs: " + want[key].dump().substr(0, 400));
        }
      }
      const auto& st = got["statistics"];
      if (st.is_null() || st["message_count"] != std::to_string(want["messages"].size()) ||
          st["channel_count"] != want["channels"].size() || st["metadata_count"] != 1 || st["attachment_count"] != 1) {
        fail(theirs.string() + ": statistics " + st.dump());
      }
      if (r->chunkIndexes().size() < 3) fail(theirs.string() + ": expected several chunks");
      theirs_size = fs::file_size(theirs);
    }
  }

  // 4. Their file cut in the middle of a chunk: scan, recover, and @mcap/core reads the result.
  if (theirs_size > 0) {
    auto full = mcap::Reader::open(theirs.string());
    const auto chunks = full ? full->chunkIndexes() : std::vector<mcap::ChunkIndex>{};
    if (chunks.size() >= 3) {
      const auto& mid = chunks[chunks.size() / 2];
      const std::uint64_t cut = mid.chunk_start_offset + mid.chunk_length / 2;
      const fs::path cut_file = work_dir / "theirs_cut.mcap";
      fs::copy_file(theirs, cut_file, fs::copy_options::overwrite_existing);
      fs::resize_file(cut_file, cut);
      const fs::path fixed = work_dir / "theirs_recovered.mcap";
      auto rep = mcap::recover(cut_file.string(), fixed.string());
      std::uint64_t want_messages = 0;
      {
        // Messages of the complete chunks, from the intact file.
        mcap::Reader& r = *full;
        (void)r.forEachMessage([&](const mcap::Channel&, const mcap::Message& m) {
          for (const auto& c : chunks) {
            if (c.chunk_start_offset + c.chunk_length <= cut && m.log_time >= c.message_start_time &&
                m.log_time <= c.message_end_time) {
              ++want_messages;
              break;
            }
          }
        });
      }
      if (!rep) {
        fail("recover(" + cut_file.string() + "): " + rep.error());
      } else if (rep->messages_kept != want_messages || !rep->input_truncated) {
        fail("recover kept " + std::to_string(rep->messages_kept) + " messages, the complete chunks hold " +
             std::to_string(want_messages));
      } else {
        auto r = mcap::Reader::open(fixed.string());
        std::string error;
        const json expected = r ? describe(*r, &error) : json();
        if (!r || !error.empty()) fail("our reader on " + fixed.string() + ": " + (r ? error : r.error()));
        writeJson(work_dir / "theirs_recovered.json", expected);
        if (node({"read", fixed.string(), (work_dir / "theirs_recovered.json").string()}) != 0) {
          fail("@mcap/core did not read the recovered " + fixed.string() + " as written");
        }
      }
    } else {
      fail(theirs.string() + ": fewer than 3 chunks");
    }
  }

  if (failures > 0) {
    std::cerr << failures << " interop check(s) failed\n";
    return 1;
  }
  std::cout << "mcap interop: all checks passed\n";
  return 0;
}
