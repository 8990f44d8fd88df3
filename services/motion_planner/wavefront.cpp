#include "services/motion_planner/wavefront.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace ece::motion_planner {
namespace {

// Box extents of an obstacle's collision volume in its own frame, and that frame.
void obstacleBox(const robot::Obstacle& o, Eigen::Isometry3d* X_WB, Eigen::Vector3d* half) {
  if (o.kind == robot::Obstacle::Kind::kBox) {
    *X_WB = o.X_WO;
    *half = 0.5 * o.size;
  } else {
    *X_WB = o.X_WO * Eigen::Translation3d(0, 0, -0.5 * robot::kPlaneThickness);
    *half = Eigen::Vector3d(0.5 * o.size[0], 0.5 * o.size[1], 0.5 * robot::kPlaneThickness);
  }
}

}  // namespace

double obstacleClearance(const robot::Environment& env, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : env.obstacles) {
    Eigen::Isometry3d X;
    Eigen::Vector3d h;
    obstacleBox(o, &X, &h);
    const Eigen::Vector3d p_B = X.inverse() * p;
    const Eigen::Vector3d outside = (p_B.cwiseAbs() - h).cwiseMax(0.0);
    best = std::min(best, outside.norm());
  }
  return best;
}

Eigen::Vector3d closestPointOnSurface(const robot::Environment& env, int surface_id, const Eigen::Vector3d& p) {
  const auto& o = env.obstacles.at(static_cast<size_t>(surface_id / 6));
  Eigen::Isometry3d X;
  Eigen::Vector3d h;
  obstacleBox(o, &X, &h);
  const int face = o.kind == robot::Obstacle::Kind::kPlane ? 4 : surface_id % 6;
  const int axis = face / 2;
  Eigen::Vector3d p_B = (X.inverse() * p).cwiseMax(-h).cwiseMin(h);
  p_B[axis] = (face % 2 == 0) ? h[axis] : -h[axis];
  return X * p_B;
}

int SphereSequence::containing(const Eigen::Vector3d& p, int after) const {
  for (int i = static_cast<int>(spheres.size()) - 1; i > after; --i)
    if (spheres[static_cast<size_t>(i)].contains(p)) return i;
  return -1;
}

