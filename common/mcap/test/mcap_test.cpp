// ece_mcap: round trips, the byte layout against the spec, CRC checks, truncated files and
// recovery, bad input. Byte-level checks walk the file with the test's own parser and CRC,
// not the library's.
#include "common/mcap/mcap.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

namespace mcap = ece::mcap;
namespace fs = std::filesystem;

namespace {

// ---- helpers ----

fs::path testDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("ece_mcap_test_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string tmp(const std::string& name) { return (testDir() / name).string(); }

// Removes the test's folder after the last test.
class RemoveTestDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(testDir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveTestDir = ::testing::AddGlobalTestEnvironment(new RemoveTestDir);

std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t n = SIZE_MAX) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(std::min(n, bytes.size())));
}

std::uint64_t u64At(const std::vector<std::uint8_t>& b, std::uint64_t off) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b.at(off + i);
  return v;
}
std::uint32_t u32At(const std::vector<std::uint8_t>& b, std::uint64_t off) {
  return std::uint32_t(b.at(off)) | std::uint32_t(b.at(off + 1)) << 8 | std::uint32_t(b.at(off + 2)) << 16 |
         std::uint32_t(b.at(off + 3)) << 24;
}
std::uint16_t u16At(const std::vector<std::uint8_t>& b, std::uint64_t off) {
  return std::uint16_t(b.at(off) | b.at(off + 1) << 8);
}

// Bitwise CRC-32 (IEEE, reflected, as zlib's): independent of the library's.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

struct Rec {
  std::uint8_t op;
  std::uint64_t offset;  // of the opcode
  std::uint64_t length;  // of the body
};

// The records between `from` and `to`, by framing only.
std::vector<Rec> walk(const std::vector<std::uint8_t>& b, std::uint64_t from, std::uint64_t to) {
  std::vector<Rec> out;
  for (std::uint64_t off = from; off < to;) {
    Rec r{b.at(off), off, u64At(b, off + 1)};
    out.push_back(r);
    off += 9 + r.length;
  }
  return out;
}

const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

struct Written {
  std::vector<std::pair<std::string, mcap::Message>> messages;  // topic, message, in write order
};

mcap::Message makeMessage(std::uint16_t channel, std::uint32_t seq, std::uint64_t t, std::size_t size) {
  mcap::Message m;
  m.channel_id = channel;
  m.sequence = seq;
  m.log_time = t;
  m.publish_time = t - 7;
  m.data.resize(size);
  for (std::size_t i = 0; i < size; ++i) m.data[i] = std::uint8_t((seq * 31 + i * 7 + channel) & 0xFF);
  return m;
}

// A file with `schemas` schemas, `channels` channels (round robin over the schemas) and
// `messages` messages (round robin over the channels, sizes 0..300 bytes).
Written writeFile(const std::string& path, mcap::WriterOptions options, int schemas, int channels, int messages,
                  bool extras = true) {
  auto w = mcap::Writer::open(path, options);
  EXPECT_TRUE(w) << w.error();
  Written out;
  for (int s = 1; s <= schemas; ++s) {
    EXPECT_TRUE(w->addSchema({std::uint16_t(s), "ece::Type" + std::to_string(s), "omgidl",
                              mcap::toBytes("module ece { struct Type" + std::to_string(s) + " { long x; }; };")}));
  }
  std::vector<std::string> topics;
  for (int c = 0; c < channels; ++c) {
    mcap::Channel ch;
    ch.id = std::uint16_t(c + 10);
    ch.schema_id = schemas ? std::uint16_t(c % schemas + 1) : 0;
    ch.topic = "ece/topic_" + std::to_string(c);
    ch.message_encoding = "cdr";
    ch.metadata = {{"qos", "state"}, {"index", std::to_string(c)}};
    topics.push_back(ch.topic);
    EXPECT_TRUE(w->addChannel(ch));
  }
  for (int i = 0; i < messages; ++i) {
    const int c = i % channels;
    auto m = makeMessage(std::uint16_t(c + 10), std::uint32_t(i), 1'000'000'000ull + std::uint64_t(i) * 1000,
                         std::size_t((i * 37) % 301));
    EXPECT_TRUE(w->write(m));
    out.messages.emplace_back(topics[std::size_t(c)], std::move(m));
    if (extras && i == messages / 2) {
      EXPECT_TRUE(w->addMetadata("run", {{"robot", "gantry"}, {"scene", "bin_pick"}}));
      EXPECT_TRUE(w->addAttachment({5, 4, "calib.txt", "text/plain", mcap::toBytes("fx=500 fy=500")}));
    }
  }
  if (extras) {
    EXPECT_TRUE(w->addMetadata("end", {{"ok", "yes"}}));
  }
  EXPECT_TRUE(w->close());
  return out;
}

std::vector<std::pair<std::string, mcap::Message>> readAll(mcap::Reader& r, const mcap::ReadOptions& o = {},
                                                           ece::Status* status = nullptr) {
  std::vector<std::pair<std::string, mcap::Message>> got;
  ece::Status s =
      r.forEachMessage([&](const mcap::Channel& c, const mcap::Message& m) { got.emplace_back(c.topic, m); }, o);
  if (status)
    *status = s;
  else
    EXPECT_TRUE(s) << s.error();
  return got;
}

