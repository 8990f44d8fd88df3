// Table 6.3 out of sample: the grasp model is fitted to Sec. 6.1 only, and this predicts
// Table 6.3's R/N (grasp attempts per order of N = 4 objects) for its five objects from the
// model alone (predictOrderAttempts(), bin_picking.hpp), next to the table's value. One JSON
// object per object type on stdout.
//
//   grasp_model_bench [--model PATH] [--hardware PATH] [--pile N]
//
// --pile sets the initial pile for every type; by default 18 balls and 14 of the others
// (Sec. 6.1.4's pile sizes; the thesis gives none for Table 6.3).
#include "common/core/paths.hpp"
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/grasp_planner.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

struct TableRow {
  const char* object_type;
  double r;  // Table 6.3: R for N = 4
  int pile;  // decision: Sec. 6.1.4's pile of this kind of object
};

// Table 6.3, the values the model is judged against (never an input to it).
constexpr TableRow kTable63[] = {
    {"tennis_ball_60g", 4.3, 18}, {"tennis_ball_180g", 5.0, 18}, {"cylinder", 9.0, 14}, {"lime_net_bag", 5.6, 14},
    {"apple", 7.6, 14},
};
constexpr int kItems = 4;  // Table 6.3: N = 4

}  // namespace

int main(int argc, char** argv) {
  std::string model = ece::dataPath("config/grasp_planner/grasp_model.yaml");
  std::string hardware = ece::dataPath("config/grasp_planner/hardware.yaml");
  int pile = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc || (a != "--model" && a != "--hardware" && a != "--pile")) {
      std::fprintf(stderr, "usage: grasp_model_bench [--model PATH] [--hardware PATH] [--pile N]\n");
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--model") model = v;
    if (a == "--hardware") hardware = v;
    if (a == "--pile") pile = std::atoi(v.c_str());
  }
  const ece::Result<ece::grasp::PlannerConfig> config = ece::grasp::loadPlannerConfig(model, hardware);
  if (!config) {
    std::fprintf(stderr, "grasp_model_bench: %s\n", config.error().c_str());
    return 1;
  }
  const ece::grasp::GraspPlanner planner(*config);
  int failures = 0;
  for (const TableRow& row : kTable63) {
    ece::grasp::GraspRequest request;  // RBO Hand 2, alpha = beta = 0 (Sec. 6.2.3)
    request.object_type = row.object_type;
    const int initial = pile > 0 ? pile : row.pile;
    const auto p = ece::grasp::predictOrderAttempts(planner, request, kItems, initial);
    if (!p) {
      std::fprintf(stderr, "grasp_model_bench: %s: %s\n", row.object_type, p.error().c_str());
      ++failures;
      continue;
    }
    std::printf(
        "{\"bench\":\"table_6_3_prediction\",\"object\":\"%s\",\"end_effector\":\"%s\",\"N\":%d,"
        "\"initial_pile\":%d,\"p_first\":%.4f,\"p_last\":%.4f,\"first_strategy\":\"%s\","
        "\"predicted_R\":%.2f,\"table_R\":%.1f}\n",
        row.object_type, request.end_effector.c_str(), kItems, initial, p->success_by_remaining.front(),
        p->success_by_remaining.back(), p->first_strategy.c_str(), p->attempts, row.r);
  }
  return failures == 0 ? 0 : 1;
}
