// Integration: a real logger process of one DDS vendor (ECE_SERVICE_BIN) and a publisher
// linked with the other vendor's bus. Domains ECE_DOMAIN_BASE + 0..3 (46-49 for the Fast DDS
// client, 56-59 for Cyclone DDS); every process started is reaped by PID.
#include "common/bus/bus.hpp"
#include "common/mcap/mcap.hpp"
#include "tests/support/service_process.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <set>
#include <thread>

namespace {

using namespace std::chrono_literals;
namespace bus = ece::bus;
namespace fs = std::filesystem;
namespace mcap = ece::mcap;
using Bytes = std::vector<std::uint8_t>;

// A topic outside the registry with a registered type; reliable and transient local, so
// the samples written before the logger discovers the topic reach it too.
constexpr bus::TopicSpec kExtraOrders{"logger_test/orders", "ece::msg::TaskOrder", bus::QosProfile::kEvent,
                                      "not in the registry"};

std::shared_ptr<bus::Participant> client(int domain) {
  bus::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "logger_test";
  return bus::createParticipant(o);
}

std::unique_ptr<ece::test::ChildProcess> startLogger(int domain, const std::string& name, const std::string& out_dir,
                                                     const std::string& flush_s, std::vector<std::string> more = {}) {
  std::vector<std::string> args{
      "--set", "output_dir=" + out_dir, "--set", "prefix=test", "--set", "flush_interval_s=" + flush_s,
      "--set", "discover_s=0.2",        "--set", "live_port=0"};
  args.insert(args.end(), more.begin(), more.end());
  return ece::test::startService("logger", domain, name, args);
}

bool waitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return pred();
}

// The one .mcap file the logger writes in `dir` ("" until it exists).
std::string mcapIn(const std::string& dir) {
  std::string found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".mcap") found = e.path().string();
  }
  return found;
}

// Messages on `topic` in the file as it is on disk now (a file being written is read up to
// its last complete record).
std::vector<mcap::Message> messagesOn(const std::string& path, const std::string& topic) {
  std::vector<mcap::Message> out;
  auto r = mcap::Reader::open(path);
  if (!r) return out;
  mcap::ReadOptions o;
  o.topics = {topic};
  (void)r->forEachMessage([&](const mcap::Channel&, const mcap::Message& m) { out.push_back(m); }, o);
  return out;
}

ece::msg::ExecutionEvent event(int i) {
  ece::msg::ExecutionEvent e;
  e.header().stamp(bus::timeNow());
  e.header().frame_id("world");
  e.plan_id("plan-" + std::to_string(i));
  e.type(ece::msg::EXEC_MODE_SWITCHED);
  e.mode("mode_" + std::to_string(i));
  e.detail(std::string(static_cast<std::size_t>(i % 17), 'x'));
  return e;
}

ece::msg::TaskOrder order(const std::string& id, std::uint32_t count) {
  ece::msg::TaskOrder o;
  o.header().stamp(bus::timeNow());
  o.order_id(id);
  o.object_type("tennis_ball_60g");
  o.count(count);
  o.source("bin");
  o.destination("tote");
  return o;
}

// Publishes `msg` and returns the serialized sample. On the wire it is padded to a multiple
// of 4 bytes (by a Cyclone writer with uninitialized bytes); the logger drops that padding
// for types of our IDL, so the recorded message must be exactly these bytes.
template <class T>
Bytes publish(bus::Publisher<T>& pub, const T& msg) {
  Bytes b = bus::toCdr(msg);
  EXPECT_TRUE(pub.publishSerialized(b));
  return b;
}

// A volatile topic delivers only what is written after the logger's reader matched our
// writer, and discovery is asymmetric: probe until one probe is in the file. Returns the
// probes' bytes.
template <class T>
std::set<Bytes> probeUntilRecorded(bus::Publisher<T>& pub, const std::function<T(int)>& make, const std::string& path,
                                   const std::string& topic) {
  std::set<Bytes> probes;
  for (int k = 0; k < 100; ++k) {
    probes.insert(publish(pub, make(k)));
    std::this_thread::sleep_for(200ms);
    if (!messagesOn(path, topic).empty()) return probes;
  }
  ADD_FAILURE() << "no probe on " << topic << " reached " << path;
  return probes;
}