bool same(const mcap::Message& a, const mcap::Message& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence && a.log_time == b.log_time &&
         a.publish_time == b.publish_time && a.data == b.data;
}

void expectSameMessages(const std::vector<std::pair<std::string, mcap::Message>>& got,
                        const std::vector<std::pair<std::string, mcap::Message>>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].first, want[i].first) << what << " message " << i;
    ASSERT_TRUE(same(got[i].second, want[i].second)) << what << " message " << i;
  }
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- round trips ----

class RoundTrip : public ::testing::TestWithParam<mcap::Compression> {};

TEST_P(RoundTrip, EverythingWrittenIsReadBack) {
  const std::string path = tmp("roundtrip_" + std::string(mcap::compressionName(GetParam())) + ".mcap");
  mcap::WriterOptions o;
  o.profile = "";
  o.library = "mcap_test";
  o.compression = GetParam();
  o.chunk_size = 8 * 1024;
  const Written w = writeFile(path, o, 3, 7, 1500);

  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  EXPECT_TRUE(r->warnings().empty()) << r->warnings().front();
  EXPECT_EQ(r->header().library, "mcap_test");
  EXPECT_EQ(r->header().profile, "");
  ASSERT_EQ(r->schemas().size(), 3u);
  EXPECT_EQ(r->schemas().at(2).name, "ece::Type2");
  EXPECT_EQ(r->schemas().at(2).encoding, "omgidl");
  EXPECT_EQ(r->schemas().at(2).data, mcap::toBytes("module ece { struct Type2 { long x; }; };"));
  ASSERT_EQ(r->channels().size(), 7u);
  EXPECT_EQ(r->channels().at(13).topic, "ece/topic_3");
  EXPECT_EQ(r->channels().at(13).schema_id, 1);
  EXPECT_EQ(r->channels().at(13).message_encoding, "cdr");
  EXPECT_EQ(r->channels().at(13).metadata.at("index"), "3");
  ASSERT_GT(r->chunkIndexes().size(), 10u);
  for (const auto& c : r->chunkIndexes()) EXPECT_EQ(c.compression, mcap::compressionName(GetParam()));
  ASSERT_EQ(r->metadata().size(), 2u);
  EXPECT_EQ(r->metadata()[0].name, "run");
  EXPECT_EQ(r->metadata()[0].metadata.at("scene"), "bin_pick");
  EXPECT_EQ(r->metadata()[1].name, "end");
  ASSERT_EQ(r->attachments().size(), 1u);
  auto att = r->readAttachment(r->attachments()[0]);
  ASSERT_TRUE(att) << att.error();
  EXPECT_EQ(att->name, "calib.txt");
  EXPECT_EQ(att->media_type, "text/plain");
  EXPECT_EQ(att->log_time, 5u);
  EXPECT_EQ(att->create_time, 4u);
  EXPECT_EQ(att->data, mcap::toBytes("fx=500 fy=500"));
  expectSameMessages(readAll(*r), w.messages, "read back");

  // Only some topics: the rest is filtered (and chunks without them are not even decompressed).
  mcap::ReadOptions only;
  only.topics = {"ece/topic_1", "ece/topic_5"};
  std::vector<std::pair<std::string, mcap::Message>> want;
  for (const auto& m : w.messages) {
    if (m.first == "ece/topic_1" || m.first == "ece/topic_5") want.push_back(m);
  }
  expectSameMessages(readAll(*r, only), want, "topic filter");
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4),
                         [](const auto& test_info) {
                           std::string n(mcap::compressionName(test_info.param));
                           return n.empty() ? std::string("none") : n;
                         });

TEST(Writer, ManyChannelsOverManyChunks) {
  const std::string path = tmp("many.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 4096;
  const Written w = writeFile(path, o, 20, 300, 3000, false);
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->channels().size(), 300u);
  EXPECT_GT(r->chunkIndexes().size(), 50u);
  expectSameMessages(readAll(*r), w.messages, "300 channels");
}

