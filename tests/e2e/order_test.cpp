// Whole orders on the wire: the simulator, perception, the grasp planner (with the cell's
// arm), the motion planner (the arm's approach), the contingency executor and the task
// manager as real processes, as deploy/demo.sh runs them (deploy/cell/), the test as the
// order client. What it proves: an order of the README's kind completes with the right count;
// a grasp that holds too many is dropped back and the order still ends with the right count;
// bad orders are refused with the reason on the status topic; the same order completes with
// perception and grasp planner on the other vendor. Domains 140-142.
#include "tests/support/child_process.hpp"
#include "tests/support/task_client.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

namespace ece {
namespace {

using namespace std::chrono_literals;

struct Binaries {
  std::string simulator, perception, grasp_planner, motion_planner, executor, task_manager;
};

Binaries fastdds() {
  return {ECE_BIN_DIR "/ece_simulator_fastdds",   ECE_BIN_DIR "/ece_perception_fastdds",
          ECE_BIN_DIR "/ece_grasp_planner_fastdds", ECE_BIN_DIR "/ece_motion_planner_fastdds",
          ECE_BIN_DIR "/ece_contingency_executor_fastdds", ECE_BIN_DIR "/ece_task_manager_fastdds"};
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
    client_ = std::make_unique<test::TaskClient>(domain, "order_test");
  }

  test::TaskClient& client() { return *client_; }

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
  bool allRunning() const {
    for (const auto& p : procs_)
      if (!p->running()) return false;
    return true;
  }

 private:
  std::filesystem::path dir_;
  std::vector<std::unique_ptr<test::ChildProcess>> procs_;  // stopped by their destructors
  std::vector<std::string> names_;                           // their logs' names
  std::unique_ptr<test::TaskClient> client_;
};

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
  System sys(141, "drop_back", fastdds(), {"--faults", faults.string()});
  ASSERT_TRUE(sys.client().connect()) << sys.logs();
  const auto done = sys.client().send(order("drop-back", "tennis_ball_60g", 1), test::ended, 500s);
  ASSERT_TRUE(done) << sys.logs();
  EXPECT_EQ(done->state(), msg::TASK_DONE) << done->detail() << "\n" << sys.logs();
  EXPECT_EQ(done->picked(), 1u);
  EXPECT_GE(done->attempts(), 2u);
  bool dropped_back = false;
  for (const msg::TaskStatus& s : sys.client().of("drop-back"))
    dropped_back |= s.state() == msg::TASK_DROP_OFF && s.detail().find("back into the bin") != std::string::npos;
  EXPECT_TRUE(dropped_back) << "no status said the two went back into the bin";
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