TEST(LoggerService, RecordsEverySampleByteIdenticalInOrderAndClosesTheFileOnSigterm) {
  const int domain = ECE_DOMAIN_BASE + 0;
  const std::string out = ece::test::freshTempDir("logger", "sigterm_out");
  auto service = startLogger(domain, "sigterm", out, "0.2");
  auto p = client(domain);
  ASSERT_EQ(std::string(p->vendor()), ECE_CLIENT_VENDOR);
  bus::Subscriber<ece::msg::Heartbeat> heartbeats(*p, bus::topics::kHeartbeat);
  ece::test::expectHeartbeatFromOtherVendor(heartbeats, "logger", ECE_CLIENT_VENDOR);
  std::string path;
  ASSERT_TRUE(waitFor([&] { return !(path = mcapIn(out)).empty(); }, 10s)) << service->output();
  // The file exists before its log line is written and read back: wait for the line too.
  EXPECT_TRUE(waitFor([&] { return service->output().find("writing " + path) != std::string::npos; }, 5s))
      << service->output();

  // 200 events on a registry topic (reliable, transient local, keep last 1000).
  bus::Publisher<ece::msg::ExecutionEvent> events(*p, bus::topics::kExecutionEvents);
  ASSERT_TRUE(events.waitForSubscribers(1, 20s)) << service->output();
  std::vector<Bytes> sent_events;
  for (int i = 0; i < 200; ++i) sent_events.push_back(publish(events, event(i)));

  // A few on a topic that only discovery shows.
  bus::Publisher<ece::msg::TaskOrder> extra(*p, kExtraOrders);
  std::vector<Bytes> sent_extra;
  for (int i = 0; i < 5; ++i) sent_extra.push_back(publish(extra, order("extra-" + std::to_string(i), i + 1)));
  ASSERT_TRUE(extra.waitForSubscribers(1, 20s)) << "the logger did not subscribe to a discovered topic\n"
                                                << service->output();

  // 100 orders on a volatile keep-all registry topic, after a probe got through.
  bus::Publisher<ece::msg::TaskOrder> orders(*p, bus::topics::kTaskOrder);
  ASSERT_TRUE(orders.waitForSubscribers(1, 20s)) << service->output();
  const auto probes = probeUntilRecorded<ece::msg::TaskOrder>(
      orders, [](int k) { return order("probe-" + std::to_string(k), 1); }, path, "ece/task/order");
  std::vector<Bytes> sent_orders;
  for (int i = 0; i < 100; ++i) sent_orders.push_back(publish(orders, order("o-" + std::to_string(i), 3)));

  // Everything is in the file (flushed every 0.2 s) before the logger is asked to stop.
  ASSERT_TRUE(waitFor(
      [&] {
        return messagesOn(path, "ece/execution_events").size() >= 200 &&
               messagesOn(path, "logger_test/orders").size() >= 5 &&
               messagesOn(path, "ece/task/order").size() >= 100 + 1;
      },
      30s))
      << service->output();
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(15s)) << service->output();
  EXPECT_EQ(service->exitCode(), 0) << service->output();

  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->summaryUsed()) << "the summary was written at SIGTERM";
  EXPECT_FALSE(r->truncated());
  std::map<std::string, mcap::Channel> channels;
  for (const auto& [id, c] : r->channels()) channels[c.topic] = c;
  // Every registry topic has a channel, with its profile and its type's omgidl schema.
  ASSERT_TRUE(channels.count("ece/execution_events"));
  const auto& ev = channels.at("ece/execution_events");
  EXPECT_EQ(ev.message_encoding, "cdr");
  EXPECT_EQ(ev.metadata.at("qos"), "event");
  EXPECT_EQ(ev.metadata.at("type"), "ece::msg::ExecutionEvent");
  EXPECT_EQ(r->schemas().at(ev.schema_id).name, "ece::msg::ExecutionEvent");
  EXPECT_EQ(r->schemas().at(ev.schema_id).encoding, "omgidl");
  // The events came from one writer: its channel (the topic's last) names it; its messages'
  // sequence numbers are the writer's (checked below: 1..200).
  ASSERT_TRUE(ev.metadata.count("writer_guid")) << "no writer channel for ece/execution_events";
  EXPECT_EQ(ev.metadata.at("writer_guid").size(), 32u);
  EXPECT_EQ(ev.metadata.at("writer_vendor"), ECE_CLIENT_VENDOR);
  EXPECT_EQ(channels.at("ece/task/order").metadata.at("qos"), "command");
  EXPECT_EQ(channels.at("ece/heartbeat").metadata.at("qos"), "sensor");
  EXPECT_TRUE(channels.count("ece/points"));
  const auto& ex = channels.at("logger_test/orders");
  EXPECT_EQ(ex.metadata.at("discovered"), "true");
  EXPECT_EQ(ex.metadata.at("qos"), "reliable transient_local keep_all");
  EXPECT_EQ(ex.metadata.at("type"), "ece::msg::TaskOrder");
  EXPECT_EQ(r->schemas().at(ex.schema_id).name, "ece::msg::TaskOrder");

  const auto got_events = messagesOn(path, "ece/execution_events");
  ASSERT_EQ(got_events.size(), sent_events.size());
  for (std::size_t i = 0; i < sent_events.size(); ++i) {
    EXPECT_EQ(got_events[i].data, sent_events[i]) << i;
    EXPECT_EQ(got_events[i].sequence, i + 1) << i;
    EXPECT_GE(got_events[i].log_time, got_events[i].publish_time - 1'000'000'000) << i;  // publish_time: source stamp
  }
  const auto got_extra = messagesOn(path, "logger_test/orders");
  ASSERT_EQ(got_extra.size(), sent_extra.size());
  for (std::size_t i = 0; i < sent_extra.size(); ++i) EXPECT_EQ(got_extra[i].data, sent_extra[i]) << i;
  auto got_orders = messagesOn(path, "ece/task/order");
  std::size_t first = 0;
  while (first < got_orders.size() && probes.count(got_orders[first].data)) ++first;
  ASSERT_EQ(got_orders.size() - first, sent_orders.size());
  for (std::size_t i = 0; i < sent_orders.size(); ++i) EXPECT_EQ(got_orders[first + i].data, sent_orders[i]) << i;

  const std::string log = service->output();
  EXPECT_NE(log.find("ece/execution_events (ece::msg::ExecutionEvent): 200 messages"), std::string::npos) << log;
  EXPECT_NE(log.find("logger_test/orders (ece::msg::TaskOrder): 5 messages"), std::string::npos) << log;
}

