// grasp_bench --runs N: times the symbolic planner on the bin-picking graph of Fig. 6.14
// (Sec. 6.2.3: 6.75 ms on average in the thesis). One JSON object per run on stdout.
//   select_ms: GraspPlanner::plan() (validate, search, select, build the hybrid automaton)
//   search_ms: GraspPlanner::enumerate() alone
// --over-dds belongs to the service benchmark (tests/bench), not to this in-process one.
#include "services/grasp_planner/grasp_planner.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  int runs = 100;
  std::string model = std::string(ECE_GRASP_PLANNER_CONFIG_DIR) + "/grasp_model.yaml";
  std::string hardware = std::string(ECE_GRASP_PLANNER_CONFIG_DIR) + "/hardware.yaml";
  int cardinality = 10;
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
      std::fprintf(stderr, "grasp_bench: --over-dds is measured by the service benchmark, not this in-process one\n");
      return 2;
    } else {
      std::fprintf(stderr, "usage: grasp_bench [--runs N] [--pile CARDINALITY] [--model YAML] [--hardware YAML]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (runs <= 0 || cardinality <= 0) {
    std::fprintf(stderr, "grasp_bench: --runs and --pile must be positive\n");
    return 2;
  }
  const ece::grasp::PlannerConfigLoad cfg = ece::grasp::loadPlannerConfig(model, hardware);
  if (!cfg.config) {
    std::fprintf(stderr, "grasp_bench: %s\n", cfg.error.c_str());
    return 1;
  }
  const ece::grasp::GraspPlanner planner(*cfg.config);
  const ece::EceGraph graph = ece::grasp::makeBinPickingGraph(cardinality);
  ece::grasp::GraspRequest request;  // light tennis ball, RBO Hand 2, best (Sec. 6.2.3)
  using Clock = std::chrono::steady_clock;
  for (int run = 0; run < runs; ++run) {
    const auto t0 = Clock::now();
    const ece::grasp::GraspPlanResult r = planner.plan(graph, request);
    const auto t1 = Clock::now();
    std::string error;
    const auto all = planner.enumerate(graph, request, &error);
    const auto t2 = Clock::now();
    const double select_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double search_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::printf(
        "{\"bench\":\"grasp_select\",\"scene\":\"bin_picking_fig_6_14\",\"run\":%d,\"nodes\":%zu,\"edges\":%zu,"
        "\"success\":%s,\"strategy\":\"%s\",\"probability\":%.4f,\"steps\":%d,\"candidates\":%zu,\"modes\":%zu,"
        "\"select_ms\":%.6f,\"search_ms\":%.6f}\n",
        run, graph.nodes.size(), graph.edges.size(), r.success ? "true" : "false", r.strategy.describe().c_str(),
        r.strategy.probability, r.strategy.stepCount(), all.size(), r.automaton.modes.size(), select_ms, search_ms);
  }
  return 0;
}