TEST(Writer, StatisticsCountWhatWasWritten) {
  const std::string path = tmp("stats.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 200;
  auto w = mcap::Writer::open(path, o);
  ASSERT_TRUE(w) << w.error();
  ASSERT_TRUE(w->addSchema({1, "a", "omgidl", mcap::toBytes("x")}));
  ASSERT_TRUE(w->addSchema({2, "b", "omgidl", mcap::toBytes("y")}));
  ASSERT_TRUE(w->addChannel({1, 1, "/a", "cdr", {}}));
  ASSERT_TRUE(w->addChannel({2, 2, "/b", "cdr", {}}));
  ASSERT_TRUE(w->addChannel({0, 0, "/unused", "json", {}}));
  // Log times out of order: the range is min..max, not first..last.
  const std::uint64_t times[] = {500, 100, 900, 300, 700, 50, 1000};
  for (int i = 0; i < 7; ++i)
    ASSERT_TRUE(w->write(makeMessage(std::uint16_t(i % 2 + 1), std::uint32_t(i), times[i], 120)));
  ASSERT_TRUE(w->addMetadata("m", {}));
  ASSERT_TRUE(w->close());

  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  ASSERT_TRUE(r->statistics());
  const mcap::Statistics& s = *r->statistics();
  EXPECT_EQ(s.message_count, 7u);
  EXPECT_EQ(s.schema_count, 2u);
  EXPECT_EQ(s.channel_count, 3u);
  EXPECT_EQ(s.metadata_count, 1u);
  EXPECT_EQ(s.attachment_count, 0u);
  EXPECT_EQ(s.chunk_count, r->chunkIndexes().size());
  EXPECT_GT(s.chunk_count, 2u);
  EXPECT_EQ(s.message_start_time, 50u);
  EXPECT_EQ(s.message_end_time, 1000u);
  EXPECT_EQ(s.channel_message_counts, (std::map<std::uint16_t, std::uint64_t>{{0, 0}, {1, 4}, {2, 3}}));
  // Chunk time ranges too.
  for (const auto& c : r->chunkIndexes()) EXPECT_LE(c.message_start_time, c.message_end_time);
}

TEST(Writer, EmptyFileIsValid) {
  const std::string path = tmp("empty_log.mcap");
  auto w = mcap::Writer::open(path);
  ASSERT_TRUE(w) << w.error();
  ASSERT_TRUE(w->close());
  EXPECT_FALSE(w->close());  // closed already
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  ASSERT_TRUE(r->statistics());
  EXPECT_EQ(r->statistics()->message_count, 0u);
  EXPECT_TRUE(readAll(*r).empty());
}

TEST(Writer, MovedWriterAndDestructorCloseTheFile) {
  const std::string path = tmp("moved.mcap");
  {
    auto opened = mcap::Writer::open(path);
    ASSERT_TRUE(opened) << opened.error();
    mcap::Writer a = std::move(*opened);
    ASSERT_TRUE(a.addChannel({1, 0, "/x", "json", {}}));
    ASSERT_TRUE(a.write(makeMessage(1, 0, 10, 4)));
    mcap::Writer b = std::move(a);
    auto moved_from = a.write(makeMessage(1, 1, 11, 4));  // NOLINT(bugprone-use-after-move): the point of the test
    EXPECT_FALSE(moved_from);
    EXPECT_TRUE(contains(moved_from.error(), "moved from")) << moved_from.error();
    ASSERT_TRUE(b.write(makeMessage(1, 2, 12, 4)));
  }  // b's destructor closes
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  EXPECT_EQ(readAll(*r).size(), 2u);
}

// ---- byte layout against the spec ----

TEST(Layout, RecordsLieWhereTheSpecSays) {
  const std::string path = tmp("layout.mcap");
  mcap::WriterOptions o;
  o.compression = mcap::Compression::kNone;  // so that the test can read the chunks' records itself
  o.chunk_size = 2048;
  writeFile(path, o, 2, 4, 200);
  const auto b = slurp(path);
  ASSERT_GT(b.size(), 100u);

  // Magic at both ends; the Header first; the Footer last.
  EXPECT_EQ(std::memcmp(b.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic, 8), 0);
  EXPECT_EQ(b[8], 0x01);
  const std::uint64_t footer_at = b.size() - 8 - 29;
  EXPECT_EQ(b[footer_at], 0x02);
  EXPECT_EQ(u64At(b, footer_at + 1), 20u);
  const std::uint64_t summary_start = u64At(b, footer_at + 9);
  const std::uint64_t summary_offset_start = u64At(b, footer_at + 17);
  const std::uint32_t summary_crc = u32At(b, footer_at + 25);
  ASSERT_GT(summary_start, 0u);
  ASSERT_GT(summary_offset_start, summary_start);

  // The summary starts with the Schema group (a Channel group when there are no schemas).
  EXPECT_EQ(b[summary_start], 0x03);
  // DataEnd is the last data-section record, right before the summary, with the CRC of all
  // bytes before it.
  const std::uint64_t data_end = summary_start - 13;
  ASSERT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(u64At(b, data_end + 1), 4u);
  EXPECT_EQ(u32At(b, data_end + 9), crc32(b.data(), data_end));
  // The summary CRC covers summary_start .. the Footer's summary_offset_start field.
  EXPECT_EQ(summary_crc, crc32(b.data() + summary_start, footer_at + 9 + 16 - summary_start));

  // The data section: only records the spec allows there; the whole section is framed.
  const std::uint64_t data_start = 8 + 9 + u64At(b, 9);
  const auto data = walk(b, data_start, data_end + 13);
  ASSERT_EQ(data.back().op, 0x0F);
  const std::set<std::uint8_t> allowed = {0x03, 0x04, 0x05, 0x06, 0x07, 0x09, 0x0C, 0x0F};
  int chunks = 0;
  std::set<std::uint16_t> channels_seen, schemas_seen;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Rec& r = data[i];
    EXPECT_TRUE(allowed.count(r.op)) << "opcode " << int(r.op) << " at " << r.offset;
    EXPECT_NE(r.op, 0x05) << "a message outside a chunk at " << r.offset;
    if (r.op != 0x06) continue;
    ++chunks;
    // Chunk: start, end, uncompressed_size, uncompressed_crc, compression, records.
    const std::uint64_t body = r.offset + 9;
    const std::uint64_t usize = u64At(b, body + 16);
    const std::uint32_t ucrc = u32At(b, body + 24);
    const std::uint32_t clen = u32At(b, body + 28);
    EXPECT_EQ(clen, 0u);  // compression ""
    const std::uint64_t rsize = u64At(b, body + 32);
    const std::uint64_t records = body + 40;
    EXPECT_EQ(rsize, usize);
    EXPECT_EQ(ucrc, crc32(b.data() + records, rsize));
    // Inside: a message's Schema and Channel come before it, once in the file.
    std::set<std::uint16_t> in_chunk;
    for (const Rec& in : walk(b, records, records + rsize)) {
      if (in.op == 0x03) {
        EXPECT_TRUE(schemas_seen.insert(u16At(b, in.offset + 9)).second);
      }
      if (in.op == 0x04) {
        EXPECT_TRUE(channels_seen.insert(u16At(b, in.offset + 9)).second);
      }
      if (in.op == 0x05) {
        const std::uint16_t ch = u16At(b, in.offset + 9);
        EXPECT_TRUE(channels_seen.count(ch)) << "message on channel " << ch << " before its Channel record";
        in_chunk.insert(ch);
      }
    }
    // One MessageIndex per channel of the chunk follows it.
    std::set<std::uint16_t> indexed;
    for (std::size_t k = i + 1; k < data.size() && data[k].op == 0x07; ++k)
      indexed.insert(u16At(b, data[k].offset + 9));
    EXPECT_EQ(indexed, in_chunk) << "chunk at " << r.offset;
  }
  EXPECT_GT(chunks, 3);
  EXPECT_EQ(schemas_seen.size(), 2u);
  EXPECT_EQ(channels_seen.size(), 4u);

  // The summary: grouped by opcode, Channels before Statistics; SummaryOffsets name the groups.
  const auto summary = walk(b, summary_start, summary_offset_start);
  std::vector<std::uint8_t> order;
  for (const Rec& r : summary) {
    if (order.empty() || order.back() != r.op) order.push_back(r.op);
  }
  EXPECT_EQ(order, (std::vector<std::uint8_t>{0x03, 0x04, 0x08, 0x0A, 0x0D, 0x0B}));
  const auto offsets = walk(b, summary_offset_start, footer_at);
  ASSERT_EQ(offsets.size(), order.size());
  std::uint64_t covered = 0;
  for (std::size_t g = 0; g < offsets.size(); ++g) {
    const Rec& so = offsets[g];
    ASSERT_EQ(so.op, 0x0E);
    const std::uint8_t op = b[so.offset + 9];
    const std::uint64_t start = u64At(b, so.offset + 10);
    const std::uint64_t length = u64At(b, so.offset + 18);
    EXPECT_EQ(op, order[g]);
    for (const Rec& r : walk(b, start, start + length)) EXPECT_EQ(r.op, op) << "group " << int(op);
    covered += length;
  }
  EXPECT_EQ(covered, summary_offset_start - summary_start);

  // Each ChunkIndex points at a Chunk and its MessageIndex records.
  for (const Rec& r : summary) {
    if (r.op != 0x08) continue;
    const std::uint64_t chunk_at = u64At(b, r.offset + 9 + 16);
    const std::uint64_t chunk_len = u64At(b, r.offset + 9 + 24);
    EXPECT_EQ(b[chunk_at], 0x06);
    EXPECT_EQ(9 + u64At(b, chunk_at + 1), chunk_len);
    const std::uint32_t map_len = u32At(b, r.offset + 9 + 32);
    for (std::uint32_t e = 0; e < map_len; e += 10) {
      const std::uint16_t ch = u16At(b, r.offset + 9 + 36 + e);
      const std::uint64_t mi = u64At(b, r.offset + 9 + 36 + e + 2);
      EXPECT_EQ(b[mi], 0x07);
      EXPECT_EQ(u16At(b, mi + 9), ch);
    }
  }
}

