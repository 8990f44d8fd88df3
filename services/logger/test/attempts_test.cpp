// Grasp attempts labelled from execution events and held objects: one record per executor run,
// the objects the hand held after lifting, written into the MCAP file as "grasp_attempt".
#include "services/logger/attempts.hpp"
#include "common/idl/dynamic.hpp"
#include "common/mcap/mcap.hpp"
#include "services/logger/idl_schema.hpp"
#include "services/logger/recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using ece::logger::Attempt;
using ece::logger::GraspAttempts;
using nlohmann::json;

constexpr std::int64_t kS = 1'000'000'000;

json event(const std::string& plan, const std::string& type, const std::string& detail = "") {
  return {{"plan_id", plan}, {"type", type}, {"mode", "m"}, {"detail", detail}};
}
json held(std::uint32_t n, const std::string& type = "tennis_ball_60g") {
  return {{"object_type", n ? type : ""}, {"count", n}};
}

TEST(GraspAttempts, ObjectsGraspedIsTheMostTheHandHeldUntilTheDropOff) {
  GraspAttempts a(2 * kS);
  a.onExecutionEvent(event("p1", "EXEC_STARTED"), 10 * kS);
  a.onHeldObjects(held(1), 12 * kS);
  a.onHeldObjects(held(2), 13 * kS);  // a second ball came along
  a.onExecutionEvent(event("p1", "EXEC_SUCCEEDED"), 14 * kS);
  a.onHeldObjects(held(0), 15 * kS);    // dropped off
  EXPECT_TRUE(a.due(15 * kS).empty());  // still settling
  const auto done = a.due(17 * kS);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].plan_id, "p1");
  EXPECT_EQ(done[0].result, "succeeded");
  EXPECT_EQ(done[0].objects_grasped, 2u);
  EXPECT_EQ(done[0].object_type, "tennis_ball_60g");
  const auto r = done[0].record();
  EXPECT_EQ(r.at("objects_grasped"), "2");
  EXPECT_EQ(r.at("attempt"), "1");
  EXPECT_EQ(r.at("duration_s").substr(0, 3), "4.0");
  EXPECT_EQ(r.at("start_utc"), "1970-01-01T00:00:10.000Z");
  EXPECT_TRUE(a.due(30 * kS).empty());  // returned once
}

TEST(GraspAttempts, AFailedEmptyGraspIsZeroAndANewStartEndsTheLastOnesWindow) {
  GraspAttempts a(2 * kS);
  a.onExecutionEvent(event("p1", "EXEC_STARTED"), 1 * kS);
  a.onExecutionEvent(event("p1", "EXEC_SAFETY_STOP"), 2 * kS);
  a.onExecutionEvent(event("p1", "EXEC_FAILED", "no contact with the wall"), 2 * kS);
  a.onExecutionEvent(event("p2", "EXEC_STARTED"), 3 * kS);  // before p1 settled
  a.onHeldObjects(held(1), 4 * kS);                         // p2's object, not p1's
  auto done = a.due(3 * kS);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].result, "failed");
  EXPECT_EQ(done[0].objects_grasped, 0u);
  EXPECT_TRUE(done[0].safety_stop);
  EXPECT_EQ(done[0].record().at("detail"), "no contact with the wall");
  EXPECT_EQ(done[0].record().count("object_type"), 0u);
  // p2 never ends: finish() closes it as unfinished with what was seen.
  done = a.finish(5 * kS);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].plan_id, "p2");
  EXPECT_EQ(done[0].result, "unfinished");
  EXPECT_EQ(done[0].objects_grasped, 1u);
  EXPECT_EQ(done[0].index, 2u);
  EXPECT_EQ(a.pending(), 0u);
}

