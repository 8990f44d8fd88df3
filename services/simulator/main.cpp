// simulator: stands in for the robot, its sensors and the bin (README "Robot interface").
// Reads ece/robot_command; publishes ece/joint_states and ece/wrench at control_rate_hz,
// ece/contact_events and ece/held_objects when they change, ece/points (the camera's view of
// the current scene) at camera_rate_hz and at once after the scene changed. A thin shell
// around ece_simulator: commands are converted here, validated by Simulator::command, and
// every rejection is reported on ece/health with the reason.
//
//   ece_simulator_fastdds [--config FILE] [--set key=value] [--faults FILE] [--domain N]
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/planning.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/core/paths.hpp"
#include "common/core/yaml.hpp"
#include "common/render/depth_camera.hpp"
#include "common/service/runner.hpp"
#include "services/simulator/simulator.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace {

namespace sim = ece::simulator;
using ece::service::Context;
using ece::service::HealthLevel;

// Top-level keys; the sections are checked key by key by their parsers.
const std::vector<std::string> kKnownKeys = {
    "control_rate_hz", "camera_rate_hz", "command_timeout_s", "robot",     "scene", "faults", "arm",
    "noise",           "hand",           "contact",           "pile_model"};

template <class T>
T orFail(ece::Result<T> r, const std::string& source) {
  if (!r) throw ece::Error(source + ": " + r.error());
  return std::move(*r);
}

sim::Command fromMsg(const ece::msg::RobotCommand& m) {
  sim::Command c;
  switch (m.type()) {
    case ece::msg::CMD_JOINT_POSITION: c.type = sim::CommandType::kJointPosition; break;
    case ece::msg::CMD_JOINT_VELOCITY: c.type = sim::CommandType::kJointVelocity; break;
    case ece::msg::CMD_CARTESIAN_POSE: c.type = sim::CommandType::kCartesianPose; break;
    case ece::msg::CMD_HAND: c.type = sim::CommandType::kHand; break;
    case ece::msg::CMD_STOP: c.type = sim::CommandType::kStop; break;
  }
  c.sequence = m.sequence_number();
  c.frame_id = m.header().frame_id();
  c.joint_names = m.joint_names();
  c.positions = m.positions();
  c.velocities = m.velocities();
  const auto& p = m.pose();
  c.position = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
  c.orientation_xyzw =
      Eigen::Vector4d(p.orientation().x(), p.orientation().y(), p.orientation().z(), p.orientation().w());
  c.max_force = m.max_force();
  return c;
}

ece::msg::Wrench toMsg(const sim::Wrench6& w) {
  ece::msg::Wrench m;
  m.force(ece::convert::toMsg(w.force));
  m.torque(ece::convert::toMsg(w.torque));
  return m;
}