// ---- damage ----

// The first chunk's records start 9 (prefix) + 8 + 8 + 8 + 4 + 4 + |compression| + 8 bytes in.
std::uint64_t recordsStart(const mcap::ChunkIndex& c) { return c.chunk_start_offset + 9 + 40 + c.compression.size(); }

TEST(Damage, FlippedByteInAChunkIsACrcErrorNamingItsOffset) {
  for (auto compression : {mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    const std::string name(compression == mcap::Compression::kNone ? "none" : mcap::compressionName(compression));
    const std::string path = tmp("crc_" + name + ".mcap");
    mcap::WriterOptions o;
    o.compression = compression;
    o.chunk_size = 4096;
    const Written w = writeFile(path, o, 1, 3, 400, false);
    std::vector<mcap::ChunkIndex> chunks;
    {
      auto r = mcap::Reader::open(path);
      ASSERT_TRUE(r) << r.error();
      chunks = r->chunkIndexes();
    }
    ASSERT_GT(chunks.size(), 3u);
    const mcap::ChunkIndex& victim = chunks[2];
    auto b = slurp(path);
    b[recordsStart(victim) + victim.compressed_size / 2] ^= 0x5A;
    const std::string bad = tmp("crc_" + name + "_bad.mcap");
    spit(bad, b);

    auto r = mcap::Reader::open(bad);
    ASSERT_TRUE(r) << r.error();  // the summary is intact
    ece::Status s = ece::Status::ok();
    const auto got = readAll(*r, {}, &s);
    ASSERT_FALSE(s) << name;
    EXPECT_TRUE(contains(s.error(), "chunk at offset " + std::to_string(victim.chunk_start_offset))) << s.error();
    EXPECT_TRUE(contains(s.error(), bad)) << s.error();
    if (compression == mcap::Compression::kNone) {
      EXPECT_TRUE(contains(s.error(), "CRC mismatch")) << s.error();
    }
    // Everything before the damaged chunk was delivered.
    std::size_t before = 0;
    for (const auto& m : w.messages) before += m.second.log_time < victim.message_start_time;
    EXPECT_EQ(got.size(), before) << name;

    // Skipping bad chunks: every other chunk's messages, the skip named.
    mcap::ReadOptions skip;
    skip.skip_bad_chunks = true;
    const auto rest = readAll(*r, skip, &s);
    ASSERT_TRUE(s) << s.error();
    std::vector<std::pair<std::string, mcap::Message>> want;
    for (const auto& m : w.messages) {
      if (m.second.log_time < victim.message_start_time || m.second.log_time > victim.message_end_time)
        want.push_back(m);
    }
    expectSameMessages(rest, want, "skip bad chunks " + name);
    ASSERT_EQ(r->skippedChunks(), std::vector<std::uint64_t>{victim.chunk_start_offset});
    EXPECT_TRUE(contains(r->skipped().front(), "chunk at offset " + std::to_string(victim.chunk_start_offset)));

    // recover() drops the damaged chunk and keeps the rest.
    auto rep = mcap::recover(bad, tmp("crc_" + name + "_recovered.mcap"));
    ASSERT_TRUE(rep) << rep.error();
    EXPECT_EQ(rep->messages_kept, want.size());
    EXPECT_EQ(rep->chunks_dropped, 1u);
    EXPECT_EQ(rep->chunks_kept, chunks.size() - 1);
    EXPECT_EQ(rep->bytes_dropped, victim.chunk_length);
  }
}

TEST(Damage, DataSectionCrcCatchesBytesNoChunkCrcCovers) {
  const std::string path = tmp("datacrc.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 4096;
  writeFile(path, o, 1, 2, 300, false);
  std::vector<mcap::ChunkIndex> chunks;
  {
    auto r = mcap::Reader::open(path);
    ASSERT_TRUE(r) << r.error();
    chunks = r->chunkIndexes();
  }
  // A log time inside a MessageIndex record: outside every chunk's CRC.
  auto b = slurp(path);
  const std::uint64_t mi = chunks[1].message_index_offsets.begin()->second;
  b[mi + 9 + 2 + 4] ^= 0x01;
  const std::string bad = tmp("datacrc_bad.mcap");
  spit(bad, b);
  auto r = mcap::Reader::open(bad);
  ASSERT_TRUE(r) << r.error();
  ece::Status s = ece::Status::ok();
  readAll(*r, {}, &s);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "data section CRC mismatch")) << s.error();
}

