// e2e_bench: the closed loop's reaction time, on real processes. The simulator (robot and
// camera), perception, the grasp planner, the contingency executor and the task manager run
// as in deploy/demo.sh; the bench sends orders of one object and listens to every topic of
// the chain. Per run: from the camera cloud that the grasp was planned on to the executor's
// first RobotCommand of that grasp (cloud_to_command_ms), and the time of each stage:
//
//   perception     cloud received            -> graph of that cloud received
//   task_manager   graph received            -> GraspRequest, and GraspPlan -> ExecuteRequest
//   grasp_planner  GraspRequest              -> GraspPlan
//   executor       ExecuteRequest            -> first RobotCommand
//
// Times are when this process receives each sample (one steady clock), so each stage holds
// the transport of its output too. Samples are matched by request id and plan id; one that
// overtakes its cause on the way here counts as arriving with it (that stage: 0 ms). Every order after the first waits for a cloud taken after
// the last motion, so that cloud is the start; a run whose cloud came before its order was
// sent (the first, which uses the graph already there) is reported with "stale": true and
// left out of the summary.
//
//   e2e_bench [--runs N] [--arm] [--build-dir DIR] [--domain N] [--timeout S] [--summary-only]
//
// --arm runs the cell's grasp planner and task manager (deploy/cell/: the Panda, check_motion)
// and a motion planner: the approach is then checked along the arm's whole path (IK tracking,
// collisions) and its joint move from home planned by the motion planner.
// Prints one JSON object per run, then {"summary": ...}.
#include "common/bus/bus.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/task_client.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace {

using namespace std::chrono_literals;
namespace bus = ece::bus;
namespace msg = ece::msg;
using Clock = std::chrono::steady_clock;

std::string idOf(const msg::RequestId& r) { return r.client_id() + "#" + std::to_string(r.sequence_number()); }

std::int64_t stampNs(const msg::Header& h) {
  return std::int64_t(h.stamp().sec()) * 1000000000 + std::int64_t(h.stamp().nanosec());
}

// What arrived when, per topic of the chain.
struct Trace {
  std::mutex mutex;
  std::map<std::int64_t, Clock::time_point> clouds;                       // by stamp
  std::vector<std::pair<std::int64_t, Clock::time_point>> graphs;         // stamp, received
  std::vector<std::pair<std::string, Clock::time_point>> requests;  // request id, received
  std::map<std::string, std::pair<Clock::time_point, bool>> plans;   // by request id: received, success
  std::vector<Clock::time_point> commands;
  std::vector<std::pair<std::string, Clock::time_point>> executes;        // plan_id, received

};