ece::msg::Header header(const std::string& frame) {
  ece::msg::Header h;
  h.stamp(ece::bus::timeNow());
  h.frame_id(frame);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  std::string faults_file;
  ece::service::ServiceInfo info;
  info.process = "simulator";
  info.default_config = ece::dataPath("config/simulator/simulator.yaml");
  info.known_keys = kKnownKeys;
  info.add_flags = [&faults_file](CLI::App& app) {
    app.add_option("--faults", faults_file, "YAML file with a faults: list, added to the config's")->type_name("FILE");
  };
  return ece::service::run(info, argc, argv, [&faults_file](Context& ctx) {
    const ece::service::Config& config = ctx.config();
    const std::string src = config.source();
    const double rate_hz = config.get<double>("control_rate_hz", 100.0);
    if (!(rate_hz > 0 && rate_hz <= 1000)) throw ece::Error(src + ": control_rate_hz: must be in (0, 1000]");
    const double camera_hz = config.get<double>("camera_rate_hz", 0.5);
    if (!(camera_hz >= 0 && camera_hz <= 30))
      throw ece::Error(src + ": camera_rate_hz: must be in [0, 30] (0: only on scene changes)");
    const std::string dir = config.directory();
    const YAML::Node& root = config.root();
    auto setup = orFail(ece::robot::loadRobotSetup(root["robot"], dir), src);
    auto spec = orFail(sim::parseSceneSpec(root["scene"], dir), src);
    auto sim_config = orFail(sim::parseSimulatorConfig(root), src);
    if (!faults_file.empty()) {
      YAML::Node doc;
      try {
        doc = ece::yaml::loadFile(faults_file);
      } catch (const ece::Error& e) {
        throw ece::Error(std::string("--faults: ") + e.what());
      }
      auto extra = orFail(sim::parseFaults(doc.IsMap() ? doc["faults"] : doc, "faults"), "--faults " + faults_file);
      sim_config.faults.insert(sim_config.faults.end(), extra.begin(), extra.end());
    }
    auto scene = orFail(sim::SimScene::create(spec), src);
    auto simulator = orFail(sim::Simulator::create(std::move(setup), std::move(scene), std::move(sim_config)), src);
    ctx.log().info("robot {} ({} joints), {} objects in the scene, {} faults, control {} Hz, camera {} Hz",
                   simulator->setup().model.name(), simulator->jointNames().size(),
                   simulator->scene().renderScene().objects.size(), simulator->faultCount(), rate_hz, camera_hz);
    ctx.log().info("collision geometry: {}", simulator->setup().model.loadSummary());

    auto& bus = ctx.participant();
    ece::bus::Publisher<ece::msg::JointState> joint_states(bus, ece::bus::topics::kJointStates);
    ece::bus::Publisher<ece::msg::WrenchStamped> wrenches(bus, ece::bus::topics::kWrench);
    ece::bus::Publisher<ece::msg::ContactEvent> contact_events(bus, ece::bus::topics::kContactEvents);
    ece::bus::Publisher<ece::msg::HeldObjects> held(bus, ece::bus::topics::kHeldObjects);
    ece::bus::Publisher<ece::msg::PointCloud> points(bus, ece::bus::topics::kPoints);

    std::mutex m;  // the simulator and the pending commands
    std::vector<sim::Command> pending;
    const std::string source = "input:" + std::string(ece::bus::topics::kRobotCommand.name);
    ece::bus::Subscriber<ece::msg::RobotCommand> commands(
        bus, ece::bus::topics::kRobotCommand,
        [&](ece::msg::RobotCommand&& c) {
          std::lock_guard lock(m);
          pending.push_back(fromMsg(c));
        },
        [&](const std::string& why) { ctx.reportError(source, why); });

    // The camera renders on its own thread: a frame takes tens of ms, a control cycle 10.
    std::condition_variable camera_cv;
    bool scene_changed = true;
    std::thread camera([&] {
      const auto period = camera_hz > 0 ? std::chrono::duration<double>(1.0 / camera_hz) : std::chrono::hours(24);
      std::uint64_t frame = 0;
      while (!ctx.shutdownRequested()) {
        ece::render::Scene snapshot;
        {
          std::unique_lock lock(m);
          camera_cv.wait_for(lock, std::chrono::duration_cast<std::chrono::milliseconds>(period),
                             [&] { return scene_changed || ctx.shutdownRequested(); });
          if (ctx.shutdownRequested()) break;
          scene_changed = false;
          snapshot = simulator->scene().renderScene();
        }
        snapshot.noise.seed += frame++;  // fresh sensor noise per frame
        auto cloud = ece::render::renderCloud(snapshot);
        const ece::msg::Time stamp = ece::bus::timeNow();
        cloud.stamp_ns = std::int64_t(stamp.sec()) * 1000000000 + stamp.nanosec();
        points.publish(ece::convert::toMsg(ece::encodePointCloud2(cloud)));
      }
    });

    const double dt = 1.0 / rate_hz;
    const auto period =
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(dt));
    auto next = std::chrono::steady_clock::now();
    const auto names = simulator->jointNames();
    std::uint64_t cycles = 0, overruns = 0;
    bool held_announced = false;
    while (!ctx.shutdownRequested()) {
      next += period;
      std::this_thread::sleep_until(next);
      if (std::chrono::steady_clock::now() > next + period) {
        ++overruns;
        next = std::chrono::steady_clock::now();  // do not run a burst of cycles to catch up
      }
      sim::StepOutput out;
      std::vector<std::pair<std::uint64_t, std::string>> rejected;
      ece::msg::JointState js;
      ece::msg::WrenchStamped ws;
      sim::Held now_held;
      {
        std::lock_guard lock(m);
        for (const sim::Command& c : pending) {
          const ece::Status s = simulator->command(c);
          if (!s) rejected.emplace_back(c.sequence, s.error());
        }
        pending.clear();
        out = simulator->step(dt);
        js.name(names);
        js.position(std::vector<double>(simulator->q().data(), simulator->q().data() + simulator->q().size()));
        js.velocity(std::vector<double>(simulator->qd().data(), simulator->qd().data() + simulator->qd().size()));
        ws.wrench(toMsg(simulator->wrench()));
        now_held = simulator->held();
        if (out.scene_changed) scene_changed = true;
      }
      if (out.scene_changed) camera_cv.notify_one();
      js.header(header("world"));
      ws.header(header("EE"));
      joint_states.publish(js);
      wrenches.publish(ws);
      for (const auto& [seq, why] : rejected)
        ctx.reportError(source, "command #" + std::to_string(seq) + " rejected: " + why);
      for (const sim::ContactEventOut& e : out.contact_events) {
        ece::msg::ContactEvent msg;
        msg.header(header("EE"));
        msg.contact_state(ece::convert::toMsg(e.contacts));
        msg.wrench(toMsg(e.wrench));
        msg.made(e.made);
        contact_events.publish(msg);
      }
      // The state topic keeps the last sample for late joiners: publish the empty hand at
      // the start too, so the task manager can tell "nothing held" from "no robot".
      if (out.held_changed || !held_announced) {
        held_announced = true;
        ece::msg::HeldObjects msg;
        msg.header(header("EE"));
        msg.object_type(now_held.type ? ece::objectSpec(*now_held.type).name : "");
        msg.count(static_cast<std::uint32_t>(now_held.count));
        held.publish(msg);
      }
      for (const sim::HealthOut& h : out.health) {
        if (h.error) {
          ctx.reportError(h.source, h.message);
        } else if (h.source == "fault" || h.message.find(" lost") != std::string::npos) {
          ctx.reportHealth(HealthLevel::kWarn, h.source, h.message);
        } else {
          ctx.log().info("{}: {}", h.source, h.message);
        }
      }
      ++cycles;
    }
    camera_cv.notify_all();
    camera.join();
    ctx.log().info("{} control cycles, {} overruns", cycles, overruns);
    return 0;
  });
}