TEST(Damage, BrokenSummaryFallsBackToTheScan) {
  const std::string path = tmp("summary.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 4096;
  const Written w = writeFile(path, o, 2, 3, 300);
  auto b = slurp(path);
  const std::uint64_t footer_at = b.size() - 8 - 29;
  const std::uint64_t summary_start = u64At(b, footer_at + 9);
  b[summary_start + 20] ^= 0xFF;
  const std::string bad = tmp("summary_bad.mcap");
  spit(bad, b);
  auto r = mcap::Reader::open(bad);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  ASSERT_FALSE(r->warnings().empty());
  EXPECT_TRUE(contains(r->warnings().front(), "summary CRC mismatch")) << r->warnings().front();
  EXPECT_EQ(r->channels().size(), 3u);
  EXPECT_EQ(r->schemas().size(), 2u);
  EXPECT_EQ(r->metadata().size(), 2u);
  EXPECT_EQ(r->attachments().size(), 1u);
  ASSERT_TRUE(r->statistics());
  EXPECT_EQ(r->statistics()->message_count, 300u);
  expectSameMessages(readAll(*r), w.messages, "after a broken summary");
}

TEST(Damage, RandomByteFlipsNeverCrash) {
  const std::string path = tmp("fuzz.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 1024;
  o.compression = mcap::Compression::kLz4;
  writeFile(path, o, 2, 3, 120);
  const auto good = slurp(path);
  std::mt19937 rng(7);
  int opened = 0;
  for (int i = 0; i < 300; ++i) {
    auto b = good;
    const int flips = 1 + int(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] ^= std::uint8_t(1 + rng() % 255);
    const std::string bad = tmp("fuzz_case.mcap");
    spit(bad, b);
    auto r = mcap::Reader::open(bad);
    if (!r) {
      EXPECT_TRUE(contains(r.error(), bad)) << r.error();
      continue;
    }
    ++opened;
    std::size_t n = 0;
    (void)r->forEachMessage([&](const mcap::Channel&, const mcap::Message&) { ++n; });
    mcap::ReadOptions skip;
    skip.skip_bad_chunks = true;
    (void)r->forEachMessage([&](const mcap::Channel&, const mcap::Message&) { ++n; }, skip);
  }
  EXPECT_GT(opened, 200);
}

// ---- truncation and recovery ----

TEST(Truncation, EveryCutReadsUpToTheLastCompleteChunkAndRecovers) {
  const std::string path = tmp("full.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 1500;
  const Written w = writeFile(path, o, 2, 3, 240, false);
  const auto b = slurp(path);
  std::vector<mcap::ChunkIndex> chunks;
  std::uint64_t data_start = 0;
  {
    auto r = mcap::Reader::open(path);
    ASSERT_TRUE(r) << r.error();
    chunks = r->chunkIndexes();
    data_start = 8 + 9 + u64At(b, 9);
  }
  ASSERT_GT(chunks.size(), 8u);
  std::set<std::uint64_t> cuts;
  for (std::uint64_t c = 0; c < b.size(); c += 97) cuts.insert(c);
  for (const auto& c : chunks) {
    for (std::int64_t d : {-1, 0, 1, 9, 40}) cuts.insert(std::uint64_t(std::int64_t(c.chunk_start_offset) + d));
    cuts.insert(c.chunk_start_offset + c.chunk_length / 2);
    cuts.insert(c.chunk_start_offset + c.chunk_length - 1);
    cuts.insert(c.chunk_start_offset + c.chunk_length);
  }
  for (std::uint64_t c :
       {std::uint64_t(0), std::uint64_t(5), std::uint64_t(8), std::uint64_t(12), data_start - 1, data_start,
        std::uint64_t(b.size() - 1), std::uint64_t(b.size() - 8), std::uint64_t(b.size() - 40)}) {
    cuts.insert(c);
  }
  const std::string cut_path = tmp("cut.mcap");
  int recovered = 0;
  for (std::uint64_t cut : cuts) {
    if (cut >= b.size()) continue;
    spit(cut_path, b, cut);
    auto r = mcap::Reader::open(cut_path);
    const std::string what = "cut at " + std::to_string(cut);
    if (cut < data_start) {
      ASSERT_FALSE(r) << what;
      EXPECT_TRUE(contains(r.error(), cut == 0  ? "empty file"
                                      : cut < 8 ? "not an MCAP file"
                                                : "truncated inside the Header"))
          << what << ": " << r.error();
      continue;
    }
    ASSERT_TRUE(r) << what << ": " << r.error();
    EXPECT_TRUE(r->truncated()) << what;
    EXPECT_FALSE(r->summaryUsed()) << what;
    EXPECT_LE(r->readableEnd(), cut) << what;
    // Exactly the messages of the chunks that end before the cut.
    std::vector<std::pair<std::string, mcap::Message>> want;
    std::size_t complete = 0;
    for (const auto& c : chunks) {
      if (c.chunk_start_offset + c.chunk_length > cut) continue;
      ++complete;
      for (const auto& m : w.messages) {
        if (m.second.log_time >= c.message_start_time && m.second.log_time <= c.message_end_time) want.push_back(m);
      }
    }
    EXPECT_EQ(r->chunkIndexes().size(), complete) << what;
    ASSERT_TRUE(r->statistics());
    EXPECT_EQ(r->statistics()->message_count, want.size()) << what;
    expectSameMessages(readAll(*r), want, what);
    // recover() on a sample of the cuts (it fsyncs, which costs time).
    if (cut % 5 == 0 || cut == chunks[3].chunk_start_offset + chunks[3].chunk_length / 2) {
      const std::string out = tmp("recovered.mcap");
      auto rep = mcap::recover(cut_path, out);
      ASSERT_TRUE(rep) << what << ": " << rep.error();
      EXPECT_TRUE(rep->input_truncated);
      EXPECT_EQ(rep->messages_kept, want.size()) << what;
      EXPECT_EQ(rep->chunks_kept, complete) << what;
      EXPECT_EQ(rep->bytes_dropped, cut - r->readableEnd()) << what;
      auto fixed = mcap::Reader::open(out);
      ASSERT_TRUE(fixed) << fixed.error();
      EXPECT_TRUE(fixed->summaryUsed()) << what;
      EXPECT_FALSE(fixed->truncated()) << what;
      EXPECT_TRUE(fixed->warnings().empty()) << what;
      EXPECT_EQ(fixed->statistics()->message_count, want.size()) << what;
      expectSameMessages(readAll(*fixed), want, what + " recovered");
      EXPECT_FALSE(fs::exists(out + ".partial"));
      ++recovered;
    }
  }
  EXPECT_GT(recovered, 10);
}

TEST(Truncation, ADamagedChunkBeforeTheCutIsDroppedAndNamed) {
  const std::string path = tmp("cut_damaged.mcap");
  mcap::WriterOptions o;
  o.chunk_size = 2000;
  o.compression = mcap::Compression::kNone;
  const Written w = writeFile(path, o, 1, 2, 200, false);
  std::vector<mcap::ChunkIndex> chunks;
  {
    auto r = mcap::Reader::open(path);
    ASSERT_TRUE(r) << r.error();
    chunks = r->chunkIndexes();
  }
  ASSERT_GT(chunks.size(), 6u);
  // Damage chunk 2 (after the chunk that defines the channels), cut inside chunk 5.
  auto b = slurp(path);
  const auto& victim = chunks[2];
  b[recordsStart(victim) + 30] ^= 0xFF;
  const std::uint64_t cut = chunks[5].chunk_start_offset + chunks[5].chunk_length / 2;
  const std::string bad = tmp("cut_damaged_bad.mcap");
  spit(bad, b, cut);

  auto r = mcap::Reader::open(bad);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->truncated());
  EXPECT_EQ(r->chunkIndexes().size(), 5u);  // the damaged one is listed: it is complete
  bool named = false, cut_named = false;
  for (const auto& line : r->warnings()) {
    named = named || contains(line, "offset " + std::to_string(victim.chunk_start_offset) + ": chunk: CRC mismatch");
    cut_named =
        cut_named || (contains(line, "truncated") && contains(line, std::to_string(chunks[5].chunk_start_offset)));
  }
  EXPECT_TRUE(named);
  EXPECT_TRUE(cut_named);

  std::vector<std::pair<std::string, mcap::Message>> want;
  for (std::size_t c = 0; c < 5; ++c) {
    if (c == 2) continue;
    for (const auto& m : w.messages) {
      if (m.second.log_time >= chunks[c].message_start_time && m.second.log_time <= chunks[c].message_end_time) {
        want.push_back(m);
      }
    }
  }
  auto rep = mcap::recover(bad, tmp("cut_damaged_recovered.mcap"));
  ASSERT_TRUE(rep) << rep.error();
  EXPECT_EQ(rep->messages_kept, want.size());
  EXPECT_EQ(rep->chunks_kept, 4u);
  EXPECT_EQ(rep->chunks_dropped, 1u);
  EXPECT_EQ(rep->bytes_dropped, victim.chunk_length + (cut - chunks[5].chunk_start_offset));
  ASSERT_EQ(rep->problems.size(), 1u);
  EXPECT_TRUE(contains(rep->problems[0], "chunk at offset " + std::to_string(victim.chunk_start_offset)));
  auto fixed = mcap::Reader::open(tmp("cut_damaged_recovered.mcap"));
  ASSERT_TRUE(fixed) << fixed.error();
  expectSameMessages(readAll(*fixed), want, "recovered around a damaged chunk");
}

TEST(Truncation, FlushedMessagesSurviveKill9) {
  const std::string path = tmp("killed.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: 100 messages and a flush, 50 more in the open chunk, then SIGKILL.
    auto w = mcap::Writer::open(path);
    if (!w) ::_exit(2);
    if (!w->addChannel({1, 0, "/x", "json", {}})) ::_exit(3);
    for (std::uint32_t i = 0; i < 100; ++i) {
      if (!w->write(makeMessage(1, i, 100 + i, 50))) ::_exit(4);
    }
    if (!w->flush()) ::_exit(5);
    for (std::uint32_t i = 100; i < 150; ++i) {
      if (!w->write(makeMessage(1, i, 100 + i, 50))) ::_exit(6);
    }
    ::raise(SIGKILL);
    ::_exit(7);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->truncated());
  const auto got = readAll(*r);
  ASSERT_EQ(got.size(), 100u);
  for (std::uint32_t i = 0; i < 100; ++i) EXPECT_TRUE(same(got[i].second, makeMessage(1, i, 100 + i, 50)));
  auto rep = mcap::recover(path, tmp("killed_recovered.mcap"));
  ASSERT_TRUE(rep) << rep.error();
  EXPECT_EQ(rep->messages_kept, 100u);
}

TEST(Reader, ReadsAFileWithoutChunksOrSummary) {
  // Spec diagram "Single Message", with DataEnd and a Footer whose summary_start is 0.
  std::vector<std::uint8_t> b(kMagic, kMagic + 8);
  auto u8 = [&](std::uint8_t v) { b.push_back(v); };
  auto u16 = [&](std::uint16_t v) { u8(std::uint8_t(v)), u8(std::uint8_t(v >> 8)); };
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(std::uint8_t(v >> (8 * i)));
  };
  auto u64 = [&](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(std::uint8_t(v >> (8 * i)));
  };
  auto str = [&](const std::string& s) { u32(std::uint32_t(s.size())), b.insert(b.end(), s.begin(), s.end()); };
  auto record = [&](std::uint8_t op, auto&& body) {
    u8(op);
    const std::size_t len_at = b.size();
    u64(0);
    body();
    const std::uint64_t len = b.size() - len_at - 8;
    for (int i = 0; i < 8; ++i) b[len_at + i] = std::uint8_t(len >> (8 * i));
  };
  record(0x01, [&] { str("ros2"), str("hand made"); });
  record(0x03, [&] { u16(4), str("std_msgs/String"), str("ros2msg"), str("string data"); });
  record(0x04, [&] { u16(9), u16(4), str("/chatter"), str("cdr"), u32(0); });
  record(0x05, [&] { u16(9), u32(1), u64(42), u64(41), str("hi"); });
  record(0x80, [&] { str("a private record: skipped"); });
  record(0x0F, [&] { u32(0); });
  record(0x02, [&] { u64(0), u64(0), u32(0); });
  b.insert(b.end(), kMagic, kMagic + 8);
  const std::string path = tmp("handmade.mcap");
  spit(path, b);
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->summaryUsed());
  EXPECT_FALSE(r->truncated());
  EXPECT_EQ(r->header().profile, "ros2");
  EXPECT_EQ(r->schemas().at(4).name, "std_msgs/String");
  EXPECT_EQ(r->channels().at(9).topic, "/chatter");
  const auto got = readAll(*r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].first, "/chatter");
  EXPECT_EQ(got[0].second.log_time, 42u);
  EXPECT_EQ(got[0].second.publish_time, 41u);
  EXPECT_EQ(got[0].second.data, (mcap::Bytes{2, 0, 0, 0, 'h', 'i'}));
  // recover() turns it into a chunked, indexed file.
  auto rep = mcap::recover(path, tmp("handmade_indexed.mcap"));
  ASSERT_TRUE(rep) << rep.error();
  EXPECT_EQ(rep->messages_kept, 1u);
  auto fixed = mcap::Reader::open(tmp("handmade_indexed.mcap"));
  ASSERT_TRUE(fixed) << fixed.error();
  EXPECT_TRUE(fixed->summaryUsed());
  EXPECT_EQ(fixed->chunkIndexes().size(), 1u);
}

