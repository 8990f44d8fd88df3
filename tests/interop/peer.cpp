// Interop peer: one process of one vendor that publishes or checks every wire type, a 10 MB
// point cloud, ROS 2-named point clouds, or serves/calls request/reply. The test driver
// (run_pair.sh) starts a pair of peers of any two vendors. Expected values are regenerated
// from the shared seed, so the receiver checks every field of every sample.
#include "common/bus/bus.hpp"
#include "common/core/paths.hpp"
#include "common/idl/dynamic.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <set>

using namespace std::chrono_literals;
namespace bus = ece::bus;

namespace {

const ece::idl::TypeRegistry& registry() {
  static auto reg = ece::idl::TypeRegistry::fromDirectory(ece::dataPath("idl"));
  return reg;
}

std::vector<std::string> allTypes() {
  std::vector<std::string> v;
#define ECE_NAME(T) v.push_back(bus::kMessageName<T>);
  ECE_BUS_MESSAGE_TYPES(ECE_NAME)
#undef ECE_NAME
  return v;
}

// Deterministic sample i of a type: deep sequences (up to 4 per level) of random content.
std::vector<std::uint8_t> sampleBytes(const std::string& type, std::uint64_t seed, int i) {
  std::mt19937_64 rng(seed ^ std::hash<std::string>{}(type) ^ (static_cast<std::uint64_t>(i) << 32));
  return ece::idl::encode(*registry().find(type), ece::idl::randomValue(*registry().find(type), rng, 4));
}

ece::msg::PointCloud bigCloud(std::size_t bytes) {
  ece::msg::PointCloud c;
  c.header().frame_id("camera_depth_optical_frame");
  c.point_step(16);
  c.width(static_cast<std::uint32_t>(bytes / 16));
  c.height(1);
  c.row_step(c.width() * 16);
  for (const char* n : {"x", "y", "z"}) {
    ece::msg::PointField f;
    f.name(n);
    f.offset(static_cast<std::uint32_t>(4 * c.fields().size()));
    f.datatype(7);
    f.count(1);
    c.fields().push_back(f);
  }
  c.data().resize(static_cast<std::size_t>(c.row_step()));
  for (std::size_t k = 0; k < c.data().size(); ++k) c.data()[k] = static_cast<std::uint8_t>((k * 2654435761u) >> 13);
  c.is_dense(true);
  return c;
}

// DDS topic names may not contain "::".
std::string topicOf(std::string type) {
  for (std::size_t k; (k = type.find("::")) != std::string::npos;) type.replace(k, 2, "/");
  return "interop/" + type;
}

const bus::Qos kTestQos{bus::Reliability::kReliable, bus::Durability::kTransientLocal, bus::History::kKeepLast, 1000};

int publishAll(bus::Participant& p, std::uint64_t seed, int count, std::chrono::milliseconds linger) {
  std::vector<std::unique_ptr<bus::RawWriter>> writers;
  for (const auto& t : allTypes()) {
    writers.push_back(p.createWriter(topicOf(t), t, kTestQos));
    for (int i = 0; i < count; ++i) {
      const auto b = sampleBytes(t, seed, i);
      if (!writers.back()->write(b.data(), b.size())) {
        std::cerr << "write failed for " << t << "\n";
        return 1;
      }
    }
  }
  // Transient local: late readers get the history; stay until readers are done.
  std::this_thread::sleep_for(linger);
  return 0;
}

int receiveAll(bus::Participant& p, std::uint64_t seed, int count, std::chrono::milliseconds timeout) {
  struct Box {
    std::mutex m;
    std::map<std::string, std::vector<std::vector<std::uint8_t>>> got;
  } box;
  std::vector<std::unique_ptr<bus::RawReader>> readers;
  for (const auto& t : allTypes()) {
    readers.push_back(p.createReader(topicOf(t), t, kTestQos, [&box, t](const bus::RawView& v) {
      std::lock_guard lock(box.m);
      box.got[t].emplace_back(v.data, v.data + v.size);
    }));
  }
  const auto types = allTypes();
  bool complete = bus::waitUntil(
      [&] {
        std::lock_guard lock(box.m);
        for (const auto& t : types) {
          if (box.got[t].size() < static_cast<std::size_t>(count)) return false;
        }
        return true;
      },
      timeout);
  std::lock_guard lock(box.m);
  int failures = 0;
  for (const auto& t : types) {
    const auto& got = box.got[t];
    if (got.size() != static_cast<std::size_t>(count)) {
      std::cerr << t << ": received " << got.size() << " of " << count << " samples\n";
      ++failures;
      continue;
    }
    // Compare decoded values: a vendor may append up to 3 padding bytes (announced in the
    // encapsulation options), so equal samples need not be equal byte strings.
    const auto* ty = registry().find(t);
    for (int i = 0; i < count; ++i) {
      const auto expected_bytes = sampleBytes(t, seed, i);
      const auto& g = got[static_cast<std::size_t>(i)];
      const auto expected = ece::idl::decode(*ty, expected_bytes.data(), expected_bytes.size());
      nlohmann::json received;
      try {
        received = ece::idl::decode(*ty, g.data(), g.size());
      } catch (const ece::Error& e) {
        std::cerr << t << " sample " << i << " does not decode: " << e.what() << "\n";
        ++failures;
        continue;
      }
      if (received != expected) {
        std::cerr << t << " sample " << i << " differs:\n  expected " << expected << "\n  received " << received
                  << "\n";
        ++failures;
      }
    }
  }
  std::cout << "{\"types\":" << types.size() << ",\"samples_per_type\":" << count << ",\"failures\":" << failures
            << ",\"complete\":" << (complete ? "true" : "false") << "}\n";
  return failures == 0 ? 0 : 1;
}

int publishBig(bus::Participant& p, std::size_t bytes, std::chrono::milliseconds timeout) {
  bus::Publisher<ece::msg::PointCloud> pub(p, {"interop/big", "ece::msg::PointCloud", bus::QosProfile::kState, ""});
  const auto cloud = bigCloud(bytes);
  if (!pub.publish(cloud)) return 1;
  std::this_thread::sleep_for(timeout);
  return 0;
}

int receiveBig(bus::Participant& p, std::size_t bytes, std::chrono::milliseconds timeout) {
  bus::Subscriber<ece::msg::PointCloud> sub(p, {"interop/big", "ece::msg::PointCloud", bus::QosProfile::kState, ""});
  const auto t0 = std::chrono::steady_clock::now();
  auto got = sub.takeFor(timeout);
  if (!got) {
    std::cerr << "no 10 MB cloud within timeout\n";
    return 1;
  }
  const auto ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const bool equal = *got == bigCloud(bytes);
  std::cout << "{\"bytes\":" << got->data().size() << ",\"equal\":" << (equal ? "true" : "false")
            << ",\"wait_ms\":" << ms << "}\n";
  return equal ? 0 : 1;
}

// Raw samples' source across vendors: a typed publisher writes `count` heartbeats; the raw
// reader checks that each names the writer discovery reports (GUID, vendor) and that the
// sequence numbers are the writer's 1..count.
const bus::TopicSpec kSourceTopic{"interop/source", "ece::msg::Heartbeat", bus::QosProfile::kEvent, ""};

int publishSource(bus::Participant& p, int count, std::chrono::milliseconds linger) {
  bus::Publisher<ece::msg::Heartbeat> pub(p, kSourceTopic);
  for (int i = 0; i < count; ++i) {
    ece::msg::Heartbeat h;
    h.vendor(p.vendor());
    h.sequence_number(static_cast<std::uint64_t>(i));
    if (!pub.publish(h)) return 1;
  }
  std::this_thread::sleep_for(linger);  // event QoS: transient local, late readers get all
  return 0;
}

int receiveSource(bus::Participant& p, int count, const std::string& writer_vendor,
                  std::chrono::milliseconds timeout) {
  struct Got {
    std::string guid, vendor;
    std::int64_t seq;
    std::uint64_t payload_seq;
  };
  std::mutex m;
  std::vector<Got> got;
  std::vector<std::string> errors;
  auto reader = p.createReader(std::string(kSourceTopic.name), std::string(kSourceTopic.type),
                               bus::qosFor(kSourceTopic.qos), [&](const bus::RawView& v) {
                                 ece::msg::Heartbeat h;
                                 const std::string err = bus::fromCdr(v.data, v.size, h);
                                 std::lock_guard lock(m);
                                 if (!err.empty()) errors.push_back(err);
                                 got.push_back({std::string(v.writer_guid), std::string(v.vendor), v.sequence_number,
                                                h.sequence_number()});
                               });
  const bool complete = bus::waitUntil(
      [&] {
        std::lock_guard lock(m);
        return got.size() >= static_cast<std::size_t>(count);
      },
      timeout);
  std::optional<bus::EndpointInfo> writer;
  bus::waitUntil(
      [&] {
        for (const auto& e : p.discoveredEndpoints()) {
          if (e.is_writer && e.topic == kSourceTopic.name) writer = e;
        }
        return writer.has_value();
      },
      timeout);
  std::lock_guard lock(m);
  int failures = static_cast<int>(errors.size());
  for (const auto& e : errors) std::cerr << "undecodable: " << e << "\n";
  if (!complete || !writer) {
    std::cerr << "received " << got.size() << " of " << count << " samples; writer "
              << (writer ? "discovered" : "not discovered") << "\n";
    ++failures;
  }
  for (std::size_t i = 0; writer && i < got.size(); ++i) {
    const auto& g = got[i];
    const bool ok = g.guid == writer->guid && g.vendor == writer->vendor && g.vendor == writer_vendor &&
                    g.seq == static_cast<std::int64_t>(i) + 1 && g.payload_seq == i;
    if (!ok) {
      std::cerr << "sample " << i << ": guid " << g.guid << " vendor " << g.vendor << " seq " << g.seq
                << " (payload " << g.payload_seq << "); expected writer " << writer->guid << " (" << writer->vendor
                << ", expected " << writer_vendor << ") seq " << i + 1 << "\n";
      ++failures;
    }
  }
  std::cout << "{\"samples\":" << got.size() << ",\"writer\":\"" << (writer ? writer->guid : "")
            << "\",\"failures\":" << failures << "}\n";
  return failures == 0 ? 0 : 1;
}

sensor_msgs::msg::dds_::PointCloud2_ rosCloud(int i) {
  sensor_msgs::msg::dds_::PointCloud2_ c;
  c.header().frame_id("ros_camera");
  c.header().stamp().sec(1000 + i);
  c.height(2);
  c.width(3);
  for (const char* n : {"x", "y", "z"}) {
    sensor_msgs::msg::dds_::PointField_ f;
    f.name(n);
    f.offset(static_cast<std::uint32_t>(4 * c.fields().size()));
    f.datatype(7);
    f.count(1);
    c.fields().push_back(f);
  }
  c.point_step(12);
  c.row_step(36);
  c.data().assign(72, static_cast<std::uint8_t>(i));
  c.is_dense(true);
  return c;
}

int rosPublish(bus::Participant& p, std::chrono::milliseconds timeout) {
  // Exactly what a ROS 2 driver puts on the wire for /points.
  bus::Publisher<sensor_msgs::msg::dds_::PointCloud2_> pub(p, bus::topics::kRosPoints);
  if (!pub.waitForSubscribers(1, timeout)) return 1;
  std::this_thread::sleep_for(200ms);  // the match callback is not the reader being ready
  for (int i = 0; i < 20; ++i) {
    pub.publish(rosCloud(i));
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(500ms);
  return 0;
}

int rosReceive(bus::Participant& p, std::chrono::milliseconds timeout) {
  bus::Subscriber<ece::msg::PointCloud> sub(p, bus::topics::kRosPoints);
  auto got = sub.takeFor(timeout);
  if (!got) return 1;
  const int i = got->header().stamp().sec() - 1000;
  const auto expected = rosCloud(i);
  const bool ok = got->header().frame_id() == "ros_camera" && got->width() == 3 && got->height() == 2 &&
                  got->fields().size() == 3 && got->fields()[2].name() == "z" && got->data() == expected.data();
  std::cout << "{\"ros_sample\":" << i << ",\"equal\":" << (ok ? "true" : "false") << "}\n";
  return ok ? 0 : 1;
}

int serve(bus::Participant& p, std::chrono::milliseconds linger) {
  bus::Server<ece::msg::PlanRequest, ece::msg::PlanResult> server(p, bus::topics::kPlanRequest, bus::topics::kPlanReply,
                                                                  [](const ece::msg::PlanRequest& req) {
                                                                    ece::msg::PlanResult r;
                                                                    r.success(true);
                                                                    r.policy().planner(req.planner());
                                                                    r.tree_nodes(req.particles() * 2);
                                                                    r.policy().nodes().resize(req.goal().q().size());
                                                                    return r;
                                                                  });
  std::this_thread::sleep_for(linger);
  return 0;
}

int call(bus::Participant& p, int count, std::chrono::milliseconds timeout) {
  bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult> client(p, bus::topics::kPlanRequest, bus::topics::kPlanReply,
                                                                  "peer");
  // Discovery on one host must be quick with the deploy/dds/local profiles (Cyclone's
  // multicast-less loopback default took 11 s): both directions matched within 3 s.
  const auto t0 = std::chrono::steady_clock::now();
  if (!client.waitForServer(timeout)) {
    std::cerr << "no server\n";
    return 1;
  }
  const double match_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "{\"match_ms\":" << match_ms << "}\n";
  if (match_ms > 3000) {
    std::cerr << "discovery took " << match_ms << " ms\n";
    return 1;
  }
  int ok = 0;
  for (int i = 0; i < count; ++i) {
    ece::msg::PlanRequest req;
    req.planner("ceet_b_" + std::to_string(i));
    req.particles(static_cast<std::uint32_t>(i));
    req.goal().q().assign(static_cast<std::size_t>(i % 7), 0.5);
    std::string err;
    auto rep = client.call(req, timeout, &err);
    if (!rep) {
      std::cerr << "call " << i << ": " << err << "\n";
      continue;
    }
    ok += rep->success() && rep->policy().planner() == req.planner() &&
          rep->tree_nodes() == 2u * static_cast<unsigned>(i) &&
          rep->policy().nodes().size() == static_cast<std::size_t>(i % 7) &&
          rep->request().sequence_number() == static_cast<std::uint64_t>(i + 1);
  }
  std::cout << "{\"calls\":" << count << ",\"correct\":" << ok << "}\n";
  return ok == count ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE interop peer"};
  std::string role;
  std::uint64_t seed = 1;
  int count = 3;
  std::size_t bytes = 10 * 1024 * 1024;
  double timeout_s = 20;
  std::string writer_vendor;
  app.add_option("role", role,
                 "pub-all | sub-all | pub-big | sub-big | ros-pub | ros-sub | server | client | pub-source | sub-source")
      ->required();
  app.add_option("--writer-vendor", writer_vendor, "sub-source: the vendor the writer must report");
  app.add_option("--seed", seed);
  app.add_option("--count", count);
  app.add_option("--bytes", bytes);
  app.add_option("--timeout", timeout_s);
  CLI11_PARSE(app, argc, argv);
  const auto timeout = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  bus::ParticipantOptions options;
  options.name = "interop-" + role;
  auto p = bus::createParticipant(options);
  std::cerr << role << " on " << p->vendor() << " domain " << p->domainId() << "\n";
  if (role == "pub-all") return publishAll(*p, seed, count, timeout);
  if (role == "sub-all") return receiveAll(*p, seed, count, timeout);
  if (role == "pub-big") return publishBig(*p, bytes, timeout);
  if (role == "sub-big") return receiveBig(*p, bytes, timeout);
  if (role == "ros-pub") return rosPublish(*p, timeout);
  if (role == "ros-sub") return rosReceive(*p, timeout);
  if (role == "server") return serve(*p, timeout);
  if (role == "client") return call(*p, count, timeout);
  if (role == "pub-source") return publishSource(*p, count, timeout);
  if (role == "sub-source") return receiveSource(*p, count, writer_vendor, timeout);
  std::cerr << "unknown role '" << role << "'\n";
  return 2;
}
