// grasp_bench --runs N: times the symbolic planner on the bin-picking graph of Fig. 6.14
// (Sec. 6.2.3: 6.75 ms on average in the thesis). One JSON object per run on stdout.
//   select_ms: GraspPlanner::plan() (validate, search, select, build the hybrid automaton)
//   search_ms: GraspPlanner::enumerate() alone
// grasp_bench --over-dds --runs N [--service PATH] [--domain D] [--warmup W]: starts a real
// grasp_planner process (default: this build's ece_grasp_planner_fastdds), publishes the
// same graph and times each GraspRequest -> GraspPlan over DDS:
//   roundtrip_ms: Client::call() from publishing the request to holding the decoded reply
// --check-motion [--motion-planner PATH] also starts a motion_planner process (default: this
// build's ece_motion_planner_fastdds) and sets check_motion, so each reply includes the
// approach/slide planning of the candidates tried ("trajectories": plans in the reply).
// A median/p99 summary goes to stderr.
// grasp_bench --dense [--runs N]: the in-process timing on makeDenseGraph(1000, 99000), a
// hostile graph at the service's default size limits (issue 12), without and with
// check_motion's geometric filter; "max_rss_mb" is the process's peak so far.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/core/paths.hpp"
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/wire.hpp"
#include "tests/support/child_process.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

struct OverDds {
  std::string service = ECE_GRASP_PLANNER_SERVICE;
  int domain = 100;  // no test uses 100-109
  int warmup = 20;
  bool check_motion = false;
  std::string motion_planner = ECE_MOTION_PLANNER_SERVICE;
};