std::optional<Clock::time_point> firstAfter(const std::vector<Clock::time_point>& v, Clock::time_point t) {
  for (const auto& x : v)
    if (x >= t) return x;
  return std::nullopt;
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"e2e_bench: cloud to first robot command through the real processes"};
  int runs = 5;
  bool arm = false;
  std::string build_dir = ECE_BINARY_DIR;
  int domain = 145;
  double timeout_s = 300;
  bool summary_only = false;
  app.add_option("--runs", runs, "orders of one object (the first is a warm-up: stale)")->check(CLI::Range(1, 1000));
  app.add_flag("--arm", arm, "the cell's grasp planner and task manager (deploy/cell/) and a motion planner: the approach checked along the arm and planned in joint space");
  app.add_option("--build-dir", build_dir, "where bin/ has the service binaries");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--timeout", timeout_s, "per order [s]");
  app.add_flag("--summary-only", summary_only, "print only the summary object");
  CLI11_PARSE(app, argc, argv);

  const std::string bin = build_dir + "/bin/";
  const auto dir = std::filesystem::temp_directory_path() / ("e2e_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> on{"--domain", std::to_string(domain)};
  std::vector<std::unique_ptr<ece::test::ChildProcess>> procs;
  auto start = [&](const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), on.begin(), on.end());
    procs.push_back(std::make_unique<ece::test::ChildProcess>(bin + name, args, std::vector<std::string>{},
                                                              (dir / (name + ".log")).string()));
  };
  std::vector<std::string> planner_args, manager_args;
  if (arm) {
    planner_args = {"--config", ECE_SOURCE_DIR "/deploy/cell/grasp_planner.yaml"};
    manager_args = {"--config", ECE_SOURCE_DIR "/deploy/cell/task_manager.yaml"};
  }
  // One attempt per order: a run measures one grasp's chain, whatever its outcome.
  manager_args.insert(manager_args.end(), {"--set", "max_attempts=1"});
  start("ece_simulator_fastdds", {});
  start("ece_perception_fastdds", {"--config", ECE_SOURCE_DIR "/deploy/cell/perception.yaml"});
  start("ece_grasp_planner_fastdds", planner_args);
  if (arm) start("ece_motion_planner_fastdds", {});
  start("ece_contingency_executor_fastdds", {});
  start("ece_task_manager_fastdds", manager_args);

  Trace tr;
  ece::test::TaskClient client(domain, "e2e_bench");
  bus::Subscriber<msg::PointCloud> clouds(*client.participant, bus::topics::kPoints, [&](msg::PointCloud&& c) {
    std::lock_guard lock(tr.mutex);
    tr.clouds[stampNs(c.header())] = Clock::now();
  });
  bus::Subscriber<msg::EceGraph> graphs(*client.participant, bus::topics::kEceGraph, [&](msg::EceGraph&& g) {
    std::lock_guard lock(tr.mutex);
    tr.graphs.emplace_back(stampNs(g.header()), Clock::now());
  });
  // A reply may overtake its request on the way to this process: match them by request id.
  bus::Subscriber<msg::GraspRequest> requests(*client.participant, bus::topics::kGraspRequest,
                                              [&](msg::GraspRequest&& r) {
                                                std::lock_guard lock(tr.mutex);
                                                tr.requests.emplace_back(idOf(r.request()), Clock::now());
                                              });
  bus::Subscriber<msg::GraspPlan> plans(*client.participant, bus::topics::kGraspReply, [&](msg::GraspPlan&& p) {
    std::lock_guard lock(tr.mutex);
    tr.plans.emplace(idOf(p.request()), std::make_pair(Clock::now(), p.success()));
  });
  bus::Subscriber<msg::ExecuteRequest> executes(*client.participant, bus::topics::kExecuteRequest,
                                                [&](msg::ExecuteRequest&& r) {
                                                  std::lock_guard lock(tr.mutex);
                                                  tr.executes.emplace_back(r.plan_id(), Clock::now());
                                                });
  bus::Subscriber<msg::RobotCommand> commands(*client.participant, bus::topics::kRobotCommand,
                                              [&](msg::RobotCommand&&) {
                                                std::lock_guard lock(tr.mutex);
                                                tr.commands.push_back(Clock::now());
                                              });

  std::cerr << "e2e_bench: starting the processes (logs in " << dir.string() << ")\n";
  if (!client.connect(std::chrono::seconds(30))) {
    std::cerr << "e2e_bench: the task manager did not come up\n" << procs.back()->output() << "\n";
    return 1;
  }
  std::vector<double> total, perception, task_manager, grasp_planner, executor;
  int failed = 0;
  for (int run = 0; run < runs; ++run) {
    msg::TaskOrder order;
    order.order_id("bench-" + std::to_string(run));
    order.object_type("tennis_ball_60g");
    order.count(1);
    const Clock::time_point sent = Clock::now();
    std::cerr << "e2e_bench: run " << run + 1 << "/" << runs << ": order " << order.order_id() << "\n";
    const auto end = client.send(order, ece::test::ended, std::chrono::seconds(static_cast<long>(timeout_s)));
    std::this_thread::sleep_for(200ms);
    nlohmann::json j{{"run", run}, {"order", order.order_id()}};
    if (!end) {
      j["error"] = "the order did not end within " + std::to_string(timeout_s) + " s";
      if (!summary_only) std::cout << j.dump() << std::endl;
      ++failed;
      continue;
    }
    j["order_state"] = end->state() == msg::TASK_DONE ? "done" : "failed";
    std::lock_guard lock(tr.mutex);
    // The first request of this order that got a plan: failed plans before it (no feasible
    // strategy on that graph) are the task manager waiting for a new look, not reaction time.
    std::optional<Clock::time_point> t0, t1, t2, t3, t4, t5;
    for (const auto& [id, t] : tr.requests) {
      const auto p = tr.plans.find(id);
      if (t < sent || p == tr.plans.end() || !p->second.second) continue;
      t2 = t;
      t3 = std::max(p->second.first, t);
      break;
    }
    std::int64_t stamp = 0;
    if (t2) {
      for (const auto& [s, t] : tr.graphs)
        if (t <= *t2) t1 = t, stamp = s;
      if (const auto c = tr.clouds.find(stamp); t1 && c != tr.clouds.end()) t0 = c->second;
    }
    if (t3) {  // the grasp of attempt 1 (the task manager's plan ids: <order>/<attempt>)
      for (const auto& [id, t] : tr.executes)
        if (id == order.order_id() + "/1") {
          t4 = std::max(t, *t3);
          break;  // the first sample of it (a client may send a request again)
        }
    }
    if (t2) {  // distinct requests (a client sends a request again until answered)
      std::set<std::string> before;
      for (const auto& [id, t] : tr.requests)
        if (t >= sent && t < *t2) before.insert(id);
      j["plan_failures_before"] = before.size();
    }
    if (t4) t5 = firstAfter(tr.commands, *t4);
    if (t1 && !t0) {  // planned on a graph whose cloud came before this bench listened
      j["stale"] = true;
      if (!summary_only) std::cout << j.dump() << std::endl;
      continue;
    }
    if (!t0 || !t5) {
      j["error"] = !t2   ? "no successful grasp plan (" + end->detail() + ")"
                   : !t0 ? "no graph before the grasp request"
                   : !t4 ? "no execute request of attempt 1"
                         : "no robot command";
      if (!summary_only) std::cout << j.dump() << std::endl;
      ++failed;
      continue;
    }
    const double stages[] = {ms(*t0, *t1), ms(*t1, *t2) + ms(*t3, *t4), ms(*t2, *t3), ms(*t4, *t5)};
    const double all = ms(*t0, *t5);
    j["cloud_to_command_ms"] = all;
    j["stale"] = *t0 < sent;
    j["ms"] = {{"perception", stages[0]}, {"task_manager", stages[1]}, {"grasp_planner", stages[2]},
               {"executor", stages[3]}};
    j["share"] = {{"perception", stages[0] / all}, {"task_manager", stages[1] / all},
                  {"grasp_planner", stages[2] / all}, {"executor", stages[3] / all}};
    if (!summary_only) std::cout << j.dump() << std::endl;
    if (*t0 < sent) continue;
    total.push_back(all);
    perception.push_back(stages[0]);
    task_manager.push_back(stages[1]);
    grasp_planner.push_back(stages[2]);
    executor.push_back(stages[3]);
  }
  const double m = median(total);
  nlohmann::json s{{"runs", runs},
                   {"measured", total.size()},
                   {"failed", failed},
                   {"arm", arm},
                   {"median_cloud_to_command_ms", m},
                   {"min_ms", total.empty() ? 0 : *std::min_element(total.begin(), total.end())},
                   {"max_ms", total.empty() ? 0 : *std::max_element(total.begin(), total.end())},
                   {"median_ms",
                    {{"perception", median(perception)},
                     {"task_manager", median(task_manager)},
                     {"grasp_planner", median(grasp_planner)},
                     {"executor", median(executor)}}}};
  std::cout << nlohmann::json{{"summary", s}}.dump() << std::endl;
  return total.empty() && runs > 1 ? 1 : 0;
}
