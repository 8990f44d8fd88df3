// `ece`: inspect and poke the running system, like `ros2 topic`.
//   ece topic list [--wait S]            topics seen on the domain, with types and vendors
//   ece topic echo TOPIC [--count N]     samples decoded as JSON, one per line
//   ece topic hz TOPIC [--duration S]    message rate
//   ece topic pub TOPIC JSON [--count N] publish a JSON value (missing fields are zero)
// Types come from the topic registry (common/bus/topics.hpp) or --type; decoding uses the
// IDL at run time, so every message type works without per-type code.
#include "common/bus/bus.hpp"
#include "common/core/paths.hpp"
#include "common/idl/dynamic.hpp"

#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <map>
#include <set>

namespace bus = ece::bus;
using namespace std::chrono_literals;

namespace {

struct Common {
  int domain = -1;
  std::string type;
  double timeout_s = 0;
};

const ece::idl::TypeRegistry& registry() {
  static auto reg = ece::idl::TypeRegistry::fromDirectory(ece::dataPath("idl"));
  return reg;
}

std::shared_ptr<bus::Participant> participant(const Common& c) {
  bus::ParticipantOptions o;
  o.domain_id = c.domain;
  o.name = "ece-cli";
  return bus::createParticipant(o);
}

// Type and QoS of a topic: the registry's, else --type, else what discovery shows.
struct Resolved {
  std::string type;
  bus::Qos qos;
};

Resolved resolve(bus::Participant& p, const std::string& topic, const Common& c) {
  Resolved r;
  // A best-effort volatile reader matches every writer; registry topics use their profile so
  // that state topics deliver their latest value.
  r.qos = {bus::Reliability::kBestEffort, bus::Durability::kVolatile, bus::History::kKeepLast, 100};
  if (const auto* spec = bus::findTopic(topic)) {
    r.type = std::string(spec->type);
    r.qos = bus::qosFor(spec->qos);
    if (r.qos.history == bus::History::kKeepLast) r.qos.depth = std::max(r.qos.depth, 100);
  }
  if (!c.type.empty()) r.type = c.type;
  if (r.type.empty()) {
    bus::waitUntil(
        [&] {
          for (const auto& e : p.discoveredEndpoints()) {
            if (e.topic == topic && e.is_writer) return r.type = e.type, true;
          }
          return false;
        },
        3s);
  }
  if (r.type.empty())
    throw std::runtime_error("topic '" + topic + "' is not in the registry and no writer was seen; pass --type");
  if (!registry().find(r.type)) throw std::runtime_error("type '" + r.type + "' is not defined in the IDL");
  return r;
}

int list(const Common& c, double wait_s) {
  auto p = participant(c);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(wait_s * 1000)));
  struct Row {
    std::string type;
    int writers = 0, readers = 0;
    std::set<std::string> vendors;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : p->discoveredEndpoints()) {
    if (e.topic.rfind("DCPS", 0) == 0) continue;  // builtin topics
    auto& r = rows[e.topic];
    r.type = e.type;
    (e.is_writer ? r.writers : r.readers)++;
    r.vendors.insert(e.vendor);
  }
  for (const auto& [topic, r] : rows) {
    std::string vendors;
    for (const auto& v : r.vendors) vendors += (vendors.empty() ? "" : ",") + v;
    std::cout << std::left << std::setw(28) << topic << " " << std::setw(40) << r.type << " writers=" << r.writers
              << " readers=" << r.readers << " vendors=" << vendors
              << (bus::findTopic(topic) ? "" : " (not in registry)") << "\n";
  }
  return 0;
}

int echo(const Common& c, const std::string& topic, int count, std::size_t max_array) {
  auto p = participant(c);
  const auto r = resolve(*p, topic, c);
  const auto* type = registry().find(r.type);
  std::mutex m;
  std::condition_variable cv;
  int seen = 0;
  auto reader = p->createReader(topic, r.type, r.qos, [&](const bus::RawView& s) {
    std::lock_guard lock(m);
    if (count > 0 && seen >= count) return;
    try {
      std::cout << ece::idl::decode(*type, s.data, s.size, max_array).dump() << std::endl;
    } catch (const ece::Error& e) {
      std::cerr << "undecodable sample on " << topic << ": " << e.what() << "\n";
    }
    ++seen;
    cv.notify_all();
  });
  std::unique_lock lock(m);
  auto done = [&] { return count > 0 && seen >= count; };
  if (c.timeout_s > 0) {
    cv.wait_for(lock, std::chrono::milliseconds(static_cast<int>(c.timeout_s * 1000)), done);
  } else {
    cv.wait(lock, done);
  }
  return count > 0 && seen < count ? 1 : 0;
}