TEST(LoggerService, AKilledLoggerLeavesEverySampleOfBeforeTheLastFlush) {
  const int domain = ECE_DOMAIN_BASE + 1;
  const std::string out = ece::test::freshTempDir("logger", "sigkill_out");
  auto service = startLogger(domain, "sigkill", out, "0.5");
  auto p = client(domain);
  std::string path;
  ASSERT_TRUE(waitFor([&] { return !(path = mcapIn(out)).empty(); }, 10s)) << service->output();
  bus::Publisher<ece::msg::ExecutionEvent> events(*p, bus::topics::kExecutionEvents);
  ASSERT_TRUE(events.waitForSubscribers(1, 20s)) << service->output();
  const auto probes = probeUntilRecorded<ece::msg::ExecutionEvent>(
      events, [](int k) { return event(1000 + k); }, path, "ece/execution_events");
  std::vector<Bytes> sent;
  for (int i = 0; i < 100; ++i) sent.push_back(publish(events, event(i)));
  // More than two flush intervals (0.5 s) pass, then the logger dies without closing.
  std::this_thread::sleep_for(2500ms);
  service->signal(SIGKILL);
  ASSERT_TRUE(service->waitExit(10s));
  EXPECT_EQ(service->exitCode(), 128 + SIGKILL);

  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->truncated()) << "no summary after kill -9";
  const auto check = [&](const std::string& file) {
    const auto got = messagesOn(file, "ece/execution_events");
    std::size_t first = 0;
    while (first < got.size() && probes.count(got[first].data)) ++first;
    ASSERT_EQ(got.size() - first, sent.size()) << file;
    for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(got[first + i].data, sent[i]) << file << " " << i;
  };
  check(path);
  const std::string recovered = out + "/recovered.mcap";
  auto rep = mcap::recover(path, recovered);
  ASSERT_TRUE(rep) << rep.error();
  EXPECT_TRUE(rep->input_truncated);
  auto whole = mcap::Reader::open(recovered);
  ASSERT_TRUE(whole) << whole.error();
  EXPECT_FALSE(whole->truncated());
  check(recovered);
}