// ---- bad input ----

TEST(BadInput, ReaderNamesWhatIsWrong) {
  const std::string text = tmp("notes.txt");
  std::ofstream(text) << "this is not an MCAP file, but it is long enough to have a footer, really it is";
  auto r = mcap::Reader::open(text);
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), text + ": not an MCAP file")) << r.error();

  const std::string empty = tmp("empty.mcap");
  std::ofstream(empty).close();
  r = mcap::Reader::open(empty);
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "empty file")) << r.error();

  r = mcap::Reader::open(tmp("missing.mcap"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "missing.mcap: cannot open (No such file or directory)")) << r.error();

  r = mcap::Reader::open(testDir().string());
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "not a regular file")) << r.error();

  r = mcap::Reader::open("");
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "path is empty")) << r.error();

  std::vector<std::uint8_t> v2(kMagic, kMagic + 8);
  v2[5] = '1';
  v2.resize(64, 0);
  spit(tmp("v1.mcap"), v2);
  r = mcap::Reader::open(tmp("v1.mcap"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "major version '1' is not supported")) << r.error();

  std::vector<std::uint8_t> no_header(kMagic, kMagic + 8);
  no_header.push_back(0x05);
  no_header.resize(40, 0);
  spit(tmp("noheader.mcap"), no_header);
  r = mcap::Reader::open(tmp("noheader.mcap"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "the first record is Message (0x05), expected Header")) << r.error();
}