TEST(GraspAttempts, TheTaskManagersDropOffIsNotAGraspAttempt) {
  GraspAttempts a(2 * kS);
  a.onTaskStatus({{"order_id", "o1"}, {"state", "TASK_EXECUTE"}, {"attempts", 3u}});
  a.onExecutionEvent(event("o1/3", "EXEC_STARTED"), 1 * kS);
  a.onHeldObjects(held(1), 2 * kS);
  a.onExecutionEvent(event("o1/3", "EXEC_SUCCEEDED"), 3 * kS);
  a.onTaskStatus({{"order_id", "o1"}, {"state", "TASK_DROP_OFF"}, {"attempts", 3u}});
  a.onExecutionEvent(event("o1/3/drop_off_tote", "EXEC_STARTED"), 4 * kS);  // not an attempt
  a.onHeldObjects(held(0), 4 * kS);
  a.onExecutionEvent(event("o1/3/drop_off_tote", "EXEC_SUCCEEDED"), 9 * kS);
  const auto done = a.finish(20 * kS);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].plan_id, "o1/3");
  EXPECT_EQ(done[0].objects_grasped, 1u);
  EXPECT_EQ(done[0].record().at("order_id"), "o1");
  EXPECT_EQ(done[0].record().at("task_attempt"), "3");
}

TEST(GraspAttempts, EventsOfUnknownRunsAndBadValuesAreIgnored) {
  GraspAttempts a;
  a.onExecutionEvent(event("old", "EXEC_SUCCEEDED"), 1 * kS);  // started before the logger
  a.onExecutionEvent(json{{"plan_id", 5}}, 1 * kS);
  a.onExecutionEvent(json::object(), 1 * kS);
  a.onHeldObjects(json{{"count", "many"}}, 1 * kS);
  EXPECT_TRUE(a.finish(10 * kS).empty());
}

TEST(GraspAttempts, TheRecorderWritesOneMetadataRecordPerAttempt) {
  const std::string kIdlDir = std::string(ECE_SOURCE_DIR) + "/idl";
  auto schemas =
      std::make_shared<const ece::logger::IdlSchemas>(ece::logger::IdlSchemas::fromDirectory(kIdlDir).value());
  const auto registry = ece::idl::TypeRegistry::fromDirectory(kIdlDir);
  const auto* ev = registry.find("ece::msg::ExecutionEvent");
  const auto* ho = registry.find("ece::msg::HeldObjects");
  ASSERT_TRUE(ev && ho);
  const std::string dir = (std::filesystem::temp_directory_path() / "ece_logger_attempts_test").string();
  std::filesystem::remove_all(dir);
  ece::logger::RecorderOptions o;
  o.output_dir = dir;
  std::string path;
  {
    ece::logger::Recorder rec(o, schemas);
    ASSERT_TRUE(rec.start(100 * kS));
    auto write = [&](const char* topic, const char* type, const ece::idl::Type* t, const json& j, std::int64_t at) {
      const auto bytes = ece::idl::encode(*t, j);
      ASSERT_TRUE(rec.write({topic, type, bytes.data(), bytes.size(), 0, at}));
    };
    write("ece/execution_events", "ece::msg::ExecutionEvent", ev, event("p1", "EXEC_STARTED"), 101 * kS);
    write("ece/held_objects", "ece::msg::HeldObjects", ho, held(1), 102 * kS);
    write("ece/execution_events", "ece::msg::ExecutionEvent", ev, event("p1", "EXEC_SUCCEEDED"), 103 * kS);
    ASSERT_TRUE(rec.tick(110 * kS));  // settled: written
    write("ece/execution_events", "ece::msg::ExecutionEvent", ev, event("p2", "EXEC_STARTED"), 111 * kS);
    path = rec.currentPath();
    ASSERT_TRUE(rec.close());  // p2 is written as unfinished
  }
  auto reader = ece::mcap::Reader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  std::vector<std::map<std::string, std::string>> records;
  for (const auto& m : reader->metadata())
    if (m.name == "grasp_attempt") records.push_back(m.metadata);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].at("plan_id"), "p1");
  EXPECT_EQ(records[0].at("result"), "succeeded");
  EXPECT_EQ(records[0].at("objects_grasped"), "1");
  EXPECT_EQ(records[0].at("object_type"), "tennis_ball_60g");
  EXPECT_EQ(records[1].at("plan_id"), "p2");
  EXPECT_EQ(records[1].at("result"), "unfinished");
  std::filesystem::remove_all(dir);
}

}  // namespace
