// Whole orders on the wire: the simulator, perception, the grasp planner (with the cell's
// arm), the motion planner (the arm's approach), the contingency executor and the task
// manager as real processes, as deploy/demo.sh runs them (deploy/cell/), the test as the
// order client. What it proves: an order of the README's kind completes with the right count;
// a grasp that holds too many is dropped back and the order still ends with the right count;
// bad orders are refused with the reason on the status topic; the same order completes with
// perception and grasp planner on the other vendor; the logger, recording the drop-back order,
// labels each grasp attempt with the objects it held and draws the graph and the robot for
// Foxglove. Domains 140-142.
#include "common/mcap/mcap.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/task_client.hpp"

#include "foxglove/SceneUpdate.pb.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

namespace ece {
namespace {

using namespace std::chrono_literals;

struct Binaries {
  std::string simulator, perception, grasp_planner, motion_planner, executor, task_manager;
  std::string logger;  // "" = none
};

Binaries fastdds() {
  return {ECE_BIN_DIR "/ece_simulator_fastdds",
          ECE_BIN_DIR "/ece_perception_fastdds",
          ECE_BIN_DIR "/ece_grasp_planner_fastdds",
          ECE_BIN_DIR "/ece_motion_planner_fastdds",
          ECE_BIN_DIR "/ece_contingency_executor_fastdds",
          ECE_BIN_DIR "/ece_task_manager_fastdds",
          ""};
}

// --mixed-vendors of deploy/demo.sh: perception and grasp planner on Cyclone DDS.
Binaries mixed() {
  Binaries b = fastdds();
  b.perception = ECE_BIN_DIR "/ece_perception_cyclonedds";
  b.grasp_planner = ECE_BIN_DIR "/ece_grasp_planner_cyclonedds";
  return b;
}

class System {
 public:
  System(int domain, const std::string& name, const Binaries& bin, std::vector<std::string> sim_args = {})
      : dir_(std::filesystem::path(testing::TempDir()) / ("order_" + name)) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::vector<std::string> on{"--domain", std::to_string(domain)};
    auto start = [&](const std::string& binary, const std::string& log, std::vector<std::string> args) {
      args.insert(args.begin(), on.begin(), on.end());
      procs_.push_back(std::make_unique<test::ChildProcess>(binary, args, std::vector<std::string>{},
                                                            (dir_ / (log + ".log")).string()));
      names_.push_back(log);
    };
    start(bin.simulator, "simulator", std::move(sim_args));
    start(bin.perception, "perception", {"--config", ECE_SOURCE_DIR "/deploy/cell/perception.yaml"});
    start(bin.grasp_planner, "grasp_planner", {"--config", ECE_SOURCE_DIR "/deploy/cell/grasp_planner.yaml"});
    start(bin.motion_planner, "motion_planner", {});
    start(bin.executor, "executor", {});
    start(bin.task_manager, "task_manager", {"--config", ECE_SOURCE_DIR "/deploy/cell/task_manager.yaml"});
    if (!bin.logger.empty()) {
      // The live view on a port of its own (loopback, the default live_host).
      start(bin.logger, "logger",
            {"--set", "output_dir=" + (dir_ / "mcap").string(), "--set", "prefix=order", "--set",
             "live_port=" + std::to_string(livePort(domain))});
      logger_ = procs_.back().get();
    }
    client_ = std::make_unique<test::TaskClient>(domain, "order_test");
  }

  test::TaskClient& client() { return *client_; }
  static int livePort(int domain) { return 18700 + domain; }
  const std::filesystem::path& dir() const { return dir_; }

  // The last lines of every log, for a failure message.
  std::string logs() const {
    std::string out;
    for (const auto& p : procs_) {
      const std::string o = p->output();
      out += "---\n" + (o.size() > 3000 ? o.substr(o.size() - 3000) : o);
    }
    return out;
  }
  std::string output(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return procs_[i]->output();
    return "";
  }
  // Stops the logger (SIGTERM) and returns its file, "" when there is none.
  std::string stopLogger() {
    if (!logger_) return "";
    logger_->signal(SIGTERM);
    EXPECT_TRUE(logger_->waitExit(30s)) << logger_->output();
    EXPECT_EQ(logger_->exitCode(), 0) << logger_->output();
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir_ / "mcap", ec))
      if (e.path().extension() == ".mcap") return e.path().string();
    return "";
  }
  bool allRunning() const {
    for (const auto& p : procs_)
      if (!p->running()) return false;
    return true;
  }

 private:
  std::filesystem::path dir_;
  std::vector<std::unique_ptr<test::ChildProcess>> procs_;  // stopped by their destructors
  std::vector<std::string> names_;                          // their logs' names
  test::ChildProcess* logger_ = nullptr;                    // one of procs_
  std::unique_ptr<test::TaskClient> client_;
};

// The first executable `name` on PATH, "" when there is none.
std::string inPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

msg::TaskOrder order(const std::string& id, const std::string& type, std::uint32_t count) {
  msg::TaskOrder o;
  o.order_id(id);
  o.object_type(type);
  o.count(count);
  return o;  // source and destination "": the task manager's one bin and tote
}