int hz(const Common& c, const std::string& topic, double duration_s) {
  auto p = participant(c);
  const auto r = resolve(*p, topic, c);
  std::atomic<int> n{0};
  auto reader = p->createReader(topic, r.type, r.qos, [&](const bus::RawView&) { ++n; });
  const auto start = std::chrono::steady_clock::now();
  int last = 0;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < duration_s) {
    std::this_thread::sleep_for(1s);
    const int now = n.load();
    std::cout << "{\"topic\":\"" << topic << "\",\"rate_hz\":" << (now - last) << ",\"total\":" << now << "}"
              << std::endl;
    last = now;
  }
  return 0;
}

int pub(const Common& c, const std::string& topic, const std::string& json, int count, double rate_hz) {
  auto p = participant(c);
  const auto r = resolve(*p, topic, c);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(json);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(std::string("JSON argument: ") + e.what());
  }
  const auto bytes = ece::idl::encode(*registry().find(r.type), value);
  bus::Qos q = r.qos;
  auto writer = p->createWriter(topic, r.type, q);
  // Give subscribers a moment to match so the first sample is not lost.
  bus::waitUntil([&] { return writer->matchedReaders() > 0; },
                 std::chrono::milliseconds(static_cast<int>((c.timeout_s > 0 ? c.timeout_s : 2) * 1000)));
  std::this_thread::sleep_for(100ms);
  for (int i = 0; i < count; ++i) {
    if (!writer->write(bytes.data(), bytes.size())) throw std::runtime_error("write failed");
    if (i + 1 < count) std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(1e6 / rate_hz)));
  }
  std::cerr << "published " << count << " sample(s) of " << r.type << " on " << topic << " to "
            << writer->matchedReaders() << " reader(s)\n";
  std::this_thread::sleep_for(300ms);  // reliable writers: let acknowledgements arrive
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE command-line tool"};
  app.require_subcommand(1);
  Common c;
  app.add_option("--domain", c.domain, "DDS domain id (default $ECE_DOMAIN_ID, $ROS_DOMAIN_ID, 0)");
  auto* topic_cmd = app.add_subcommand("topic", "topic verbs");
  topic_cmd->require_subcommand(1);
  double wait_s = 2.0;
  auto* list_cmd = topic_cmd->add_subcommand("list", "topics seen on the domain");
  list_cmd->add_option("--wait", wait_s, "seconds of discovery before printing");
  std::string topic, json;
  int count = 0;
  std::size_t max_array = 32;
  auto* echo_cmd = topic_cmd->add_subcommand("echo", "print samples as JSON");
  echo_cmd->add_option("topic", topic)->required();
  echo_cmd->add_option("--type", c.type, "type name when the topic is not in the registry");
  echo_cmd->add_option("--count", count, "stop after N samples (0: run until interrupted)");
  echo_cmd->add_option("--timeout", c.timeout_s, "give up after S seconds (exit 1 if --count not reached)");
  echo_cmd->add_option("--max-array", max_array, "print longer numeric arrays as \"<N elements>\" (0: everything)");
  double duration = 5;
  auto* hz_cmd = topic_cmd->add_subcommand("hz", "message rate");
  hz_cmd->add_option("topic", topic)->required();
  hz_cmd->add_option("--type", c.type);
  hz_cmd->add_option("--duration", duration, "seconds to measure");
  int pub_count = 1;
  double rate = 10;
  auto* pub_cmd = topic_cmd->add_subcommand("pub", "publish a JSON value");
  pub_cmd->add_option("topic", topic)->required();
  pub_cmd->add_option("json", json)->required();
  pub_cmd->add_option("--type", c.type);
  pub_cmd->add_option("--count", pub_count, "samples to publish");
  pub_cmd->add_option("--rate", rate, "samples per second");
  pub_cmd->add_option("--timeout", c.timeout_s, "seconds to wait for a subscriber first");
  CLI11_PARSE(app, argc, argv);
  try {
    if (list_cmd->parsed()) return list(c, wait_s);
    if (echo_cmd->parsed()) return echo(c, topic, count, max_array);
    if (hz_cmd->parsed()) return hz(c, topic, duration);
    if (pub_cmd->parsed()) return pub(c, topic, json, pub_count, rate);
  } catch (const std::exception& e) {
    std::cerr << "ece: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