TEST(BadInput, WriterRefusesWhatTheSpecForbids) {
  auto w = mcap::Writer::open(tmp("refuse.mcap"));
  ASSERT_TRUE(w) << w.error();
  auto s = w->write(makeMessage(3, 0, 1, 1));
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "refuse.mcap: message on channel 3: no such channel")) << s.error();
  s = w->addChannel({1, 7, "/a", "cdr", {}});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "channel 1 ('/a'): schema_id 7 was not added")) << s.error();
  s = w->addSchema({0, "zero", "omgidl", {}});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "id 0 is reserved")) << s.error();
  ASSERT_TRUE(w->addSchema({7, "seven", "omgidl", {}}));
  s = w->addSchema({7, "again", "omgidl", {}});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "schema 7: id already added (as 'seven')")) << s.error();
  s = w->addSchema({8, "nothing", "", mcap::toBytes("x")});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "data must be empty when encoding is empty")) << s.error();
  ASSERT_TRUE(w->addChannel({1, 7, "/a", "cdr", {}}));
  s = w->addChannel({1, 7, "/b", "cdr", {}});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "channel 1 ('/b'): id already added (topic '/a')")) << s.error();
  s = w->addChannel({2, 0, "/bad\xff", "cdr", {}});
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "topic is not valid UTF-8")) << s.error();
  s = w->addMetadata("m", {{"k", std::string("\xc0\xaf")}});  // overlong '/'
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "metadata['k'] is not valid UTF-8")) << s.error();
  ASSERT_TRUE(w->addMetadata("m", {{"k", "ünïcödé ✓ 🤖"}}));
  ASSERT_TRUE(w->close());
  s = w->write(makeMessage(1, 0, 1, 1));
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error(), "writer is closed")) << s.error();
}

