// Symbolic ECE grasp search (Sec. 6.2.2) and strategy selection (Sec. 7.2.3).
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

namespace ece::grasp {

namespace {

constexpr int kFree = -1;  // the hand in free space, before the approach

bool isTarget(const EceNode& n) { return n.kind == EcKind::kPile || n.kind == EcKind::kObject; }
bool isSupport(const EceNode& n) { return n.kind == EcKind::kWall || n.kind == EcKind::kCorner; }

// A wall is a 180 deg corner (Sec. 6.2.2).
double cornerAngle(const EceNode& n) { return n.kind == EcKind::kWall ? 180.0 : n.corner_angle_deg; }

std::string fmtProbability(double p) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << p;
  return os.str();
}

// Lexicographic order of Sec. 6.2.2: probability first, then fewest steps; the rest only
// makes ties deterministic.
bool better(const GraspStrategy& a, const GraspStrategy& b) {
  if (a.probability != b.probability) return a.probability > b.probability;
  if (a.stepCount() != b.stepCount()) return a.stepCount() < b.stepCount();
  return std::tie(a.kind, a.target_node, a.ec_node) < std::tie(b.kind, b.target_node, b.ec_node);
}

}  // namespace

const char* toString(SelectionMode mode) {
  switch (mode) {
    case SelectionMode::kBest: return "best";
    case SelectionMode::kRandom: return "random";
    case SelectionMode::kSample: return "sample";
  }
  return "unknown";
}

std::optional<SelectionMode> selectionModeFromString(const std::string& name) {
  for (SelectionMode m : {SelectionMode::kBest, SelectionMode::kRandom, SelectionMode::kSample}) {
    if (name == toString(m)) return m;
  }
  return std::nullopt;
}

const char* toString(StepAction action) {
  switch (action) {
    case StepAction::kMoveHand: return "MoveHand";
    case StepAction::kConnectPile: return "ConnectPile";
    case StepAction::kGraspObject: return "GraspObject";
  }
  return "unknown";
}

const char* toString(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::kPileAlone: return "pile";
    case StrategyKind::kWall: return "wall";
    case StrategyKind::kCorner: return "corner";
    case StrategyKind::kSurface: return "surface";
    case StrategyKind::kEdge: return "edge";
  }
  return "unknown";
}

bool GraspStrategy::usesConnectPile() const {
  return std::any_of(steps.begin(), steps.end(),
                     [](const StrategyStep& s) { return s.action == StepAction::kConnectPile; });
}

std::string GraspStrategy::describe() const {
  std::string out;
  for (const StrategyStep& s : steps) {
    if (!out.empty()) out += ' ';
    out += toString(s.action);
    out += '(';
    if (s.action != StepAction::kConnectPile || !s.from_node.empty()) {
      out += s.from_node.empty() ? "free" : s.from_node;
      out += ',';
    }
    out += s.to_node + ')';
  }
  return out;
}

Status validateRequest(const GraspModel& model, const GraspRequest& request) {
  if (!model.objectType(request.object_type)) {
    return Status::fail("object_type \"" + request.object_type + "\" is not in the grasp model");
  }
  if (!model.endEffector(request.end_effector)) {
    return Status::fail("end_effector \"" + request.end_effector + "\" is not in the grasp model");
  }
  if (!std::isfinite(request.min_probability) || request.min_probability < 0.0 || request.min_probability > 1.0) {
    return Status::fail("min_probability must be in [0, 1]");
  }
  if (!std::isfinite(request.alpha_deg) || std::abs(request.alpha_deg) >= 90.0) {
    return Status::fail("alpha_deg must be in (-90, 90)");
  }
  if (!std::isfinite(request.beta_deg) || std::abs(request.beta_deg) >= 90.0) {
    return Status::fail("beta_deg must be in (-90, 90)");
  }
  return Status::ok();
}

GraspPlanner::GraspPlanner(PlannerConfig config) : config_(std::move(config)) {}

