// `ece`: inspect and poke the running system, like `ros2 topic` and `ros2 service call`.
//   ece topic list [--wait S]                   topics seen on the domain, with types and vendors
//   ece topic echo TOPIC [--count N] [--timeout S] [--max-array N] [--type T]
//                                               samples decoded as JSON, one per line
//   ece topic hz TOPIC [--duration S] [--type T]
//                                               message rate, one JSON line per second
//   ece topic pub TOPIC (JSON | - | --file F|-) [--count N] [--rate HZ] [--timeout S] [--type T] [--strict]
//                                               publish a JSON value (missing fields are zero)
//   ece call TOPIC (JSON | - | --file F|-) [--timeout S] [--reply-topic R] [--type T] [--max-array N] [--strict]
//                                               one request/reply, the reply as one JSON line
//   ece order pick --object T --count N [--order-id ID] [--source S] [--destination D] [--timeout S]
//                                               send a bin-picking order, print its id
//   ece status [--order-id ID] [--timeout S]    follow the order's TaskStatus until it ends
//   ece picture --out FILE.png [--camera EX EY EZ TX TY TZ] [--timeout S] [--caption TEXT]
//                                               on the first successful grasp plan: a PNG of the
//                                               latest cloud with the ECE graph and the strategy
// Every verb takes --domain N (else $ECE_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0).
// Exit codes: 0 done, 1 error (bad input, unknown topic/type, DDS failure), 2 bad flags,
// 3 timed out (`call` without a reply, `echo` short of --count, no task manager or no end
// of the order, `picture` without a plan, cloud or graph), 4 the order failed or was
// refused (`order`, `status`).
// Types come from the topic registry (common/bus/topics.hpp), --type or discovery; decoding
// uses the IDL at run time, so every message type works without per-type code.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/core/file.hpp"
#include "common/core/format.hpp"
#include "common/core/paths.hpp"
#include "common/idl/dynamic.hpp"
#include "common/render/scene.hpp"
#include "common/vis/grasp_picture.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace bus = ece::bus;
using namespace std::chrono_literals;

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;
constexpr int kExitTimeout = 3;
constexpr int kExitOrderFailed = 4;

// Anything above this many seconds (and 0 where it means "no limit") waits "forever"; the
// cap keeps steady_clock arithmetic from overflowing.
constexpr double kForeverS = 1e8;

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::min(seconds, kForeverS) * 1000));
}
std::chrono::milliseconds limitOrForever(double seconds) { return millis(seconds > 0 ? seconds : kForeverS); }