TEST(BadInput, WriterNamesPathsItCannotWrite) {
  auto w = mcap::Writer::open("");
  ASSERT_FALSE(w);
  EXPECT_TRUE(contains(w.error(), "output path is empty")) << w.error();

  w = mcap::Writer::open(tmp("no/such/dir/x.mcap"));
  ASSERT_FALSE(w);
  EXPECT_TRUE(contains(w.error(), "no/such/dir/x.mcap: cannot create (No such file or directory)")) << w.error();

  w = mcap::Writer::open(testDir().string());
  ASSERT_FALSE(w);
  EXPECT_TRUE(contains(w.error(), "cannot create (Is a directory)")) << w.error();

  // A full disk: /dev/full fails every write with ENOSPC.
  if (fs::exists("/dev/full")) {
    w = mcap::Writer::open("/dev/full");
    ASSERT_FALSE(w);
    EXPECT_TRUE(contains(w.error(), "/dev/full: write failed (No space left on device)")) << w.error();
  }

  mcap::WriterOptions bad_library;
  bad_library.library = "\xfe";
  w = mcap::Writer::open(tmp("lib.mcap"), bad_library);
  ASSERT_FALSE(w);
  EXPECT_TRUE(contains(w.error(), "header.library is not valid UTF-8")) << w.error();

  auto rep = mcap::recover(tmp("missing.mcap"), tmp("out.mcap"));
  ASSERT_FALSE(rep);
  EXPECT_TRUE(contains(rep.error(), "missing.mcap: cannot open")) << rep.error();
  const std::string path = tmp("same.mcap");
  writeFile(path, {}, 1, 1, 3, false);
  rep = mcap::recover(path, path);
  ASSERT_FALSE(rep);
  EXPECT_TRUE(contains(rep.error(), "are the same file")) << rep.error();
}

}  // namespace
