// Raw samples and their source on one vendor, writer and reader in one process (Cyclone
// delivers locally, Fast DDS over shared memory: the local profile turns intra-process
// delivery off): the writer GUID is the one discovery reports, the vendor is the writer's,
// sequence numbers count the writer's samples from 1, and the bytes are the ones written
// (padded to 4). Typed messages written in place keep the bytes toCdr gives.
// Built once per vendor (ECE_TEST_DOMAIN differs); the cross-vendor pairs, in two
// processes, are interop_source_*.
#include "common/bus/bus.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <vector>

namespace {

using namespace std::chrono_literals;
namespace bus = ece::bus;

std::shared_ptr<bus::Participant> participant(const std::string& name) {
  bus::ParticipantOptions o;
  o.domain_id = ECE_TEST_DOMAIN;
  o.name = name;
  return bus::createParticipant(o);
}

// Durable and reliable: every sample reaches the reader, however late it matches.
const bus::Qos kQos{bus::Reliability::kReliable, bus::Durability::kTransientLocal, bus::History::kKeepLast, 100};

struct Got {
  std::string guid, vendor, type;
  std::int64_t sequence_number = 0;
  std::int64_t source_timestamp_ns = 0;
  std::vector<std::uint8_t> bytes;
};

class Collector {
 public:
  bus::RawCallback callback() {
    return [this](const bus::RawView& v) {
      std::lock_guard lock(mutex_);
      got_.push_back({std::string(v.writer_guid), std::string(v.vendor), std::string(v.type), v.sequence_number,
                      v.source_timestamp_ns, std::vector<std::uint8_t>(v.data, v.data + v.size)});
    };
  }
  std::vector<Got> waitFor(std::size_t n) {
    bus::waitUntil(
        [&] {
          std::lock_guard lock(mutex_);
          return got_.size() >= n;
        },
        10s);
    std::lock_guard lock(mutex_);
    return got_;
  }

 private:
  std::mutex mutex_;
  std::vector<Got> got_;
};

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ece::msg::Heartbeat heartbeat(int i) {
  ece::msg::Heartbeat h;
  h.process("source_test");
  h.sequence_number(static_cast<std::uint64_t>(i));
  h.uptime(0.5 * i);
  return h;
}

// The writer on `topic` as the reader's participant discovered it.
std::optional<bus::EndpointInfo> discoveredWriter(const bus::Participant& p, const std::string& topic) {
  std::optional<bus::EndpointInfo> found;
  bus::waitUntil(
      [&] {
        for (const auto& e : p.discoveredEndpoints()) {
          if (e.is_writer && e.topic == topic) found = e;
        }
        return found.has_value();
      },
      10s);
  return found;
}

TEST(BusSource, RawSamplesCarryTheWritersGuidVendorAndSequenceNumbers) {
  auto pw = participant("source-writer");
  auto pr = participant("source-reader");
  const std::string topic = "test/source/raw", type = "ece::msg::Heartbeat";
  auto writer = pw->createWriter(topic, type, kQos);
  Collector c;
  auto reader = pr->createReader(topic, type, kQos, c.callback());
  const std::int64_t t0 = nowNs();
  std::vector<std::vector<std::uint8_t>> sent;
  for (int i = 0; i < 5; ++i) {
    sent.push_back(bus::toCdr(heartbeat(i)));
    ASSERT_TRUE(writer->write(sent.back().data(), sent.back().size()));
  }
  const auto got = c.waitFor(5);
  const std::int64_t t1 = nowNs();
  ASSERT_EQ(got.size(), 5u);
  const auto w = discoveredWriter(*pr, topic);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->vendor, pw->vendor());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_EQ(got[i].guid, w->guid);
    EXPECT_EQ(got[i].vendor, pw->vendor());
    EXPECT_EQ(got[i].type, type);
    EXPECT_EQ(got[i].sequence_number, static_cast<std::int64_t>(i) + 1);
    EXPECT_GE(got[i].source_timestamp_ns, t0 - 1000000);
    EXPECT_LE(got[i].source_timestamp_ns, t1 + 1000000);
    // The bytes sent, then at most 3 zero bytes: the wire pads a payload to 4 bytes (sent
    // 73, received 76 between two Fast DDS participants over shared memory).
    const auto& b = got[i].bytes;
    ASSERT_GE(b.size(), sent[i].size());
    EXPECT_LE(b.size() - sent[i].size(), 3u);
    EXPECT_TRUE(std::equal(sent[i].begin(), sent[i].end(), b.begin()));
    EXPECT_TRUE(std::all_of(b.begin() + static_cast<std::ptrdiff_t>(sent[i].size()), b.end(),
                            [](std::uint8_t x) { return x == 0; }));
  }
}