Result<std::vector<GraspStrategy>> GraspPlanner::enumerate(const EceGraph& graph, const GraspRequest& request) const {
  const auto fail = [](const std::string& why) { return Result<std::vector<GraspStrategy>>::fail(why); };
  if (graph.nodes.empty()) return fail("empty ECE graph: no nodes");
  if (Status v = validate(graph); !v) return fail("invalid ECE graph: " + v.error());
  if (Status v = validateRequest(config_.model, request); !v) return fail("invalid request: " + v.error());

  const GraspModel& model = config_.model;
  const ObjectType& type = *model.objectType(request.object_type);
  const EndEffector& ee = *model.endEffector(request.end_effector);
  const double factor = model.objectFactor(ee, type);
  const int n = static_cast<int>(graph.nodes.size());

  // Dense adjacency: graphs are tens of nodes and the search asks "connected?" a lot.
  std::vector<char> adj(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  const auto connected = [&](int a, int b) { return adj[static_cast<std::size_t>(a) * n + b] != 0; };
  for (const EceEdge& e : graph.edges) adj[static_cast<std::size_t>(e.from) * n + e.to] = 1;

  std::vector<int> targets;
  std::vector<int> surfaces;
  for (int i = 0; i < n; ++i) {
    const EceNode& node = graph.nodes[static_cast<std::size_t>(i)];
    if (isTarget(node) && node.object_type == request.object_type) targets.push_back(i);
    if (node.kind == EcKind::kSurface) surfaces.push_back(i);
  }
  if (targets.empty()) {
    return fail("no graspable node: the graph has no pile or object of type \"" + request.object_type + "\"");
  }
  if (factor <= 0.0) {
    return fail("no graspable node: end_effector \"" + ee.name + "\" cannot grasp \"" + type.name +
                "\" (object factor 0 or object larger than max_object_size_mm)");
  }
  int start = kFree;
  if (!request.start_node.empty()) {
    const auto s = graph.find(request.start_node);
    if (!s) return fail("start_node \"" + request.start_node + "\" is not a node of the graph");
    start = static_cast<int>(*s);
  } else if (surfaces.empty()) {
    return fail("no support surface to approach from free space (give start_node)");
  }

  // ConnectPile(target -> support) options: the pile is pushed along a support surface
  // both touch, and only where no natural edge exists (the action's precondition).
  struct Push {
    int pile;
    int support;
  };
  std::vector<Push> pushes;
  for (int t : targets) {
    for (int w = 0; w < n; ++w) {
      if (!isSupport(graph.nodes[static_cast<std::size_t>(w)]) || connected(t, w)) continue;
      const bool shared =
          std::any_of(surfaces.begin(), surfaces.end(), [&](int s) { return connected(s, t) && connected(s, w); });
      if (shared) pushes.push_back({t, w});
    }
  }

  // State: (hand node or free, which ConnectPile has been done). At most one ConnectPile:
  // the final GraspObject needs one (pile, support) connection, so a second push can only
  // lengthen a plan without raising its probability.
  const int hand_states = n + 1;
  const int push_states = static_cast<int>(pushes.size()) + 1;
  const auto encode = [&](int hand, int push) { return (hand + 1) + hand_states * (push + 1); };
  struct Parent {
    int state = -2;  // -2 unvisited, -1 root
    StrategyStep step;
  };
  std::vector<Parent> parent(static_cast<std::size_t>(hand_states) * push_states);
  std::vector<int> frontier{encode(start, -1)};
  parent[static_cast<std::size_t>(frontier[0])].state = -1;

  const auto nodeId = [&](int i) { return i == kFree ? std::string() : graph.nodes[static_cast<std::size_t>(i)].id; };
  const auto pathTo = [&](int state) {
    std::vector<StrategyStep> steps;
    for (int s = state; parent[static_cast<std::size_t>(s)].state != -1;
         s = parent[static_cast<std::size_t>(s)].state) {
      steps.push_back(parent[static_cast<std::size_t>(s)].step);
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  };

  std::map<std::tuple<StrategyKind, int, int>, GraspStrategy> found;
  const auto record = [&](int state, StrategyKind kind, int ec, int target, double p) {
    if (p <= 0.0) return;
    const auto key = std::make_tuple(kind, ec, target);
    if (found.count(key)) return;  // breadth-first: the first find has the fewest steps
    GraspStrategy g;
    g.kind = kind;
    g.target_node = nodeId(target);
    g.ec_node = nodeId(ec);
    g.steps = pathTo(state);
    g.steps.push_back({StepAction::kGraspObject, g.target_node, g.ec_node});
    g.probability = std::clamp(p, 0.0, 1.0);
    g.heavy = model.isHeavy(type);
    g.expected_objects = 1.0 + ee.multi_object_rate;
    for (const StrategyStep& s : g.steps) {
      const auto idx = graph.find(s.to_node);
      if (s.action == StepAction::kMoveHand && idx && graph.nodes[*idx].kind == EcKind::kSurface)
        g.surface_node = s.to_node;
    }
    if (g.surface_node.empty()) {  // started on the surface or beyond it: any surface under the target
      for (int s : surfaces) {
        if (connected(s, target) || connected(target, s)) {
          g.surface_node = nodeId(s);
          break;
        }
      }
    }
    found.emplace(key, std::move(g));
  };

  // Uniform-cost search with unit step costs = breadth-first, expanded level by level.
  // Probability accrues only at the final GraspObject, so recording every reachable
  // (ECE, target) grasp at its fewest steps and sorting lexicographically by
  // (probability desc, steps asc) yields exactly the optimum of Sec. 6.2.2.
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int state : frontier) {
      const int hand = state % hand_states - 1;
      const int push = state / hand_states - 1;
      const int pushed_pile = push >= 0 ? pushes[static_cast<std::size_t>(push)].pile : -1;
      const int pushed_support = push >= 0 ? pushes[static_cast<std::size_t>(push)].support : -1;
      const auto linked = [&](int a, int b) {
        return connected(a, b) ||
               (push >= 0 && ((a == pushed_pile && b == pushed_support) || (a == pushed_support && b == pushed_pile)));
      };

      // GraspObject options at this state.
      if (hand != kFree) {
        const EceNode& h = graph.nodes[static_cast<std::size_t>(hand)];
        for (int t : targets) {
          const EceNode& tn = graph.nodes[static_cast<std::size_t>(t)];
          if (t == hand) {  // a granular ECE is connected with itself (Sec. 6.2.2)
            if (tn.pile_cardinality >= 2)
              record(state, StrategyKind::kPileAlone, t, t, model.pileAlone(tn.pile_cardinality) * factor);
            continue;
          }
          if (!linked(t, hand)) continue;
          if (isSupport(h)) {
            const StrategyKind kind = h.kind == EcKind::kWall ? StrategyKind::kWall : StrategyKind::kCorner;
            record(state, kind, hand, t, model.supported(cornerAngle(h), tn.pile_cardinality) * factor);
          } else if (h.kind == EcKind::kSurface && tn.pile_cardinality == 1) {
            record(state, StrategyKind::kSurface, hand, t, model.single_surface * factor);
          } else if (h.kind == EcKind::kEdge && tn.pile_cardinality == 1 && type.shape == ObjectShape::kFlat) {
            record(state, StrategyKind::kEdge, hand, t, model.single_edge * factor);
          }
        }
      }

      const auto visit = [&](int to_state, StrategyStep step) {
        Parent& p = parent[static_cast<std::size_t>(to_state)];
        if (p.state != -2) return;
        p.state = state;
        p.step = std::move(step);
        next.push_back(to_state);
      };
      if (hand == kFree) {
        // Approach: lower the hand onto a support surface (Sec. 6.1.2).
        for (int s : surfaces) visit(encode(s, push), {StepAction::kMoveHand, "", nodeId(s)});
        continue;
      }
      for (int j = 0; j < n; ++j) {
        if (j != hand && linked(hand, j)) visit(encode(j, push), {StepAction::kMoveHand, nodeId(hand), nodeId(j)});
      }
      if (push < 0) {
        for (std::size_t k = 0; k < pushes.size(); ++k) {
          if (pushes[k].pile != hand) continue;
          // The push ends with the hand at the wall or corner, the pile portion in front.
          visit(encode(pushes[k].support, static_cast<int>(k)),
                {StepAction::kConnectPile, nodeId(hand), nodeId(pushes[k].support)});
        }
      }
    }
    frontier = std::move(next);
  }

  std::vector<GraspStrategy> out;
  out.reserve(found.size());
  for (auto& [key, g] : found) out.push_back(std::move(g));
  std::sort(out.begin(), out.end(), better);
  if (out.empty()) {
    std::string ids;
    for (int t : targets) ids += (ids.empty() ? "" : ", ") + nodeId(t);
    return fail("no graspable node: no ECE sequence from " +
                (start == kFree ? std::string("free space") : nodeId(start)) + " reaches a grasp of " + ids +
                " with non-zero probability");
  }
  for (GraspStrategy& g : out) {
    // The hand orientation is part of the strategy (it is what R constrains), so every
    // candidate carries the one its hybrid automaton will use.
    g.hand_yaw_deg = computeGeometry(graph, g, request, config_.hardware).hand_yaw_deg;
  }
  return Result<std::vector<GraspStrategy>>::ok(std::move(out));
}