struct Common {
  int domain = -1;
  std::string type;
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

Resolved resolve(bus::Participant& p, const std::string& topic, const std::string& type_flag) {
  Resolved r;
  // A best-effort volatile reader matches every writer; registry topics use their profile so
  // that state topics deliver their latest value and keep-all topics lose nothing.
  r.qos = {bus::Reliability::kBestEffort, bus::Durability::kVolatile, bus::History::kKeepLast, 100};
  if (const auto* spec = bus::findTopic(topic)) {
    r.type = std::string(spec->type);
    r.qos = bus::qosFor(spec->qos);
    if (r.qos.history == bus::History::kKeepLast) r.qos.depth = std::max(r.qos.depth, 100);
  }
  if (!type_flag.empty()) r.type = type_flag;
  if (r.type.empty()) {
    bus::waitUntil(
        [&] {
          for (const auto& e : p.discoveredEndpoints()) {
            if (e.topic == topic) return r.type = e.type, true;
          }
          return false;
        },
        3s);
  }
  if (r.type.empty())
    throw ece::Error("topic '" + topic + "' is not in the registry and no writer or reader was seen; pass --type");
  if (!registry().find(r.type)) throw ece::Error("type '" + r.type + "' is not defined in the IDL");
  return r;
}

// The value to send: the JSON argument, `-` or `--file -` (stdin), or `--file F`.
struct Input {
  std::string json;  // the positional argument ("-": stdin)
  std::string file;  // --file ("-": stdin)
};

ece::Result<nlohmann::json> readInput(const Input& in) {
  std::string text, source;
  if (in.json == "-" || in.file == "-") {
    source = "stdin";
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    if (std::cin.bad()) return ece::Result<nlohmann::json>::fail("stdin: read error");
  } else if (!in.file.empty()) {
    source = in.file;
    auto r = ece::readFile(in.file);
    if (!r) return ece::Result<nlohmann::json>::fail(r.error());
    text = std::move(*r);
  } else {
    source = "JSON argument";
    text = in.json;
  }
  try {
    return ece::Result<nlohmann::json>::ok(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 9: ..." without the tag.
    std::string what = e.what();
    if (const auto pos = what.find("] "); what.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
      what = what.substr(pos + 2);
    return ece::Result<nlohmann::json>::fail(source + ": invalid JSON: " + what);
  }
}

int list(const Common& c, double wait_s) {
  auto p = participant(c);
  std::this_thread::sleep_for(millis(wait_s));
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

int echo(const Common& c, const std::string& topic, int count, double timeout_s, std::size_t max_array) {
  auto p = participant(c);
  const auto r = resolve(*p, topic, c.type);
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
  const bool done = cv.wait_for(lock, limitOrForever(timeout_s), [&] { return count > 0 && seen >= count; });
  if (count > 0 && !done) {
    std::cerr << "ece: " << seen << " of " << count << " sample(s) on " << topic << " within " << timeout_s << " s\n";
    return kExitTimeout;
  }
  return 0;
}

int hz(const Common& c, const std::string& topic, double duration_s) {
  auto p = participant(c);
  const auto r = resolve(*p, topic, c.type);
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

ece::idl::EncodeMode encodeMode(bool strict) {
  return strict ? ece::idl::EncodeMode::kStrict : ece::idl::EncodeMode::kZeroMissing;
}

struct PubOptions {
  Input input;
  int count = 1;
  double rate_hz = 10;
  double timeout_s = 2;
  bool strict = false;
};

int pub(const Common& c, const std::string& topic, const PubOptions& o) {
  auto value = readInput(o.input);
  if (!value) throw ece::Error(value.error());
  auto p = participant(c);
  const auto r = resolve(*p, topic, c.type);
  const auto bytes = ece::idl::encode(*registry().find(r.type), *value, encodeMode(o.strict));
  auto writer = p->createWriter(topic, r.type, r.qos);
  // Give subscribers a moment to match so the first sample is not lost.
  if (o.timeout_s > 0) bus::waitUntil([&] { return writer->matchedReaders() > 0; }, millis(o.timeout_s));
  std::this_thread::sleep_for(100ms);
  const auto period = std::chrono::duration<double>(std::min(1.0 / o.rate_hz, kForeverS));
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < o.count; ++i) {
    if (!writer->write(bytes.data(), bytes.size()))
      throw ece::Error("write of sample " + std::to_string(i + 1) + " (" + std::to_string(bytes.size()) +
                       " bytes) on " + topic + " failed");
    if (i + 1 < o.count) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }
  std::cerr << "published " << o.count << " sample(s) of " << r.type << " (" << bytes.size() << " bytes) on " << topic
            << " to " << writer->matchedReaders() << " reader(s)\n";
  std::this_thread::sleep_for(300ms);  // reliable writers: let acknowledgements arrive
  return 0;
}

// ------------------------------------------------------------------------------------ call

constexpr std::string_view kRequestSuffix = "/request";
constexpr std::string_view kReplySuffix = "/reply";

// The registry's pairs: "x/request" answers on "x/reply".
std::string replyTopicFor(const std::string& topic) {
  std::string pairs;
  for (const auto& t : bus::topicRegistry()) {
    const std::string_view n = t.name;
    if (n.size() <= kRequestSuffix.size() || !n.ends_with(kRequestSuffix)) continue;
    const std::string reply = std::string(n.substr(0, n.size() - kRequestSuffix.size())) + std::string(kReplySuffix);
    if (!bus::findTopic(reply)) continue;
    if (n == topic) return reply;
    pairs += (pairs.empty() ? "" : ", ") + std::string(n);
  }
  throw ece::Error("topic '" + topic + "' is not a request topic of the registry (those are: " + pairs +
                   "); pass --reply-topic");
}

// The correlation field every request and reply type carries (see bus::Client).
void requireRequestId(const ece::idl::Type& t, const std::string& topic) {
  for (const auto& m : t.members) {
    if (m.name == "request" && m.type->name == "ece::msg::RequestId") return;
  }
  throw ece::Error(t.name + " (on " + topic + ") has no 'request' field of type ece::msg::RequestId");
}

struct CallOptions {
  Input input;
  std::string reply_topic;
  double timeout_s = 10;
  std::size_t max_array = 0;
  bool strict = false;
};

int call(const Common& c, const std::string& topic, const CallOptions& o) {
  const std::string reply_topic = o.reply_topic.empty() ? replyTopicFor(topic) : o.reply_topic;
  auto value = readInput(o.input);
  if (!value) throw ece::Error(value.error());
  if (!value->is_object()) throw ece::Error("value: expected an object, got " + std::string(value->type_name()));
  auto p = participant(c);
  const auto req = resolve(*p, topic, c.type);
  const auto rep = resolve(*p, reply_topic, "");
  const auto* req_type = registry().find(req.type);
  const auto* rep_type = registry().find(rep.type);
  requireRequestId(*req_type, topic);
  requireRequestId(*rep_type, reply_topic);

  // Like bus::Client: our id, one sequence number, the same bytes on every resend.
  const std::string client_id = bus::uniqueClientId("ece-cli");
  const std::uint64_t seq = 1;
  (*value)["request"] = {{"client_id", client_id}, {"sequence_number", seq}};
  const auto bytes = ece::idl::encode(*req_type, *value, encodeMode(o.strict));

  std::mutex m;
  std::condition_variable cv;
  std::optional<nlohmann::json> reply;
  std::string undecodable;
  // Registry QoS for the reply topic (reliable, keep all): nothing is dropped on our side.
  auto reader = p->createReader(reply_topic, rep.type, rep.qos, [&](const bus::RawView& s) {
    nlohmann::json j;
    try {
      j = ece::idl::decode(*rep_type, s.data, s.size, o.max_array);
    } catch (const ece::Error& e) {
      std::lock_guard lock(m);
      undecodable = e.what();
      return;
    }
    const auto& id = j["request"];
    if (id["client_id"] != client_id || id["sequence_number"] != seq) return;  // another caller's reply
    std::lock_guard lock(m);
    if (!reply) reply = std::move(j);
    cv.notify_all();
  });
  auto writer = p->createWriter(topic, req.type, req.qos);

  const auto timeout = limitOrForever(o.timeout_s);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto timedOut = [&](const std::string& what) {
    std::cerr << "ece: " << what << " within " << o.timeout_s
              << " s (request readers matched: " << writer->matchedReaders()
              << ", reply writers matched: " << reader->matchedWriters() << ")";
    std::lock_guard lock(m);
    if (!undecodable.empty()) std::cerr << "; an undecodable reply: " << undecodable;
    std::cerr << "\n";
    return kExitTimeout;
  };
  if (!bus::waitUntil([&] { return writer->matchedReaders() > 0 && reader->matchedWriters() > 0; }, timeout))
    return timedOut("no server on " + topic + " / " + reply_topic);

  // Resend the same id after 200 ms, 400 ms, ... (at most every 2 s): a server reader that
  // matched us late never sees what was written before; servers answer a repeated id from
  // their cache.
  auto resend_after = 200ms;
  std::unique_lock lock(m);
  while (!reply) {
    lock.unlock();
    const bool written = writer->write(bytes.data(), bytes.size());
    lock.lock();
    if (!written) throw ece::Error("request could not be written on " + topic);
    const auto until = std::min(deadline, std::chrono::steady_clock::now() + resend_after);
    if (cv.wait_until(lock, until, [&] { return reply.has_value(); })) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      lock.unlock();
      return timedOut("no reply on " + reply_topic + " to the request on " + topic);
    }
    resend_after = std::min<std::chrono::milliseconds>(resend_after * 2, 2s);
  }
  std::cout << reply->dump() << std::endl;
  return 0;
}

// ------------------------------------------------------------------------- order, status

bool orderEnded(const ece::msg::TaskStatus& s) {
  return s.state() == ece::msg::TASK_DONE || s.state() == ece::msg::TASK_FAILED;
}

const char* stateName(ece::msg::TaskState s) {
  switch (s) {
    case ece::msg::TASK_IDLE: return "TASK_IDLE";
    case ece::msg::TASK_DETECT: return "TASK_DETECT";
    case ece::msg::TASK_PLAN: return "TASK_PLAN";
    case ece::msg::TASK_EXECUTE: return "TASK_EXECUTE";
    case ece::msg::TASK_DROP_OFF: return "TASK_DROP_OFF";
    case ece::msg::TASK_DONE: return "TASK_DONE";
    case ece::msg::TASK_FAILED: return "TASK_FAILED";
  }
  return "TASK_?";
}

// "<id> <STATE> picked P/N attempts A: <detail>".
std::string statusLine(const ece::msg::TaskStatus& s) {
  return (s.order_id().empty() ? std::string("-") : s.order_id()) + " " + stateName(s.state()) + " picked " +
         std::to_string(s.picked()) + "/" + std::to_string(s.count()) + " attempts " + std::to_string(s.attempts()) +
         ": " + s.detail();
}

// Status samples as they arrive (the topic keeps its latest sample for late joiners).
class StatusFollower {
 public:
  explicit StatusFollower(bus::Participant& p)
      : sub_(p, bus::topics::kTaskStatus, [this](ece::msg::TaskStatus&& s) {
          std::lock_guard lock(m_);
          queue_.push_back(std::move(s));
          cv_.notify_all();
        }) {}
  std::optional<ece::msg::TaskStatus> next(std::chrono::steady_clock::time_point until) {
    std::unique_lock lock(m_);
    if (!cv_.wait_until(lock, until, [&] { return !queue_.empty(); })) return std::nullopt;
    auto s = std::move(queue_.front());
    queue_.pop_front();
    return s;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<ece::msg::TaskStatus> queue_;
  bus::Subscriber<ece::msg::TaskStatus> sub_;
};

struct OrderOptions {
  std::string object;
  std::uint32_t count = 0;
  std::string order_id;
  std::string source = "bin";
  std::string destination = "tote";
  double timeout_s = 10;
};

// Publishes the order and waits for the task manager's first status of it: the order is
// resent every second until then (a volatile reader that matched us late misses a sample;
// the task manager ignores a repeat of the order it is running).
int order(const Common& c, const OrderOptions& o) {
  auto p = participant(c);
  const std::string id = o.order_id.empty() ? bus::uniqueClientId("order") : o.order_id;
  StatusFollower statuses(*p);
  bus::Publisher<ece::msg::TaskOrder> orders(*p, bus::topics::kTaskOrder);
  ece::msg::TaskOrder msg;
  msg.header().stamp(bus::timeNow());
  msg.order_id(id);
  msg.object_type(o.object);
  msg.count(o.count);
  msg.source(o.source);
  msg.destination(o.destination);
  const auto timeout = limitOrForever(o.timeout_s);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!orders.waitForSubscribers(1, timeout)) {
    std::cerr << "ece: no task manager reads " << bus::topics::kTaskOrder.name << " within " << o.timeout_s << " s\n";
    return kExitTimeout;
  }
  for (;;) {
    if (!orders.publish(msg)) throw ece::Error("the order could not be written on " + std::string(orders.topic()));
    const auto resend = std::min(deadline, std::chrono::steady_clock::now() + 1s);
    while (auto s = statuses.next(resend)) {
      if (s->order_id() != id) continue;
      std::cout << id << std::endl;
      if (s->state() == ece::msg::TASK_FAILED) {
        std::cerr << "ece: " << statusLine(*s) << "\n";
        return kExitOrderFailed;
      }
      return 0;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      std::cerr << "ece: no status of order " << id << " on " << bus::topics::kTaskStatus.name << " within "
                << o.timeout_s << " s (the task manager read the topic but did not answer)\n";
      return kExitTimeout;
    }
  }
}

// Prints one line per change of the order's status until it ends. Without --order-id it
// follows the order of the first status that names one (a finished order's last status
// ends it at once: the topic's latest sample).
int status(const Common& c, std::string id, double timeout_s) {
  auto p = participant(c);
  StatusFollower statuses(*p);
  const auto deadline = std::chrono::steady_clock::now() + limitOrForever(timeout_s);
  std::string last;
  while (auto s = statuses.next(deadline)) {
    if (id.empty() && !s->order_id().empty()) id = s->order_id();
    if (s->order_id() != id) continue;
    const std::string line = statusLine(*s);
    if (line != last) std::cout << line << std::endl;  // republished statuses are not changes
    last = line;
    if (orderEnded(*s)) return s->state() == ece::msg::TASK_DONE ? 0 : kExitOrderFailed;
  }
  std::cerr << "ece: " << (id.empty() ? std::string("no order's status") : "order " + id + " did not end") << " on "
            << bus::topics::kTaskStatus.name << " within " << timeout_s << " s\n";
  return kExitTimeout;
}

// ------------------------------------------------------------------------------------ picture

struct PictureOptions {
  std::string out;
  // Camera eye and look-at target in the world: the simulator's (services/simulator/config/simulator.yaml).
  std::vector<double> camera = {0.05, 0.0, 1.15, 0.0, 0.02, 0.0};
  double timeout_s = 600;
  std::string caption;
};

// Keeps the latest cloud and graph (decoded only when the picture is drawn: clouds are
// large and come at the camera's rate) and waits for the first successful grasp plan.
int picture(const Common& c, const PictureOptions& o) {
  const std::filesystem::path folder = std::filesystem::path(o.out).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw ece::Error("--out " + o.out + ": folder '" + folder.string() + "' does not exist");
  const Eigen::Vector3d eye(o.camera[0], o.camera[1], o.camera[2]), target(o.camera[3], o.camera[4], o.camera[5]);
  const Eigen::Isometry3d X_W_camera = ece::render::lookAt(eye, target);

  auto p = participant(c);
  std::mutex m;
  std::condition_variable cv;
  std::optional<ece::msg::PointCloud> cloud;
  std::optional<ece::msg::EceGraph> graph;
  std::optional<ece::msg::GraspPlan> plan;
  int failed_plans = 0;
  std::string last_failure;
  bus::Subscriber<ece::msg::PointCloud> points(*p, bus::topics::kPoints, [&](ece::msg::PointCloud&& msg) {
    std::lock_guard lock(m);
    if (plan && cloud) return;  // the picture shows the scene the plan was made for
    cloud = std::move(msg);
    cv.notify_all();
  });
  bus::Subscriber<ece::msg::EceGraph> graphs_sub(*p, bus::topics::kEceGraph, [&](ece::msg::EceGraph&& msg) {
    std::lock_guard lock(m);
    if (plan && graph) return;
    graph = std::move(msg);
    cv.notify_all();
  });
  bus::Subscriber<ece::msg::GraspPlan> plans(*p, bus::topics::kGraspReply, [&](ece::msg::GraspPlan&& msg) {
    std::lock_guard lock(m);
    if (plan) return;
    if (!msg.success()) {
      ++failed_plans;
      last_failure = msg.error();
      return;
    }
    plan = std::move(msg);
    cv.notify_all();
  });

  std::unique_lock lock(m);
  if (!cv.wait_for(lock, limitOrForever(o.timeout_s), [&] { return plan && cloud && graph; })) {
    std::string missing;
    const auto add = [&](const std::string& what) { missing += (missing.empty() ? "" : ", ") + what; };
    if (!plan) {
      add("no successful grasp plan on " + std::string(bus::topics::kGraspReply.name) +
          (failed_plans ? " (" + std::to_string(failed_plans) + " failed, the last: " + last_failure + ")" : ""));
    }
    if (!cloud) add("no point cloud on " + std::string(bus::topics::kPoints.name));
    if (!graph) add("no ECE graph on " + std::string(bus::topics::kEceGraph.name));
    std::cerr << "ece: " << missing << " within " << o.timeout_s << " s\n";
    return kExitTimeout;
  }
  // Later samples are ignored from here on (the callbacks see plan, cloud and graph set).
  ece::msg::PointCloud cloud_msg = *cloud;
  const ece::msg::EceGraph graph_msg = *graph;
  const ece::msg::GraspPlan plan_msg = *plan;
  lock.unlock();

  const auto decoded = ece::decodePointCloud2(ece::convert::toLayout(std::move(cloud_msg)));
  if (!decoded) throw ece::Error(std::string(bus::topics::kPoints.name) + ": " + decoded.error());
  const auto g = ece::convert::fromMsg(graph_msg);
  if (!g) throw ece::Error(std::string(bus::topics::kEceGraph.name) + ": " + g.error());
  const auto ha = ece::convert::fromMsg(plan_msg.automaton());
  if (!ha) throw ece::Error(std::string(bus::topics::kGraspReply.name) + ": automaton: " + ha.error());

  ece::vis::GraspPictureStrategy strategy;
  for (const ece::msg::StrategyStep& step : plan_msg.strategy().steps()) {
    for (const std::string& id : {step.from_node(), step.to_node()}) {
      if (!id.empty()) strategy.node_ids.push_back(id);
    }
  }
  strategy.hand_path_W = ece::vis::handPath(*ha);
  std::ostringstream caption;
  if (!o.caption.empty()) caption << o.caption << "  ";
  caption << ece::convert::describe(plan_msg.strategy()) << "  p=" << std::fixed << std::setprecision(2)
          << plan_msg.strategy().probability();
  const ece::Status st = ece::vis::writeGraspPicture(o.out, *decoded, X_W_camera, *g, strategy, caption.str());
  if (!st) throw ece::Error(st.error());
  std::cout << o.out << std::endl;
  return 0;
}

// ------------------------------------------------------------------------------------ flags

// A number flag that must be finite and above (or at least) `lo`.
CLI::Validator finiteNumber(double lo, bool inclusive) {
  const std::string bound = (inclusive ? ">= " : "> ") + ece::formatNumber(lo);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (used != text.size()) return "'" + text + "' is not a number";
        if (!std::isfinite(v) || (inclusive ? v < lo : v <= lo))
          return "'" + text + "' must be a finite number " + bound;
        return "";
      },
      "NUMBER " + bound);
}

// A number flag that must be finite.
CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        try {
          if (std::isfinite(std::stod(text, &used)) && used == text.size()) return "";
        } catch (const std::exception&) {
        }
        return "'" + text + "' is not a finite number";
      },
      "NUMBER");
}