TEST(BusSource, TypedMessagesWrittenInPlaceAreTheBytesToCdrGives) {
  auto pw = participant("inplace-writer");
  auto pr = participant("inplace-reader");
  const bus::TopicSpec spec{"test/source/cloud", "ece::msg::PointCloud", bus::QosProfile::kState, ""};
  bus::Publisher<ece::msg::PointCloud> pub(*pw, spec);
  Collector raw;
  auto reader = pr->createReader(std::string(spec.name), std::string(spec.type), bus::qosFor(spec.qos), raw.callback());
  bus::Subscriber<ece::msg::PointCloud> typed(*pr, spec);
  ece::msg::PointCloud cloud;
  cloud.header().frame_id("camera");
  cloud.point_step(16);
  cloud.width(65536);
  cloud.height(1);
  cloud.row_step(16 * 65536);
  cloud.data().resize(16 * 65536);  // 1 MiB: fragmented on both vendors
  for (std::size_t k = 0; k < cloud.data().size(); ++k) cloud.data()[k] = static_cast<std::uint8_t>(k * 7);
  ASSERT_TRUE(pub.publish(cloud));
  const auto got = raw.waitFor(1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].bytes, bus::toCdr(cloud));
  EXPECT_EQ(got[0].sequence_number, 1);
  auto decoded = typed.takeFor(10s);
  ASSERT_TRUE(decoded);
  EXPECT_EQ(*decoded, cloud);
}

// Fails to encode: the vendor gets nothing to send.
class BrokenEncoder final : public bus::SampleEncoder {
 public:
  std::size_t maxSize() const override { return 64; }
  std::size_t encode(std::uint8_t*, std::size_t) const override { return 0; }
};

TEST(BusSource, RefusedSamplesAreNotSentAndBadBytesAreReportedNotDelivered) {
  auto pw = participant("refuse-writer");
  auto pr = participant("refuse-reader");
  const bus::TopicSpec spec{"test/source/refuse", "ece::msg::Heartbeat", bus::QosProfile::kEvent, ""};
  auto writer = pw->createWriter(std::string(spec.name), std::string(spec.type), bus::qosFor(spec.qos));
  EXPECT_FALSE(writer->write(BrokenEncoder()));
  const std::uint8_t short_sample[2] = {0, 1};
  EXPECT_FALSE(writer->write(short_sample, sizeof short_sample));

  std::mutex m;
  std::vector<std::string> errors;
  std::vector<std::uint64_t> delivered;
  bus::Subscriber<ece::msg::Heartbeat> sub(
      *pr, spec,
      [&](ece::msg::Heartbeat&& h) {
        std::lock_guard lock(m);
        delivered.push_back(h.sequence_number());
      },
      [&](const std::string& e) {
        std::lock_guard lock(m);
        errors.push_back(e);
      });
  // Not a Heartbeat: the header is fine, the body ends inside the first string's length.
  const std::uint8_t bad[] = {0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 9};
  ASSERT_TRUE(writer->write(bad, sizeof bad));
  const auto good = bus::toCdr(heartbeat(7));
  ASSERT_TRUE(writer->write(good.data(), good.size()));
  ASSERT_TRUE(bus::waitUntil(
      [&] {
        std::lock_guard lock(m);
        return !delivered.empty() && !errors.empty();
      },
      10s));
  std::lock_guard lock(m);
  EXPECT_EQ(delivered, std::vector<std::uint64_t>{7});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("test/source/refuse"), std::string::npos) << errors[0];
  EXPECT_EQ(sub.rejected(), 1u);
  EXPECT_EQ(sub.received(), 1u);
}

}  // namespace