Status GraspPlanner::geometricCheck(const EceGraph& graph, const GraspStrategy& strategy) const {
  // Sec. 7.2.3: "surface-grasp strategies were filtered out for objects within epsilon
  // distance from a wall of the bin". We apply the same rule to edge grasps, whose palm-down
  // approach has the same clearance problem; granular strategies push through piles
  // next to walls on purpose and are not filtered.
  if (strategy.kind != StrategyKind::kSurface && strategy.kind != StrategyKind::kEdge) return Status::ok();
  const auto ti = graph.find(strategy.target_node);
  if (!ti) return Status::fail("target " + strategy.target_node + " is not in the graph");
  const EceNode& t = graph.nodes[*ti];
  const Eigen::Vector3d c = t.hand_region.X_WB.translation();
  const double eps = config_.hardware.wall_clearance_m;
  for (const EceNode& w : graph.nodes) {
    if (!isSupport(w) || w.id == strategy.ec_node) continue;
    const Eigen::Vector3d nrm = w.X_WN.linear().col(2);
    const Eigen::Vector3d o = w.X_WN.translation();
    const Eigen::Matrix3d R = t.hand_region.X_WB.linear();
    double support = 0.0;  // half width of the target box along the wall normal
    for (int k = 0; k < 3; ++k) support += std::abs(nrm.dot(R.col(k))) * t.hand_region.half_extents_m[k];
    double gap = 0.0;
    if (w.kind == EcKind::kWall) {
      gap = (c - o).dot(nrm) - support;
      Eigen::Vector3d lateral = (c - o) - nrm * (c - o).dot(nrm);
      lateral.z() = 0.0;
      if (w.extent_m > 0.0 && lateral.norm() > w.extent_m / 2.0 + support) continue;  // beside the wall, not in front
    } else {
      Eigen::Vector3d d = c - o;
      d.z() = 0.0;
      gap = d.norm() - support;
    }
    if (gap < eps) {
      std::ostringstream os;
      os.precision(3);
      os << toString(strategy.kind) << " grasp of " << t.id << " is within " << eps << " m of " << toString(w.kind)
         << ' ' << w.id << " (gap " << gap << " m)";
      return Status::fail(os.str());
    }
  }
  return Status::ok();
}

