#pragma once
// Hand-built ECE graphs whose right answer is known (edges set explicitly, not by
// buildEdges, so each test controls connectivity exactly).

#include "common/ece_graph/ece_graph.hpp"
#include "services/grasp_planner/config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ece::grasp::test {

inline std::string configDir() { return std::string(ECE_SOURCE_DIR) + "/services/grasp_planner/config"; }

inline PlannerConfig defaultConfig() {
  Result<PlannerConfig> c = loadPlannerConfig(configDir() + "/grasp_model.yaml", configDir() + "/hardware.yaml");
  EXPECT_TRUE(c) << c.error();
  return c ? *c : PlannerConfig{};
}

inline std::vector<int> allYaws() {
  std::vector<int> v;
  for (int a = 0; a < 360; a += 15) v.push_back(a);
  return v;
}

inline EceNode makeNode(const std::string& id, EcKind kind, const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  EceNode n;
  n.id = id;
  n.kind = kind;
  n.X_WN.translation() = p;
  n.hand_region.X_WB.translation() = p;
  n.hand_region.half_extents_m = half;
  n.orientations_deg = allYaws();
  return n;
}

// A wall at x = x_wall whose normal points to -x (into the free space where the pile is).
inline EceNode makeWall(const std::string& id, double x_wall) {
  EceNode w = makeNode(id, EcKind::kWall, {x_wall, 0, 0}, {0.025, 0.3, 0.05});
  w.hand_region.X_WB.translation() = Eigen::Vector3d(x_wall - 0.025, 0, 0.05);
  w.X_WN.linear() << 0, 0, -1,  //
      -1, 0, 0,                 //
      0, 1, 0;                  // z = -x (normal), y = up, x = y cross z
  w.extent_m = 0.6;
  return w;
}

inline EceNode makePile(const std::string& id, int n, const Eigen::Vector3d& p,
                        const std::string& type = "tennis_ball_60g") {
  EceNode pile = makeNode(id, EcKind::kPile, p, {0.08, 0.08, 0.03});
  pile.pile_cardinality = n;
  pile.object_type = type;
  if (n == 1) pile.kind = EcKind::kObject;
  return pile;
}

inline void connect(EceGraph& g, const std::string& a, const std::string& b) {
  const auto i = g.find(a);
  const auto j = g.find(b);
  ASSERT_TRUE(i && j) << a << " " << b;
  g.edges.push_back({static_cast<std::uint32_t>(*i), static_cast<std::uint32_t>(*j)});
  g.edges.push_back({static_cast<std::uint32_t>(*j), static_cast<std::uint32_t>(*i)});
}

// Table S (1 x 1 m at z = 0), pile P of n objects at the origin.
//   wall == None:   no wall at all
//   wall == Beside: wall W at x = 0.1, connected to S and P (the pile touches it)
//   wall == Reachable: wall W at x = 0.45, connected to S only (ConnectPile can reach it)
enum class WallSetup { kNone, kBeside, kReachable };
inline EceGraph tableScene(int n, WallSetup wall, const std::string& type = "tennis_ball_60g") {
  EceGraph g;
  g.nodes.push_back(makeNode("S", EcKind::kSurface, {0, 0, 0}, {0.5, 0.5, 0.02}));
  g.nodes.back().extent_m = 1.0;
  g.nodes.push_back(makePile("P", n, {0, 0, 0.03}, type));
  connect(g, "S", "P");
  if (wall != WallSetup::kNone) {
    g.nodes.push_back(makeWall("W", wall == WallSetup::kBeside ? 0.1 : 0.45));
    connect(g, "S", "W");
    if (wall == WallSetup::kBeside) connect(g, "P", "W");
  }
  return g;
}

}  // namespace ece::grasp::test
