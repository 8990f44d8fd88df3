#include "services/task_manager/task_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

namespace ece::task {
namespace {

const std::string kShipped = std::string(ECE_SOURCE_DIR) + "/services/task_manager/config/task_manager.yaml";

Result<TaskConfig> parse(const std::string& yaml) { return parseTaskConfig(YAML::Load(yaml), "t.yaml"); }

TEST(TaskConfig, TheShippedFileIsTheDefaults) {
  const auto shipped = parseTaskConfig(YAML::LoadFile(kShipped), kShipped);
  ASSERT_TRUE(shipped) << shipped.error();
  const TaskConfig d;
  EXPECT_EQ(shipped->max_attempts, d.max_attempts);
  EXPECT_EQ(shipped->timeouts.execute_s, d.timeouts.execute_s);
  EXPECT_EQ(shipped->grasp.end_effector, d.grasp.end_effector);
  EXPECT_TRUE(shipped->tote.X_W_EE.isApprox(d.tote.X_W_EE, 1e-12));
  EXPECT_TRUE(shipped->bin.X_W_EE.isApprox(d.bin.X_W_EE, 1e-12));
  EXPECT_EQ(shipped->drop_off.hardware.gains.joint_kp, d.drop_off.hardware.gains.joint_kp);
  // Every leaf of the shipped file is a key the runner accepts.
  const auto& keys = taskConfigKeys();
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& p) {
    for (const auto& kv : n) {
      const std::string key = p.empty() ? kv.first.as<std::string>() : p + "." + kv.first.as<std::string>();
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      ASSERT_TRUE(kv.second.IsMap()) << key << " is not in taskConfigKeys()";
      walk(kv.second, key);
    }
  };
  walk(YAML::LoadFile(kShipped), "");
  EXPECT_TRUE(parseTaskConfig(YAML::Node(), "empty"));
}

TEST(TaskConfig, ValuesAreRead) {
  const auto c = parse(R"(
grasp: {mode: sample, seed: 7, min_probability: 0.4}
timeouts: {plan_s: 2.5, order_s: 600}
max_attempts: 12
fresh_by: receipt
drop_off: {tote_pose: {xyz: [0.5, 0.5, 0.3]}, hand_open_time_s: 2}
hardware: {controllers: {hand: SimpleRBOHandController}, safety: {safe_mode: gravity_compensation}}
)");
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->grasp.mode, "sample");
  EXPECT_EQ(c->grasp.seed, 7u);
  EXPECT_EQ(c->timeouts.plan_s, 2.5);
  EXPECT_EQ(c->timeouts.order_s, 600);
  EXPECT_EQ(c->max_attempts, 12);
  EXPECT_EQ(c->fresh_by, Freshness::kReceipt);
  EXPECT_EQ(c->drop_off.hand_open_time_s, 2);
  const Eigen::Matrix3d R = c->tote.X_W_EE.topLeftCorner<3, 3>();
  EXPECT_TRUE(R.isIdentity());  // rpy left out: identity
  EXPECT_EQ(c->tote.X_W_EE(0, 3), 0.5);
  EXPECT_EQ(c->drop_off.hardware.controllers.hand, "SimpleRBOHandController");
  EXPECT_EQ(c->drop_off.hardware.safety.safe_mode, SafeMode::kGravityCompensation);
}

TEST(TaskConfig, BadValuesNameTheKey) {
  const auto error = [](const std::string& yaml) {
    const auto c = parse(yaml);
    return c ? std::string("(accepted)") : c.error();
  };
  EXPECT_EQ(error("timeouts: {plan_s: 0}"), "t.yaml: timeouts.plan_s must be in (0, 31536000]");
  EXPECT_EQ(error("timeouts: {plan_s: fast}"), "t.yaml: timeouts.plan_s: expected a number, got 'fast'");
  EXPECT_EQ(error("timeouts: {held_s: 1, held_settle_s: 1}"),
            "t.yaml: timeouts.held_settle_s must be >= 0 and less than timeouts.held_s");
  EXPECT_EQ(error("max_attempts: 0"), "t.yaml: max_attempts must be in [1, 100000]");
  EXPECT_EQ(error("grasp: {mode: greedy}"), "t.yaml: grasp.mode: expected best, random or sample, got 'greedy'");
  EXPECT_EQ(error("grasp: {min_probability: 2}"), "t.yaml: grasp.min_probability must be in [0, 1]");
  EXPECT_EQ(error("grasp: {seed: -1}"), "t.yaml: grasp.seed: must be >= 0");
  EXPECT_EQ(error("fresh_by: magic"), "t.yaml: fresh_by: expected stamp or receipt, got 'magic'");
  EXPECT_EQ(error("drop_off: {tote_pose: {xyz: [1, 2]}}"), "t.yaml: drop_off.tote_pose.xyz: expected 3 numbers, got 2");
  EXPECT_EQ(error("drop_off: {bin_pose: {xyz: [0, 0, 0], quat: [1, 0, 0, 0]}}"),
            "t.yaml: drop_off.bin_pose.quat: unknown key (known: xyz, rpy)");
  EXPECT_EQ(error("drop_off: {tote_pose: {rpy: [0, 0, 0]}}"), "t.yaml: drop_off.tote_pose.xyz: missing");
  EXPECT_EQ(error("hardware: {safety: {safe_mode: float}}"),
            "t.yaml: hardware.safety.safe_mode: \"float\" is not hold or gravity_compensation");
  EXPECT_EQ(error("hardware: {safety: {max_joint_speed_rad_s: [3, 3]}}"),
            "t.yaml: hardware.gains.joint_kp has 7 values but hardware.safety.max_joint_speed_rad_s has 2 joints");
  EXPECT_EQ(error("hardware: {controllers: {hold: \"\"}}"), "t.yaml: hardware.controllers.hold is empty");
  EXPECT_EQ(error("hardware: {gains: 3}"), "t.yaml: hardware.gains: expected a map");
  EXPECT_EQ(error("source: tote"), "t.yaml: source and destination must differ");
  EXPECT_EQ(error("timeouts: 5"), "t.yaml: timeouts: expected a map");
  EXPECT_EQ(error("[1, 2]"), "t.yaml: the document must be a map");
}

}  // namespace
}  // namespace ece::task