GraspPlanResult GraspPlanner::plan(const EceGraph& graph, const GraspRequest& request) const {
  GraspPlanResult result;
  Result<std::vector<GraspStrategy>> all = enumerate(graph, request);
  if (!all) {
    result.error = all.error();
    return result;
  }
  std::vector<GraspStrategy> feasible;
  for (GraspStrategy& g : *all) {
    if (request.check_motion) {
      if (Status kept = geometricCheck(graph, g); !kept) {
        result.rejected.push_back(g.describe() + ": " + kept.error());
        continue;
      }
    }
    feasible.push_back(std::move(g));
  }
  std::vector<const GraspStrategy*> eligible;
  for (const GraspStrategy& g : feasible) {
    if (g.probability + 1e-12 >= request.min_probability) eligible.push_back(&g);
  }
  if (eligible.empty()) {
    std::ostringstream os;
    os << "no strategy reaches min_probability " << fmtProbability(request.min_probability);
    if (!feasible.empty()) {
      os << " (best: " << toString(feasible[0].kind) << " grasp of " << feasible[0].target_node << " with "
         << feasible[0].ec_node << ", p = " << fmtProbability(feasible[0].probability) << ")";
    } else {
      os << " (every strategy failed the geometric filter: " << result.rejected.front() << ")";
    }
    result.error = os.str();
    result.candidates = std::move(feasible);
    return result;
  }

  // The motion check is the expensive part: for Best try candidates in order and stop at
  // the first feasible one; Random / Sample need the whole eligible set checked first.
  const auto motionOk = [&](const GraspStrategy& g) {
    if (!request.check_motion || !motion_checker_) return true;
    const std::string why = motion_checker_(graph, g, request);
    if (why.empty()) return true;
    result.rejected.push_back(g.describe() + ": motion infeasible: " + why);
    return false;
  };
  const GraspStrategy* chosen = nullptr;
  if (request.mode == SelectionMode::kBest) {
    for (const GraspStrategy* g : eligible) {
      if (motionOk(*g)) {
        chosen = g;
        break;
      }
    }
  } else {
    std::vector<const GraspStrategy*> ok;
    for (const GraspStrategy* g : eligible) {
      if (motionOk(*g)) ok.push_back(g);
    }
    if (!ok.empty()) {
      std::mt19937_64 rng(request.seed);
      if (request.mode == SelectionMode::kRandom) {
        std::uniform_int_distribution<std::size_t> pick(0, ok.size() - 1);
        chosen = ok[pick(rng)];
      } else {
        std::vector<double> weights;
        for (const GraspStrategy* g : ok) weights.push_back(g->probability);
        std::discrete_distribution<std::size_t> pick(weights.begin(), weights.end());
        chosen = ok[pick(rng)];
      }
    }
  }
  if (!chosen) {
    result.error = "every strategy above min_probability is infeasible: " + result.rejected.back();
    result.candidates = std::move(feasible);
    return result;
  }
  result.strategy = *chosen;
  result.automaton = toHybridAutomaton(graph, result.strategy, request);
  if (Status v = validate(result.automaton); !v) {
    result.error = "internal error: generated hybrid automaton is invalid: " + v.error();
    return result;
  }
  result.success = true;
  result.candidates = std::move(feasible);
  return result;
}

}  // namespace ece::grasp