void addInput(CLI::App* cmd, Input& in) {
  cmd->add_option("json", in.json, "the value as JSON; '-' reads it from stdin");
  cmd->add_option("--file", in.file, "read the value from a file ('-': stdin)");
}

// Exactly one source: a JSON argument or --file.
bool checkInput(const Input& in, const std::string& verb) {
  if (in.json.empty() == in.file.empty()) {
    std::cerr << "ece " << verb << ": give the value as exactly one of a JSON argument, '-' (stdin) or --file F\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE command-line tool"};
  app.require_subcommand(1);
  app.fallthrough();  // --domain also after the verb
  Common c;
  app.add_option("--domain", c.domain, "DDS domain id (default $ECE_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  auto* topic_cmd = app.add_subcommand("topic", "topic verbs");
  topic_cmd->require_subcommand(1);
  topic_cmd->fallthrough();

  const auto non_negative = finiteNumber(0, true);
  const auto positive = finiteNumber(0, false);
  double wait_s = 2.0;
  auto* list_cmd = topic_cmd->add_subcommand("list", "topics seen on the domain");
  list_cmd->add_option("--wait", wait_s, "seconds of discovery before printing (default 2)")->check(non_negative);

  std::string topic;
  int count = 0;
  double echo_timeout_s = 0;
  std::size_t max_array = 32;
  auto* echo_cmd = topic_cmd->add_subcommand("echo", "print samples as JSON");
  echo_cmd->add_option("topic", topic)->required();
  echo_cmd->add_option("--type", c.type, "type name when the topic is not in the registry");
  echo_cmd->add_option("--count", count, "stop after N samples (default 0: run until interrupted)")
      ->check(CLI::NonNegativeNumber);
  echo_cmd
      ->add_option("--timeout", echo_timeout_s,
                   "give up after S seconds, exit 3 if --count is not reached (0: no limit)")
      ->check(non_negative);
  echo_cmd->add_option("--max-array", max_array,
                       "print longer numeric arrays as \"<N elements>\" (default 32, 0: all)");

  double duration = 5;
  auto* hz_cmd = topic_cmd->add_subcommand("hz", "message rate");
  hz_cmd->add_option("topic", topic)->required();
  hz_cmd->add_option("--type", c.type, "type name when the topic is not in the registry");
  hz_cmd->add_option("--duration", duration, "seconds to measure (default 5)")->check(positive);

  PubOptions po;
  auto* pub_cmd = topic_cmd->add_subcommand("pub", "publish a JSON value");
  pub_cmd->add_option("topic", topic)->required();
  addInput(pub_cmd, po.input);
  pub_cmd->add_option("--type", c.type, "type name when the topic is not in the registry");
  pub_cmd->add_option("--count", po.count, "samples to publish (default 1)")->check(CLI::PositiveNumber);
  pub_cmd->add_option("--rate", po.rate_hz, "samples per second (default 10)")->check(positive);
  pub_cmd->add_option("--timeout", po.timeout_s, "seconds to wait for a subscriber first (default 2, 0: none)")
      ->check(non_negative);
  pub_cmd->add_flag("--strict", po.strict, "every field must be given (default: missing fields are zero)");

  CallOptions co;
  auto* call_cmd = app.add_subcommand("call", "send one request and print its reply");
  call_cmd->add_option("topic", topic, "request topic, e.g. ece/plan/request")->required();
  addInput(call_cmd, co.input);
  call_cmd->add_option("--reply-topic", co.reply_topic, "reply topic (default: the registry's pair of TOPIC)");
  call_cmd->add_option("--type", c.type, "request type when TOPIC is not in the registry");
  call_cmd
      ->add_option("--timeout", co.timeout_s,
                   "seconds to wait for a server and its reply, exit 3 after (default 10, 0: no limit)")
      ->check(non_negative);
  call_cmd->add_option("--max-array", co.max_array, "print longer numeric arrays as \"<N elements>\" (default 0: all)");
  call_cmd->add_flag("--strict", co.strict,
                     "every field but `request` must be given (default: missing fields are zero)");

  OrderOptions oo;
  auto* order_cmd = app.add_subcommand("order", "send an order to the task manager");
  order_cmd->require_subcommand(1);
  order_cmd->fallthrough();
  auto* pick_cmd = order_cmd->add_subcommand("pick", "pick --count objects of --object from the bin into the tote");
  pick_cmd->add_option("--object", oo.object, "object type, e.g. tennis_ball_60g (Table 6.1)")->required();
  pick_cmd->add_option("--count", oo.count, "how many (>= 1)")->required()->check(CLI::Range(1u, 4294967295u));
  pick_cmd->add_option("--order-id", oo.order_id, "the order's id (default: order-<pid>-<random>)");
  pick_cmd->add_option("--source", oo.source, "where from (default bin)");
  pick_cmd->add_option("--destination", oo.destination, "where to (default tote)");
  pick_cmd
      ->add_option("--timeout", oo.timeout_s,
                   "seconds to wait for the task manager and its first status, exit 3 after (default 10, 0: no limit)")
      ->check(non_negative);

  std::string status_id;
  double status_timeout_s = 0;
  auto* status_cmd = app.add_subcommand("status", "follow an order's status until it ends");
  status_cmd->add_option("--order-id", status_id, "the order to follow (default: the one the first status names)");
  status_cmd->add_option("--timeout", status_timeout_s, "give up after S seconds, exit 3 (default 0: no limit)")
      ->check(non_negative);

  PictureOptions pic;
  auto* picture_cmd =
      app.add_subcommand("picture", "on the first successful grasp plan, a PNG of the scene, ECE graph and strategy");
  picture_cmd->add_option("--out", pic.out, "the PNG file to write")->required()->check(CLI::Validator(
      [](std::string& path) -> std::string {
        return path.size() > 4 && path.ends_with(".png") ? "" : "'" + path + "' must end in .png";
      },
      "FILE.png"));
  picture_cmd
      ->add_option("--camera", pic.camera,
                   "camera eye and look-at target in the world, z up (default 0.05 0 1.15 0 0.02 0: the simulator's)")
      ->expected(6)
      ->check(finite());
  picture_cmd
      ->add_option("--timeout", pic.timeout_s, "give up after S seconds, exit 3 (default 600, 0: no limit)")
      ->check(non_negative);
  picture_cmd->add_option("--caption", pic.caption, "text before the strategy in the caption, e.g. the object type");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the error
    return code == 0 ? 0 : kExitUsage;
  }
  try {
    if (list_cmd->parsed()) return list(c, wait_s);
    if (echo_cmd->parsed()) return echo(c, topic, count, echo_timeout_s, max_array);
    if (hz_cmd->parsed()) return hz(c, topic, duration);
    if (pub_cmd->parsed()) return checkInput(po.input, "topic pub") ? pub(c, topic, po) : kExitUsage;
    if (call_cmd->parsed()) return checkInput(co.input, "call") ? call(c, topic, co) : kExitUsage;
    if (pick_cmd->parsed()) return order(c, oo);
    if (status_cmd->parsed()) return status(c, status_id, status_timeout_s);
    if (picture_cmd->parsed()) {
      if ((Eigen::Vector3d(pic.camera[0], pic.camera[1], pic.camera[2]) -
           Eigen::Vector3d(pic.camera[3], pic.camera[4], pic.camera[5]))
              .norm() < 1e-6) {
        std::cerr << "ece picture: --camera: the eye is the target\n";
        return kExitUsage;
      }
      return picture(c, pic);
    }
  } catch (const std::exception& e) {
    std::cerr << "ece: " << e.what() << "\n";
    return kExitError;
  }
  return kExitUsage;
}
