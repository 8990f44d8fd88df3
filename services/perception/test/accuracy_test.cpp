// 100 random rendered scenes (bins and tables, Table 6.1 objects, sensor noise and dropout):
// every detected EC is compared with the scene file's ground truth, and the detected graph
// with the graph built from the ground truth. Issue #4 targets: support normal <= 1 deg,
// wall offset <= 5 mm, corner angle <= 2 deg, pile box centre <= 1 cm, kinds and edges
// right, on >= 95 % of the scenes.
#include "common/render/depth_camera.hpp"
#include "services/perception/detector.hpp"
#include "services/perception/test/scene_truth.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>

namespace ece::perception {
namespace {

using test::angleDeg;

struct Eval {
  bool pass = true;
  std::string why;
  double normal_err = 0, wall_err = 0, corner_err = 0, pile_err = 0;
};

void failIf(Eval& e, bool bad, const std::string& what) {
  if (bad) {
    e.pass = false;
    e.why += what + "; ";
  }
}

// Matches detected nodes to truth nodes of the same kind by hand-region centre; returns
// detected index -> truth index (-1 unmatched).
std::vector<int> matchNodes(const ece::EceGraph& det, const ece::EceGraph& gt) {
  std::vector<int> m(det.nodes.size(), -1);
  std::vector<bool> used(gt.nodes.size(), false);
  for (std::size_t i = 0; i < det.nodes.size(); ++i) {
    double best = 0.15;
    for (std::size_t j = 0; j < gt.nodes.size(); ++j) {
      if (used[j] || gt.nodes[j].kind != det.nodes[i].kind) continue;
      // Walls and edges: compare the frames' normal lines, not the (length-dependent) centres.
      const Eigen::Vector3d a = det.nodes[i].X_WN.translation(), b = gt.nodes[j].X_WN.translation();
      double d = (a - b).norm();
      if (det.nodes[i].kind == ece::EcKind::kWall || det.nodes[i].kind == ece::EcKind::kEdge) {
        const Eigen::Vector3d n = gt.nodes[j].X_WN.linear().col(2);
        if (angleDeg(n, det.nodes[i].X_WN.linear().col(2)) > 10) continue;
        d = std::abs(n.dot(a - b));
      }
      if (d < best) {
        best = d;
        m[i] = int(j);
      }
    }
    if (m[i] >= 0) used[std::size_t(m[i])] = true;
  }
  return m;
}

Eval evaluate(std::uint64_t seed, const Detector& det) {
  const ece::render::Scene scene = ece::render::randomScene(seed);
  const ece::render::GroundTruth gt = ece::render::groundTruth(scene);
  const ece::PointCloud cloud = ece::render::renderCloud(scene);
  DetectOptions opt;  // the order names the object type (Table 6.1) for the cardinality estimate
  if (!gt.piles.empty()) opt.object_type = ece::objectSpec(gt.piles.front().type).name;
  const Detection r = det.detect(cloud, scene.camera.X_WC, opt);
  Eval e;
  if (!r.graph) {
    failIf(e, true, std::string("no graph: ") + r.reason);
    return e;
  }
  failIf(e, !r.ok(), r.reason);
  const SceneGeometry& g = r.geometry;
  e.normal_err = angleDeg(g.support.normal(), gt.support.normal());
  failIf(e, e.normal_err > 1.0, "support normal error " + std::to_string(e.normal_err));
  failIf(e, std::abs(g.support.height() - gt.support.height()) > 0.005,
         "support height " + std::to_string(g.support.height()));
  // Walls.
  failIf(e, g.walls.size() != gt.walls.size(),
         "walls " + std::to_string(g.walls.size()) + " vs " + std::to_string(gt.walls.size()));
  for (const auto& w : gt.walls) {
    double best = 1e9;
    for (const auto& d : g.walls)
      if (angleDeg(d.inward_normal, w.inward_normal) < 5) best = std::min(best, std::abs(d.offset - w.offset));
    e.wall_err = std::max(e.wall_err, best);
  }
  failIf(e, !gt.walls.empty() && e.wall_err > 0.005, "wall offset error " + std::to_string(e.wall_err));
  // Corners.
  failIf(e, g.corners.size() != gt.corners.size(),
         "corners " + std::to_string(g.corners.size()) + " vs " + std::to_string(gt.corners.size()));
  for (const auto& k : gt.corners) {
    double best = 1e9;
    for (const auto& d : g.corners)
      if ((d.position - k.position).head<2>().norm() < 0.05) best = std::min(best, std::abs(d.angle_deg - k.angle_deg));
    e.corner_err = std::max(e.corner_err, best);
  }
  failIf(e, !gt.corners.empty() && e.corner_err > 2.0, "corner angle error " + std::to_string(e.corner_err));
  failIf(e, g.edges.size() != gt.edges.size(),
         "edges " + std::to_string(g.edges.size()) + " vs " + std::to_string(gt.edges.size()));
  // Piles / objects.
  const SceneGeometry truth = test::truthGeometry(gt);
  failIf(e, g.clusters.size() != truth.clusters.size(),
         "clusters " + std::to_string(g.clusters.size()) + " vs " + std::to_string(truth.clusters.size()));
  for (const auto& t : truth.clusters) {
    double best = 1e9;
    for (const auto& d : g.clusters)
      best = std::min(best, (d.box.X_WB.translation() - t.box.X_WB.translation()).norm());
    e.pile_err = std::max(e.pile_err, best);
  }
  failIf(e, e.pile_err > 0.01, "pile centre error " + std::to_string(e.pile_err));
  // Kinds and edges of the graph.
  const ece::EceGraph expected = buildGraph(truth, det.config().graph);
  const ece::EceGraph& got = *r.graph;
  if (std::getenv("ECE_ACCURACY_VERBOSE")) {
    auto dump = [](const char* what, const ece::EceGraph& gr) {
      for (const auto& nd : gr.nodes) {
        const Eigen::Vector3d c = nd.hand_region.X_WB.translation(), h = nd.hand_region.half_extents_m;
        std::cout << "  " << what << " " << nd.id << " centre " << c.transpose() << " half " << h.transpose()
                  << " card " << nd.pile_cardinality << "\n";
      }
    };
    std::cout << "scene " << seed << "\n";
    for (const auto& c : g.clusters)
      std::cout << "  cluster points " << c.points << " volume " << c.volume_m3 << " type " << c.object_type << "\n";
    dump("det", got);
    dump("gt ", expected);
  }
  std::multiset<int> kinds_got, kinds_exp;
  for (const auto& n : got.nodes) kinds_got.insert(int(n.kind));
  for (const auto& n : expected.nodes) kinds_exp.insert(int(n.kind));
  failIf(e, kinds_got != kinds_exp, "node kinds differ");
  if (kinds_got == kinds_exp) {
    const std::vector<int> m = matchNodes(got, expected);
    bool all = true;
    for (int j : m) all = all && j >= 0;
    std::string unmatched;
    for (std::size_t i = 0; i < m.size(); ++i)
      if (m[i] < 0) unmatched += " " + got.nodes[i].id;
    failIf(e, !all, "nodes do not match the truth:" + unmatched);
    if (all) {
      // Eq. 6.2 is a threshold on box distances: a pair whose true separation lies within
      // 1.5 cm of it is decided by perception noise either way, so only pairs that keep their
      // answer with the hand 3 cm narrower (robust edges) or wider (robust non-edges) count.
      GraphParams lo = det.config().graph, hi = det.config().graph;
      lo.hand.hand_width_m -= 0.03;
      hi.hand.hand_width_m += 0.03;
      const ece::EceGraph must = buildGraph(truth, lo), may = buildGraph(truth, hi);
      std::set<std::pair<int, int>> eg, must_e, may_e;
      for (const auto& x : got.edges) eg.insert({m[x.from], m[x.to]});
      for (const auto& x : must.edges) must_e.insert({int(x.from), int(x.to)});
      for (const auto& x : may.edges) may_e.insert({int(x.from), int(x.to)});
      std::ostringstream os;
      for (const auto& p : must_e)
        if (!eg.count(p))
          os << " missing " << expected.nodes[std::size_t(p.first)].id << "->"
             << expected.nodes[std::size_t(p.second)].id;
      for (const auto& p : eg)
        if (!may_e.count(p))
          os << " extra " << expected.nodes[std::size_t(p.first)].id << "->"
             << expected.nodes[std::size_t(p.second)].id;
      failIf(e, !os.str().empty(), "graph edges differ:" + os.str());
    }
  }
  return e;
}

TEST(Accuracy, HundredRandomScenes) {
  // ECE_ACCURACY_CONFIG: a perception YAML to evaluate instead of the defaults.
  const char* cfg_file = std::getenv("ECE_ACCURACY_CONFIG");
  const Detector det(cfg_file ? loadDetectorConfig(cfg_file) : DetectorConfig{});
  int passed = 0;
  const int n = std::getenv("ECE_ACCURACY_SCENES") ? std::atoi(std::getenv("ECE_ACCURACY_SCENES")) : 100;
  double max_normal = 0, max_wall = 0, max_corner = 0, max_pile = 0;
  const int first = std::getenv("ECE_ACCURACY_FIRST") ? std::atoi(std::getenv("ECE_ACCURACY_FIRST")) : 1;
  for (int s = first; s < first + n; ++s) {
    const Eval e = evaluate(std::uint64_t(s), det);
    if (e.pass) {
      ++passed;
      max_normal = std::max(max_normal, e.normal_err);
      max_wall = std::max(max_wall, e.wall_err);
      max_corner = std::max(max_corner, e.corner_err);
      max_pile = std::max(max_pile, e.pile_err);
    } else {
      std::cout << "scene " << s << ": " << e.why << "\n";
    }
  }
  std::cout << passed << " / " << n << " scenes pass; worst among them: normal " << max_normal << " deg, wall offset "
            << max_wall * 1000 << " mm, corner " << max_corner << " deg, pile centre " << max_pile * 1000 << " mm\n";
  EXPECT_GE(passed, (95 * n + 99) / 100);
}

}  // namespace
}  // namespace ece::perception