TEST(Order, BadOrdersAreRefusedAndAnOrderOfOneCompletes) {
  System sys(140, "one", fastdds());
  ASSERT_TRUE(sys.client().connect()) << sys.logs();
  const auto refused = [&](const msg::TaskOrder& o, const std::string& reason) {
    const auto s = sys.client().send(o, test::ended, 60s);
    ASSERT_TRUE(s) << o.order_id() << "\n" << sys.logs();
    EXPECT_EQ(s->state(), msg::TASK_FAILED);
    EXPECT_EQ(s->attempts(), 0u);
    EXPECT_NE(s->detail().find("refused: " + reason), std::string::npos) << s->detail();
  };
  refused(order("banana", "banana", 1), "object_type \"banana\" is not in the object catalog");
  refused(order("none", "tennis_ball_60g", 0), "count is 0");
  // The simulated bin holds 15; the task manager counts what perception sees of them.
  refused(order("too-many", "tennis_ball_60g", 40), "count 40 is more than the bin holds: the");

  const auto done = sys.client().send(order("one", "tennis_ball_60g", 1), test::ended, 400s);
  ASSERT_TRUE(done) << sys.logs();
  EXPECT_EQ(done->state(), msg::TASK_DONE) << done->detail() << "\n" << sys.logs();
  EXPECT_EQ(done->picked(), 1u);
  EXPECT_GE(done->attempts(), 1u);
  // The arm's approach was planned by the motion planner (rrt_connect, the cell's arm_planner).
  EXPECT_NE(sys.output("motion_planner").find("(rrt_connect): solved"), std::string::npos) << sys.logs();
  EXPECT_TRUE(sys.allRunning()) << sys.logs();
}

// The first grasp holds 2 of an order of 1 (the simulator's grasp_count fault): both go back
// into the bin, and the order still ends with exactly one delivered.
TEST(Order, AGraspHoldingTooManyIsDroppedBackAndTheOrderCompletes) {
  const auto faults = std::filesystem::path(testing::TempDir()) / "order_two_at_once.yaml";
  std::ofstream(faults) << "faults:\n  - {type: grasp_count, grasp: 1, count: 2, name: two_at_once}\n";
  Binaries bin = fastdds();
  bin.logger = ECE_BIN_DIR "/ece_logger_cyclonedds";
  System sys(141, "drop_back", bin, {"--faults", faults.string()});
  ASSERT_TRUE(sys.client().connect()) << sys.logs();
  // Foxglove's own client watches the live view while the order runs: it must decode the
  // graph's scene (protobuf) and the task status (cdr + omgidl) as Foxglove would.
  // node from PATH at run time (deploy/test.sh installs it after the build is configured).
  const std::string node = inPath("node");
  ASSERT_FALSE(node.empty()) << "node is not on PATH: deploy/test.sh installs it (and tests/node's packages)";
  test::ChildProcess live(node,
                          {ECE_SOURCE_DIR "/tests/node/logger_live_check.mjs",
                           "ws://127.0.0.1:" + std::to_string(System::livePort(141)), "400"},
                          {}, (sys.dir() / "live_check.log").string());
  const auto done = sys.client().send(order("drop-back", "tennis_ball_60g", 1), test::ended, 500s);
  ASSERT_TRUE(done) << sys.logs();
  EXPECT_EQ(done->state(), msg::TASK_DONE) << done->detail() << "\n" << sys.logs();
  EXPECT_EQ(done->picked(), 1u);
  EXPECT_GE(done->attempts(), 2u);
  bool dropped_back = false;
  for (const msg::TaskStatus& s : sys.client().of("drop-back"))
    dropped_back |= s.state() == msg::TASK_DROP_OFF && s.detail().find("back into the bin") != std::string::npos;
  EXPECT_TRUE(dropped_back) << "no status said the two went back into the bin";

  ASSERT_TRUE(live.waitExit(60s)) << live.output();
  EXPECT_EQ(live.exitCode(), 0) << live.output() << "\n" << sys.output("logger");

  // The logger labelled each grasp attempt from the executor's runs and the held objects:
  // the first held two, and some attempt held exactly one (the one delivered).
  const std::string path = sys.stopLogger();
  ASSERT_FALSE(path.empty()) << sys.output("logger");
  auto r = mcap::Reader::open(path);
  ASSERT_TRUE(r) << r.error();
  std::vector<std::map<std::string, std::string>> attempts;
  for (const auto& m : r->metadata())
    if (m.name == "grasp_attempt") attempts.push_back(m.metadata);
  ASSERT_GE(attempts.size(), 2u) << sys.output("logger");
  EXPECT_EQ(attempts[0].at("objects_grasped"), "2");
  EXPECT_EQ(attempts[0].at("object_type"), "tennis_ball_60g");
  bool one = false;
  for (const auto& a : attempts) one |= a.at("objects_grasped") == "1" && a.at("result") == "succeeded";
  EXPECT_TRUE(one) << "no attempt labelled with the one object delivered";
  // The ECE graph perception published is drawn: a SceneUpdate with a box per node.
  std::size_t scenes = 0, boxes = 0;
  mcap::ReadOptions o;
  o.topics = {"foxglove/ece_graph"};
  ASSERT_TRUE(r->forEachMessage(
      [&](const mcap::Channel& c, const mcap::Message& m) {
        EXPECT_EQ(c.message_encoding, "protobuf");
        foxglove::SceneUpdate u;
        ASSERT_TRUE(u.ParseFromArray(m.data.data(), static_cast<int>(m.data.size())));
        ++scenes;
        if (u.entities_size() > 0) boxes = std::max<std::size_t>(boxes, u.entities(0).cubes_size());
      },
      o));
  EXPECT_GE(scenes, 1u);
  EXPECT_GE(boxes, 1u);
}

TEST(Order, TheSameOrderCompletesWithPerceptionAndGraspPlannerOnCycloneDds) {
  System sys(142, "mixed", mixed());
  ASSERT_TRUE(sys.client().connect()) << sys.logs();
  const auto done = sys.client().send(order("mixed", "tennis_ball_60g", 1), test::ended, 400s);
  ASSERT_TRUE(done) << sys.logs();
  EXPECT_EQ(done->state(), msg::TASK_DONE) << done->detail() << "\n" << sys.logs();
  EXPECT_EQ(done->picked(), 1u);
}

}  // namespace
}  // namespace ece