SphereSequence computeWavefront(const robot::Environment& env, const Eigen::Vector3d& p_start,
                                const Eigen::Vector3d& p_goal, const WavefrontParams& params, belief::Rng& rng) {
  const Eigen::Vector3d lo = params.workspace_min, hi = params.workspace_max;
  Eigen::Vector3d active;
  for (int i = 0; i < 3; ++i) active[i] = hi[i] > lo[i] ? 1.0 : 0.0;
  // Centres stay inside the workspace box, radii are the obstacle clearance only: the box
  // bounds the tool frame, while the robot's geometry around it reaches the surfaces (the
  // gripper's fingertips are below its tool frame), so surfaces must stay reachable as ECs.
  auto radiusAt = [&](const Eigen::Vector3d& c) { return obstacleClearance(env, c) - params.robot_radius; };
  struct Node {
    WorkspaceSphere s;
    int parent;
    int hops = 0;  // spheres between the start sphere and this one
  };
  std::vector<Node> tree;
  const double r0 = std::max(params.min_radius, radiusAt(p_start));
  tree.push_back({{p_start, r0, {}}, -1, 0});
  // Decision: best-first on hops + remaining / radius, an A* estimate of the number of
  // spheres to the goal (a sphere's children lie on its surface, so one hop advances about
  // its radius). Ordering by the remaining distance alone (greedy) follows the straight line
  // into dead ends and keeps the detour: on uman-windows the sequence went behind the wall
  // toward window B's closed back and returned through window A's corner (32 spheres, 4.5 cm
  // ones at the corner). A* on path length hugs the openings' edges instead. Counting hops
  // prefers large spheres, i.e. the middle of openings, where a belief's spread fits.
  auto remaining = [&](int i) {
    return std::max(0.0, (tree[static_cast<size_t>(i)].s.center - p_goal).norm() -
                             tree[static_cast<size_t>(i)].s.radius - params.robot_radius);
  };
  auto key = [&](int i) {
    return tree[static_cast<size_t>(i)].hops + remaining(i) / tree[static_cast<size_t>(i)].s.radius;
  };
  auto cmp = [&](int a, int b) { return key(a) > key(b); };
  std::priority_queue<int, std::vector<int>, decltype(cmp)> open(cmp);
  open.push(0);
  int goal_sphere = -1;
  int closest = 0;
  while (!open.empty() && static_cast<int>(tree.size()) < params.max_spheres) {
    const int cur = open.top();
    open.pop();
    const WorkspaceSphere s = tree[static_cast<size_t>(cur)].s;
    if (remaining(cur) < remaining(closest)) closest = cur;
    // The goal is usually in contact (clearance ~0 < robot_radius): it is reached when it
    // lies within the sphere grown by the robot radius.
    if ((s.center - p_goal).norm() <= s.radius + params.robot_radius) {
      goal_sphere = cur;
      break;
    }
    for (int k = 0; k < params.samples; ++k) {
      Eigen::Vector3d dir;
      for (int i = 0; i < 3; ++i) dir[i] = active[i] * belief::standardNormal(rng);
      if (dir.norm() < 1e-9) continue;
      const Eigen::Vector3d c = s.center + s.radius * dir.normalized();
      bool inside_box = true;
      for (int i = 0; i < 3; ++i)
        if (active[i] > 0 && (c[i] < lo[i] || c[i] > hi[i])) inside_box = false;
      if (!inside_box) continue;
      bool covered = false;
      for (size_t j = 0; j < tree.size() && !covered; ++j)
        if (static_cast<int>(j) != cur && (tree[j].s.center - c).norm() < tree[j].s.radius) covered = true;
      if (covered) continue;
      const double r = radiusAt(c);
      if (r < params.min_radius) continue;
      tree.push_back({{c, r, {}}, cur, tree[static_cast<size_t>(cur)].hops + 1});
      open.push(static_cast<int>(tree.size()) - 1);
    }
  }
  SphereSequence seq;
  seq.tree_size = static_cast<int>(tree.size());
  seq.reaches_goal = goal_sphere >= 0;
  for (int n = seq.reaches_goal ? goal_sphere : closest; n >= 0; n = tree[static_cast<size_t>(n)].parent)
    seq.spheres.insert(seq.spheres.begin(), tree[static_cast<size_t>(n)].s);
  // Neighbouring surfaces: faces closer than r + epsilon_ec whose outward side faces the centre.
  for (auto& s : seq.spheres) {
    for (int o = 0; o < static_cast<int>(env.obstacles.size()); ++o) {
      const bool plane = env.obstacles[static_cast<size_t>(o)].kind == robot::Obstacle::Kind::kPlane;
      for (int f = 0; f < 6; ++f) {
        if (plane && f != 4) continue;
        const int id = o * 6 + f;
        const Eigen::Vector3d n = env.surfaceNormal(id);
        if (n.dot(active.cwiseProduct(n)) < 0.5) continue;  // face normal outside the explored plane
        const Eigen::Vector3d c = closestPointOnSurface(env, id, s.center);
        if (n.dot(s.center - c) <= 0) continue;
        if ((s.center - c).norm() <= s.radius + params.robot_radius + params.epsilon_ec) s.ecs.push_back({id, n, c});
      }
    }
  }
  return seq;
}

SphereSequence computeSpheres(const PlanningProblem& problem, belief::Rng& rng) {
  const int tool = problem.model->linkIndex(problem.tool_link);
  WavefrontParams wp;
  wp.workspace_min = problem.workspace_min;
  wp.workspace_max = problem.workspace_max;
  wp.min_radius = problem.params.min_sphere_radius;
  wp.robot_radius = problem.params.robot_radius;
  wp.epsilon_ec = problem.params.epsilon_ec;
  wp.samples = problem.params.sphere_samples;
  const Eigen::Vector3d p0 = problem.model->linkPose(problem.q_start, tool).translation();
  const Eigen::Vector3d pg = problem.model->linkPose(problem.q_goal, tool).translation();
  return computeWavefront(problem.environment, p0, pg, wp, rng);
}

Eigen::VectorXd sampleInSpheres(const SphereSequence& spheres, const std::function<Eigen::VectorXd()>& uniform,
                                const std::function<Eigen::Vector3d(const Eigen::VectorXd&)>& tool) {
  Eigen::VectorXd best = uniform();
  double best_gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd q = i == 0 ? best : uniform();
    const Eigen::Vector3d p = tool(q);
    double gap = std::numeric_limits<double>::infinity();
    for (const auto& s : spheres.spheres) gap = std::min(gap, (p - s.center).norm() - s.radius);
    if (gap <= 0) return q;
    if (gap < best_gap) {
      best_gap = gap;
      best = q;
    }
  }
  return best;
}

}  // namespace ece::motion_planner