int runOverDds(const OverDds& o, int runs, int cardinality) {
  using namespace std::chrono_literals;
  using Clock = std::chrono::steady_clock;
  const std::string log = "/tmp/grasp_bench_service_" + std::to_string(::getpid()) + ".log";
  ece::test::ChildProcess service(o.service, {"--domain", std::to_string(o.domain), "--log-level", "warn"}, {}, log);
  if (!service.started()) {
    std::fprintf(stderr, "grasp_bench: cannot start %s\n", o.service.c_str());
    return 1;
  }
  std::unique_ptr<ece::test::ChildProcess> motion_planner;
  if (o.check_motion) {
    motion_planner = std::make_unique<ece::test::ChildProcess>(
        o.motion_planner, std::vector<std::string>{"--domain", std::to_string(o.domain), "--log-level", "warn"},
        std::vector<std::string>{}, log + ".motion_planner");
    if (!motion_planner->started()) {
      std::fprintf(stderr, "grasp_bench: cannot start %s\n", o.motion_planner.c_str());
      return 1;
    }
  }
  auto participant = ece::bus::createParticipant({.domain_id = o.domain, .name = "grasp_bench", .profile_file = ""});
  ece::bus::Publisher<ece::msg::EceGraph> graphs(*participant, ece::bus::topics::kEceGraph);
  ece::bus::Client<ece::msg::GraspRequest, ece::msg::GraspPlan> client(*participant, ece::bus::topics::kGraspRequest,
                                                                       ece::bus::topics::kGraspReply, "grasp_bench");
  if (!client.waitForServer(20s) || !graphs.waitForSubscribers(1, 20s)) {
    std::fprintf(stderr, "grasp_bench: %s did not come up on domain %d (log: %s)\n%s", o.service.c_str(), o.domain,
                 log.c_str(), service.output().c_str());
    return 1;
  }
  const ece::EceGraph graph = ece::grasp::makeBinPickingGraph(cardinality);
  graphs.publish(ece::convert::toMsg(graph));
  ece::grasp::GraspRequest domain_request;
  domain_request.check_motion = o.check_motion;
  const ece::msg::GraspRequest request = ece::grasp::toMsg(domain_request);
  // The graph travels on its own topic: wait until the service plans with it (and, with
  // --check-motion, until it reaches the motion planner).
  bool ready = false;
  for (const auto deadline = Clock::now() + 30s; !ready && Clock::now() < deadline;) {
    auto rep = client.call(request, 10s);
    ready = rep && rep->success() && (!o.check_motion || !rep->trajectories().empty());
    if (!ready) std::this_thread::sleep_for(20ms);
  }
  if (!ready) {
    std::fprintf(stderr, "grasp_bench: the service never planned with the bin graph (log: %s)\n", log.c_str());
    return 1;
  }
  for (int i = 0; i < o.warmup; ++i) client.call(request, 10s);
  std::vector<double> times;
  for (int run = 0; run < runs; ++run) {
    std::string error;
    const auto t0 = Clock::now();
    const auto rep = client.call(request, 20s, &error);
    const auto t1 = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const bool ok = rep && rep->success();
    if (rep) times.push_back(ms);
    std::printf(
        "{\"bench\":\"grasp_roundtrip\",\"scene\":\"bin_picking_fig_6_14\",\"run\":%d,\"client_vendor\":\"%s\","
        "\"service\":\"%s\",\"nodes\":%zu,\"edges\":%zu,\"success\":%s,\"steps\":%zu,\"xml_bytes\":%zu,"
        "\"check_motion\":%s,\"trajectories\":%zu,\"roundtrip_ms\":%.6f}\n",
        run, participant->vendor(), o.service.substr(o.service.find_last_of('/') + 1).c_str(), graph.nodes.size(),
        graph.edges.size(), ok ? "true" : "false", rep ? rep->strategy().steps().size() : 0,
        rep ? rep->automaton_xml().size() : 0, o.check_motion ? "true" : "false", rep ? rep->trajectories().size() : 0,
        rep ? ms : -1.0);
    if (!rep) std::fprintf(stderr, "grasp_bench: run %d: %s\n", run, error.c_str());
  }
  std::fflush(stdout);
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    const auto at = [&](double q) {
      return times[std::min(times.size() - 1, static_cast<std::size_t>(q * times.size()))];
    };
    std::fprintf(stderr, "grasp_bench --over-dds: %zu replies, roundtrip_ms median %.3f p90 %.3f p99 %.3f max %.3f\n",
                 times.size(), at(0.5), at(0.9), at(0.99), times.back());
  }
  return static_cast<int>(times.size()) == runs ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100;
  std::string model = ece::dataPath("config/grasp_planner/grasp_model.yaml");
  std::string hardware = ece::dataPath("config/grasp_planner/hardware.yaml");
  int cardinality = 10;
  bool over_dds = false;
  bool dense = false;
  OverDds dds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "grasp_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") {
      runs = std::atoi(next().c_str());
    } else if (a == "--model") {
      model = next();
    } else if (a == "--hardware") {
      hardware = next();
    } else if (a == "--pile") {
      cardinality = std::atoi(next().c_str());
    } else if (a == "--over-dds") {
      over_dds = true;
    } else if (a == "--dense") {
      dense = true;
    } else if (a == "--service") {
      dds.service = next();
    } else if (a == "--domain") {
      dds.domain = std::atoi(next().c_str());
    } else if (a == "--warmup") {
      dds.warmup = std::atoi(next().c_str());
    } else if (a == "--check-motion") {
      dds.check_motion = true;
    } else if (a == "--motion-planner") {
      dds.motion_planner = next();
    } else {
      std::fprintf(stderr,
                   "usage: grasp_bench [--runs N] [--pile CARDINALITY | --dense] [--model YAML] [--hardware YAML]\n"
                   "       grasp_bench --over-dds [--runs N] [--pile CARDINALITY] [--service PATH] [--domain D] "
                   "[--warmup W] [--check-motion [--motion-planner PATH]]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (runs <= 0 || cardinality <= 0) {
    std::fprintf(stderr, "grasp_bench: --runs and --pile must be positive\n");
    return 2;
  }
  if (over_dds) {
    if (dds.domain < 0 || dds.domain > 232 || dds.warmup < 0) {
      std::fprintf(stderr, "grasp_bench: --domain must be in [0, 232] and --warmup >= 0\n");
      return 2;
    }
    return runOverDds(dds, runs, cardinality);
  }
  const ece::Result<ece::grasp::PlannerConfig> cfg = ece::grasp::loadPlannerConfig(model, hardware);
  if (!cfg) {
    std::fprintf(stderr, "grasp_bench: %s\n", cfg.error().c_str());
    return 1;
  }
  const ece::grasp::GraspPlanner planner(*cfg);
  ece::grasp::GraspRequest request;  // light tennis ball, RBO Hand 2, best (Sec. 6.2.3)
  using Clock = std::chrono::steady_clock;
  if (dense) {
    const ece::EceGraph graph = ece::grasp::makeDenseGraph(1000, 99000);
    for (int run = 0; run < runs; ++run) {
      request.check_motion = run % 2 == 1;
      const auto t0 = Clock::now();
      const ece::grasp::GraspPlanResult r = planner.plan(graph, request);
      const double plan_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      std::printf(
          "{\"bench\":\"grasp_select\",\"scene\":\"dense_1000_99000\",\"run\":%d,\"nodes\":%zu,\"edges\":%zu,"
          "\"check_motion\":%s,\"success\":%s,\"candidates\":%zu,\"select_ms\":%.3f,\"max_rss_mb\":%.1f}\n",
          run, graph.nodes.size(), graph.edges.size(), request.check_motion ? "true" : "false",
          r.success ? "true" : "false", r.candidates.size(), plan_ms, static_cast<double>(ru.ru_maxrss) / 1024.0);
      if (!r.success) std::fprintf(stderr, "grasp_bench: run %d: %s\n", run, r.error.c_str());
    }
    return 0;
  }
  const ece::EceGraph graph = ece::grasp::makeBinPickingGraph(cardinality);
  for (int run = 0; run < runs; ++run) {
    const auto t0 = Clock::now();
    const ece::grasp::GraspPlanResult r = planner.plan(graph, request);
    const auto t1 = Clock::now();
    const auto all = planner.enumerate(graph, request);
    const auto t2 = Clock::now();
    const double select_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double search_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::printf(
        "{\"bench\":\"grasp_select\",\"scene\":\"bin_picking_fig_6_14\",\"run\":%d,\"nodes\":%zu,\"edges\":%zu,"
        "\"success\":%s,\"strategy\":\"%s\",\"probability\":%.4f,\"steps\":%d,\"candidates\":%zu,\"modes\":%zu,"
        "\"select_ms\":%.6f,\"search_ms\":%.6f}\n",
        run, graph.nodes.size(), graph.edges.size(), r.success ? "true" : "false", r.strategy.describe().c_str(),
        r.strategy.probability, r.strategy.stepCount(), all ? all->size() : 0, r.automaton.modes.size(), select_ms,
        search_ms);
  }
  return 0;
}