TEST(LoggerService, AWriterItsReaderCannotMatchIsNamedOnHealth) {
  const int domain = ECE_DOMAIN_BASE + 2;
  const std::string out = ece::test::freshTempDir("logger", "unmatched_out");
  auto service = startLogger(domain, "unmatched", out, "0.2");
  auto p = client(domain);
  bus::Subscriber<ece::msg::Health> health(*p, bus::topics::kHealth);
  // ece/task/order is reliable in the registry; a best-effort writer does not match the
  // logger's reliable reader. Discovery shows the writer's QoS, and the logger says so.
  constexpr bus::TopicSpec kBestEffortOrders{"ece/task/order", "ece::msg::TaskOrder", bus::QosProfile::kSensor, ""};
  bus::Publisher<ece::msg::TaskOrder> orders(*p, kBestEffortOrders);
  const auto h =
      ece::test::waitHealth(health, "input:ece/task/order", "is best effort, the logger's reader reliable", 20s);
  ASSERT_TRUE(h) << service->output();
  EXPECT_EQ(h->level(), ece::msg::HEALTH_WARN);
  EXPECT_NE(h->message().find("(" + std::string(ECE_CLIENT_VENDOR) + ")"), std::string::npos) << h->message();
  EXPECT_NE(h->message().find("its samples are not recorded"), std::string::npos) << h->message();
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(15s)) << service->output();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
}

TEST(LoggerService, AFullDiskStopsTheRecordingAndSaysSoOnHealth) {
  const int domain = ECE_DOMAIN_BASE + 3;
  const std::string out = ece::test::freshTempDir("logger", "full_out");
  // The logger inherits a 20 MiB file size limit (above Fast DDS's 16 MiB shared-memory
  // segment) and an ignored SIGXFSZ, so its writes past 20 MiB fail with EFBIG as a full
  // disk's fail with ENOSPC. This process gets its own limit back at once.
  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit limit = old_limit;
  limit.rlim_cur = 20u << 20;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  auto service = startLogger(domain, "full", out, "0.2", {"--set", "compression=none", "--set", "chunk_mb=0.25"});
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  auto p = client(domain);
  bus::Subscriber<ece::msg::Health> health(*p, bus::topics::kHealth);
  bus::Subscriber<ece::msg::Heartbeat> heartbeats(*p, bus::topics::kHeartbeat);
  std::string path;
  ASSERT_TRUE(waitFor([&] { return !(path = mcapIn(out)).empty(); }, 10s)) << service->output();
  bus::Publisher<ece::msg::RobotCommand> commands(*p, bus::topics::kRobotCommand);
  ASSERT_TRUE(commands.waitForSubscribers(1, 20s)) << service->output();
  const auto command = [](int k, std::size_t n) {
    ece::msg::RobotCommand c;
    c.header().stamp(bus::timeNow());
    c.sequence_number(static_cast<std::uint64_t>(k));
    c.positions(std::vector<double>(n, 0.25 * k));
    return c;
  };
  (void)probeUntilRecorded<ece::msg::RobotCommand>(
      commands, [&](int k) { return command(k, 1); }, path, "ece/robot_command");
  // 30 commands of 1 MiB: past the limit.
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(commands.publish(command(100 + k, 131072)));
    std::this_thread::sleep_for(20ms);
  }
  const auto h = ece::test::waitHealth(health, "recorder", "File too large", 60s);
  ASSERT_TRUE(h) << service->output();
  EXPECT_EQ(h->level(), ece::msg::HEALTH_ERROR);
  EXPECT_NE(h->message().find(path + ": write failed (File too large); recording stopped"), std::string::npos)
      << h->message();
  // The process goes on (heartbeats) and exits 1 at SIGTERM: its log is incomplete.
  EXPECT_TRUE(service->running());
  std::optional<ece::msg::Heartbeat> hb;
  for (int i = 0; i < 30 && !(hb && hb->process() == "logger"); ++i) hb = heartbeats.takeFor(100ms);
  EXPECT_TRUE(hb && hb->process() == "logger");
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(15s)) << service->output();
  EXPECT_EQ(service->exitCode(), 1) << service->output();
  // What was flushed before the failure is readable.
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->truncated());
  EXPECT_LE(std::filesystem::file_size(path), std::uintmax_t(20) << 20);
  EXPECT_GE(messagesOn(path, "ece/robot_command").size(), 2u);
}

}  // namespace
