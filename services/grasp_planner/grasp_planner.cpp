// Symbolic ECE grasp search (Sec. 6.2.2) and strategy selection (Sec. 7.2.3).
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"

#include "common/core/format.hpp"
#include "common/robot/collision.hpp"
#include "common/robot/inverse_kinematics.hpp"
#include "services/grasp_planner/graph_environment.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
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

std::string fmtMm(double m) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << m * 1000.0 << " mm";
  return os.str();
}

std::string fmtProbability(double p) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << p;
  return os.str();
}

// The hand's slide in the horizontal plane: from touch-down to where the wall, the corner or
// the slide length stops it (computeGeometry()).
struct Slide {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

Slide slideOf(const StrategyGeometry& geo) {
  const double travel = geo.support_m > 0.0 ? geo.support_m : geo.slide_m;
  return {geo.p_touch_W, geo.p_touch_W + geo.slide_dir_W * travel};
}

// A wall or corner as the margin to walls sees it, prepared once per graph.
struct Obstacle {
  bool wall = false;
  Eigen::Vector3d o = Eigen::Vector3d::Zero();    // its point
  Eigen::Vector3d nrm = Eigen::Vector3d::Zero();  // wall: unit horizontal normal (zero: unusable)
  double half_extent = 0.0;                       // wall: half its length; 0 = unbounded
};

Obstacle obstacleOf(const EceNode& w) {
  Obstacle ob;
  ob.wall = w.kind == EcKind::kWall;
  ob.o = w.X_WN.translation();
  Eigen::Vector3d n = w.X_WN.linear().col(2);
  n.z() = 0.0;  // the graph's frame is z up (ece_graph.hpp)
  if (n.norm() > 1e-9) ob.nrm = n.normalized();
  ob.half_extent = w.extent_m > 0.0 ? w.extent_m / 2.0 : 0.0;
  return ob;
}

// Horizontal clearance (m) of a slide from the walls and corners in `nearby` other than the
// ECE used (`ec`); +inf when none counts. A wall counts only where the slide passes in
// front of it (as in geometricCheck), and a corner's own two walls (those through its
// point) are used, not obstacles.
double wallMargin(const std::vector<Obstacle>& obstacles, const std::vector<int>& nearby, int ec, const EceGraph& graph,
                  const Slide& s) {
  const bool corner_ec = ec >= 0 && graph.nodes[static_cast<std::size_t>(ec)].kind == EcKind::kCorner;
  const auto flat = [](Eigen::Vector3d v) {
    v.z() = 0.0;
    return v;
  };
  double margin = std::numeric_limits<double>::infinity();
  for (int j : nearby) {
    if (j == ec) continue;
    const Obstacle& w = obstacles[static_cast<std::size_t>(j)];
    if (w.wall) {
      if (w.nrm.isZero()) continue;
      if (corner_ec && std::abs((obstacles[static_cast<std::size_t>(ec)].o - w.o).dot(w.nrm)) < 1e-3) continue;
      for (const Eigen::Vector3d& p : {s.a, s.b}) {  // the distance to a plane is least at an end
        const Eigen::Vector3d d = flat(p - w.o);
        const double ahead = d.dot(w.nrm);
        if (w.half_extent > 0.0 && (d - w.nrm * ahead).norm() > w.half_extent) continue;
        margin = std::min(margin, ahead);
      }
    } else {
      const Eigen::Vector3d ab = flat(s.b - s.a);
      const Eigen::Vector3d ao = flat(w.o - s.a);
      const double t = ab.squaredNorm() > 1e-12 ? std::clamp(ao.dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      margin = std::min(margin, (ao - ab * t).norm());
    }
  }
  return margin;
}

// Lexicographic order of Sec. 6.2.2: probability first, then fewest steps; the rest only
// makes ties deterministic. enumerate() then lets probabilities within the model's
// probability_tolerance rank as equals.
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

RequestProbability::RequestProbability(const GraspModel& model, const GraspRequest& request)
    : model_(model),
      ee_(*model.endEffector(request.end_effector)),
      type_(*model.objectType(request.object_type)),
      alpha_deg_(request.alpha_deg),
      beta_deg_(request.beta_deg) {}

double RequestProbability::operator()(GraspEc ec, int cardinality, double corner_angle_deg) const {
  return model_.probability(ee_, type_, {ec, cardinality, corner_angle_deg, alpha_deg_, beta_deg_});
}

// The IK starts that worked before. A bin changes little between grasps, so a configuration
// that reached one strategy's first pose and cleared its path is a better start for the next
// check than a random one: without them a thinned pile left every strategy to 15 random
// starts, and ten requests in a row found none that cleared the walls, where the same
// strategy had passed from another start one grasp earlier. Our decision.
struct GraspPlanner::ArmSeeds {
  static constexpr std::size_t kMax = 8;
  std::mutex mutex;
  std::vector<Eigen::VectorXd> q;  // most recent first

  std::vector<Eigen::VectorXd> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return q;
  }
  void add(const Eigen::VectorXd& v) {
    std::lock_guard<std::mutex> lock(mutex);
    q.erase(std::remove_if(q.begin(), q.end(), [&](const Eigen::VectorXd& o) { return (o - v).norm() < 1e-6; }),
            q.end());
    q.insert(q.begin(), v);
    if (q.size() > kMax) q.resize(kMax);
  }
};

GraspPlanner::GraspPlanner(PlannerConfig config)
    : arm_seeds_(std::make_shared<ArmSeeds>()), config_(std::move(config)) {}

Status GraspPlanner::checkGraph(const EceGraph& graph) const {
  if (Status v = validate(graph); !v) return v;
  if (graph.frame_id != rules_.world_frame) {
    return Status::fail("frame_id is \"" + graph.frame_id + "\", but the grasp planner plans in \"" +
                        rules_.world_frame + "\" (transform the graph before publishing it)");
  }
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const EceNode& n = graph.nodes[i];
    const std::string field = "nodes[" + std::to_string(i) + "]";
    // Eq. 6.2 needs R_i ∩ R_j, and the hand's yaw is chosen from R: an ECE without one
    // admissible orientation cannot be exploited.
    if (n.orientations_deg.empty()) {
      return Status::fail(field + ".orientations_deg is empty (node \"" + n.id + "\" admits no hand orientation)");
    }
    if (n.pile_cardinality > rules_.max_pile_cardinality) {
      return Status::fail(field + ".pile_cardinality = " + std::to_string(n.pile_cardinality) +
                          " is more than max_pile_cardinality = " + std::to_string(rules_.max_pile_cardinality) +
                          " (node \"" + n.id + "\")");
    }
  }
  return Status::ok();
}

namespace {

// The search's clock and counters: SearchLimits and request.cancel, polled every few
// hundred steps so the check costs nothing next to the work.
class Budget {
 public:
  Budget(const SearchLimits& limits, const std::function<bool()>& cancel)
      : limits_(limits), cancel_(cancel), start_(std::chrono::steady_clock::now()) {}

  // One search state expanded; false once the budget is gone (why() says which).
  bool expand() {
    ++expansions_;
    if (expansions_ > limits_.max_expansions) return stop(false);
    return (expansions_ & 255) != 0 || poll();
  }
  // Between other units of work (records, post-processing).
  bool tick() { return (++ticks_ & 255) != 0 || poll(); }
  bool poll() {
    if (stopped_) return false;
    if (cancel_ && cancel_()) return stop(true);
    if (elapsedS() > limits_.time_limit_s) return stop(false);
    return true;
  }
  std::string why() const {
    const std::string counts = std::to_string(expansions_) + " expansions / " + formatNumber(elapsedS()) + " s";
    if (cancelled_) return "cancelled after " + counts + " (the grasp planner is shutting down)";
    return "search budget exhausted after " + counts + " (search_time_limit_s = " + formatNumber(limits_.time_limit_s) +
           ", max_search_expansions = " + std::to_string(limits_.max_expansions) + ")";
  }

 private:
  bool stop(bool cancelled) {
    stopped_ = true;
    cancelled_ = cancelled_ || cancelled;
    return false;
  }
  double elapsedS() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  const SearchLimits& limits_;
  const std::function<bool()>& cancel_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t expansions_ = 0;
  std::uint64_t ticks_ = 0;
  bool stopped_ = false;
  bool cancelled_ = false;
};

}  // namespace

Result<std::vector<GraspStrategy>> GraspPlanner::enumerate(const EceGraph& graph, const GraspRequest& request) const {
  const auto fail = [](const std::string& why) { return Result<std::vector<GraspStrategy>>::fail(why); };
  if (graph.nodes.empty()) return fail("empty ECE graph: no nodes");
  if (Status v = checkGraph(graph); !v) return fail("invalid ECE graph: " + v.error());
  if (Status v = validateRequest(config_.model, request); !v) return fail("invalid request: " + v.error());
  Budget budget(limits_, request.cancel);

  const GraspModel& model = config_.model;
  const ObjectType& type = *model.objectType(request.object_type);
  const EndEffector& ee = *model.endEffector(request.end_effector);
  const RequestProbability probability(model, request);
  const int n = static_cast<int>(graph.nodes.size());
  const auto node = [&](int i) -> const EceNode& { return graph.nodes[static_cast<std::size_t>(i)]; };

  // Dense adjacency for "connected?", adjacency lists for "which neighbours?": a state's
  // expansion costs its degree, not n (a 1000-node graph with 99 000 edges is legal input).
  std::vector<char> adj(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  const auto connected = [&](int a, int b) { return adj[static_cast<std::size_t>(a) * n + b] != 0; };
  std::vector<std::vector<int>> out_edges(static_cast<std::size_t>(n));
  for (const EceEdge& e : graph.edges) {
    adj[static_cast<std::size_t>(e.from) * n + e.to] = 1;
    out_edges[e.from].push_back(static_cast<int>(e.to));
  }
  for (std::vector<int>& v : out_edges) std::sort(v.begin(), v.end());  // the order of the n-loop it replaces

  std::vector<int> targets;
  std::vector<char> is_target(static_cast<std::size_t>(n), 0);
  std::vector<int> surfaces;
  for (int i = 0; i < n; ++i) {
    if (isTarget(node(i)) && node(i).object_type == request.object_type) {
      targets.push_back(i);
      is_target[static_cast<std::size_t>(i)] = 1;
    }
    if (node(i).kind == EcKind::kSurface) surfaces.push_back(i);
  }
  if (targets.empty()) {
    return fail("no graspable node: the graph has no pile or object of type \"" + request.object_type + "\"");
  }
  if (!model.canGrasp(ee, type)) {
    return fail("no graspable node: end_effector \"" + ee.name + "\" cannot grasp \"" + type.name +
                "\" (object factor 0 or object too large for its size_ratio)");
  }
  int start = kFree;
  if (!request.start_node.empty()) {
    const auto s = graph.find(request.start_node);
    if (!s) return fail("start_node \"" + request.start_node + "\" is not a node of the graph");
    start = static_cast<int>(*s);
  } else if (surfaces.empty()) {
    return fail("no support surface to approach from free space (give start_node)");
  }

  // ConnectPile(target -> support) options, per pile: the pile is pushed along a support
  // surface both touch, and only where no natural edge exists (the action's precondition).
  std::vector<std::vector<int>> pushes(static_cast<std::size_t>(n));
  for (int t : targets) {
    for (int w = 0; w < n; ++w) {
      if (!isSupport(node(w)) || connected(t, w)) continue;
      const bool shared =
          std::any_of(surfaces.begin(), surfaces.end(), [&](int s) { return connected(s, t) && connected(s, w); });
      if (shared) pushes[static_cast<std::size_t>(t)].push_back(w);
      if (!budget.tick()) return fail(budget.why());
    }
  }

  // State: (hand node or free, whether the one ConnectPile has been done). At most one
  // ConnectPile: the final GraspObject needs one (pile, support) connection, so a second
  // push can only lengthen a plan without raising its probability. Which push was done
  // matters only for the grasp it enables, GraspObject(pile, support) right after it,
  // which is recorded when the push is generated; past that, a pushed link only offers
  // the hand a way back to the pile it came from. So the pushed states collapse to one per
  // hand node: 2 (n + 1) states instead of (n + 1) (pushes + 1), which made a dense
  // 1000-node graph take 30 s and 674 MB.
  const int hand_states = n + 1;
  const auto encode = [&](int hand, bool pushed) { return (hand + 1) + (pushed ? hand_states : 0); };
  struct Parent {
    int state = -2;  // -2 unvisited, -1 root
    StepAction action = StepAction::kMoveHand;
    int from = kFree;
    int to = kFree;
  };
  std::vector<Parent> parent(static_cast<std::size_t>(2 * hand_states));
  std::vector<int> frontier{encode(start, false)};
  parent[static_cast<std::size_t>(frontier[0])].state = -1;

  const auto nodeId = [&](int i) { return i == kFree ? std::string() : node(i).id; };
  struct Step {
    StepAction action;
    int from;
    int to;
  };
  const auto pathTo = [&](int state) {
    std::vector<Step> steps;
    for (int s = state; parent[static_cast<std::size_t>(s)].state != -1;
         s = parent[static_cast<std::size_t>(s)].state) {
      const Parent& p = parent[static_cast<std::size_t>(s)];
      steps.push_back({p.action, p.from, p.to});
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  };

  std::map<std::tuple<StrategyKind, int, int>, GraspStrategy> found;
  // `extra`: a last step after the path to `state` (the ConnectPile of a push grasp).
  const auto record = [&](int state, StrategyKind kind, int ec, int target, double p,
                          std::optional<Step> extra = std::nullopt) {
    if (p <= 0.0) return;
    const auto key = std::make_tuple(kind, ec, target);
    if (found.count(key)) return;  // breadth-first: the first find has the fewest steps
    std::vector<Step> path = pathTo(state);
    if (extra) path.push_back(*extra);
    GraspStrategy g;
    g.kind = kind;
    g.target_node = nodeId(target);
    g.ec_node = nodeId(ec);
    for (const Step& st : path) {
      g.steps.push_back({st.action, nodeId(st.from), nodeId(st.to)});
      if (st.action == StepAction::kMoveHand && st.to != kFree && node(st.to).kind == EcKind::kSurface)
        g.surface_node = nodeId(st.to);
    }
    g.steps.push_back({StepAction::kGraspObject, g.target_node, g.ec_node});
    g.probability = std::clamp(p, 0.0, 1.0);
    g.heavy = model.isHeavy(type);
    g.expected_objects = 1.0 + ee.multi_object_rate;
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
  const auto supportKind = [&](int w) {
    return node(w).kind == EcKind::kWall ? StrategyKind::kWall : StrategyKind::kCorner;
  };

  // Uniform-cost search with unit step costs = breadth-first, expanded level by level.
  // Probability accrues only at the final GraspObject, so recording every reachable
  // (ECE, target) grasp at its fewest steps and sorting lexicographically by
  // (probability desc, steps asc) yields exactly the optimum of Sec. 6.2.2.
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int state : frontier) {
      if (!budget.expand()) return fail(budget.why());
      const int hand = state % hand_states - 1;
      const bool pushed = state >= hand_states;

      // GraspObject options at this state: the hand's ECE with a target connected to it.
      if (hand != kFree) {
        const EceNode& h = node(hand);
        const int c = is_target[static_cast<std::size_t>(hand)] ? node(hand).pile_cardinality : 0;
        if (c >= 2) record(state, StrategyKind::kPileAlone, hand, hand, probability(GraspEc::kPileAlone, c));
        for (int t : targets) {
          if (t == hand || !connected(t, hand)) continue;
          const EceNode& tn = node(t);
          if (isSupport(h)) {
            record(state, supportKind(hand), hand, t,
                   probability(GraspEc::kSupported, tn.pile_cardinality, cornerAngle(h)));
          } else if (h.kind == EcKind::kSurface && tn.pile_cardinality == 1) {
            record(state, StrategyKind::kSurface, hand, t, probability(GraspEc::kSurface, 1));
          } else if (h.kind == EcKind::kEdge && tn.pile_cardinality == 1 && type.shape == ObjectShape::kFlat) {
            record(state, StrategyKind::kEdge, hand, t, probability(GraspEc::kEdge, 1));
          }
        }
      }

      const auto visit = [&](int to_state, StepAction action, int from, int to) {
        Parent& p = parent[static_cast<std::size_t>(to_state)];
        if (p.state != -2) return;
        p = {state, action, from, to};
        next.push_back(to_state);
      };
      if (hand == kFree) {
        // Approach: lower the hand onto a support surface (Sec. 6.1.2).
        for (int s : surfaces) visit(encode(s, pushed), StepAction::kMoveHand, kFree, s);
        continue;
      }
      for (int j : out_edges[static_cast<std::size_t>(hand)]) {
        visit(encode(j, pushed), StepAction::kMoveHand, hand, j);
      }
      if (!pushed) {
        for (int w : pushes[static_cast<std::size_t>(hand)]) {
          // The push ends with the hand at the wall or corner, the pile portion in front:
          // the grasp it enables, then the hand's further moves.
          const Step push{StepAction::kConnectPile, hand, w};
          record(state, supportKind(w), w, hand,
                 probability(GraspEc::kSupported, node(hand).pile_cardinality, cornerAngle(node(w))), push);
          visit(encode(w, true), push.action, push.from, push.to);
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
  const GeometryIndex index(graph);
  std::vector<Slide> slides;  // per candidate of `out`, for the margin to walls below
  slides.reserve(out.size());
  for (GraspStrategy& g : out) {
    // The hand orientation is part of the strategy (it is what R constrains), so every
    // candidate carries the one its hybrid automaton will use.
    const StrategyGeometry geo = computeGeometry(graph, g, request, config_.hardware, &index);
    g.hand_yaw_deg = geo.hand_yaw_deg;
    slides.push_back(slideOf(geo));
    if (!budget.tick()) return fail(budget.why());
  }
  // Probabilities closer than the model resolves do not decide (probability_tolerance):
  // each group holds the candidates within the tolerance of its best one, and is ordered by
  // fewer steps, then by larger margin to walls, then as better() had it. Anchoring a group
  // at its best keeps the order well defined (a chain of small differences cannot grow into
  // a large one), and tolerance 0 leaves better()'s order as it is.
  const double tolerance = model.probability_tolerance;
  const auto indexOf = [&](const std::string& id) {
    const auto it = index.by_id.find(id);
    return it == index.by_id.end() ? -1 : static_cast<int>(it->second);
  };
  // The walls and corners that can crowd a candidate's slide: those adjacent to its target
  // or its ECE (their hand regions overlap within a hand width, Eq. 6.2). Farther ones are
  // skipped, which keeps the cost at the nodes' degree on a dense graph.
  std::vector<Obstacle> obstacles(graph.nodes.size());
  std::vector<char> support(graph.nodes.size(), 0);
  for (int i = 0; i < n; ++i) {
    if (!isSupport(node(i))) continue;
    obstacles[static_cast<std::size_t>(i)] = obstacleOf(node(i));
    support[static_cast<std::size_t>(i)] = 1;
  }
  std::vector<int> nearby;
  const auto margin = [&](std::size_t i) {
    const int target = indexOf(out[i].target_node);
    const int ec = indexOf(out[i].ec_node);
    nearby.clear();
    for (int v : {target, ec}) {
      if (v < 0) continue;
      for (int j : out_edges[static_cast<std::size_t>(v)]) {
        if (support[static_cast<std::size_t>(j)]) nearby.push_back(j);
      }
    }
    return wallMargin(obstacles, nearby, ec, graph, slides[i]);
  };
  std::vector<std::size_t> order(out.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<double> margins(out.size(), 0.0);
  for (std::size_t begin = 0; begin < out.size();) {
    std::size_t end = begin + 1;
    while (end < out.size() && out[begin].probability - out[end].probability < tolerance) ++end;
    const auto first = order.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto last = order.begin() + static_cast<std::ptrdiff_t>(end);
    std::stable_sort(first, last,
                     [&](std::size_t a, std::size_t b) { return out[a].stepCount() < out[b].stepCount(); });
    // Margins only where steps tie.
    for (auto run = first; run != last;) {
      const int steps = out[*run].stepCount();
      const auto run_end = std::find_if(run, last, [&](std::size_t i) { return out[i].stepCount() != steps; });
      if (run_end - run > 1) {
        for (auto it = run; it != run_end; ++it) {
          margins[*it] = margin(*it);
          if (!budget.tick()) return fail(budget.why());
        }
        std::stable_sort(run, run_end, [&](std::size_t a, std::size_t b) { return margins[a] > margins[b]; });
      }
      run = run_end;
    }
    begin = end;
  }
  std::vector<GraspStrategy> ranked;
  ranked.reserve(out.size());
  for (std::size_t i : order) ranked.push_back(std::move(out[i]));
  out = std::move(ranked);
  return Result<std::vector<GraspStrategy>>::ok(std::move(out));
}

Status GraspPlanner::geometricCheck(const EceGraph& graph, const GraspStrategy& strategy) const {
  // Sec. 7.2.3: "surface-grasp strategies were filtered out for objects within epsilon
  // distance from a wall of the bin". We apply the same rule to edge grasps, whose palm-down
  // approach has the same clearance problem; granular strategies push through piles
  // next to walls on purpose and are not filtered.
  if (palmUp(strategy.kind)) return Status::ok();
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

// The graph's support slabs and walls (as tall as perception saw them) in the arm's base
// frame, and which links the check holds to them: the same for every strategy of a graph.
struct GraspPlanner::ArmScene {
  ArmScene(const EceGraph& graph, const HardwareConfig& hw)
      : arm(hw.arm), env(armEnvironment(graph, hw)), hand(hw.arm.robot->handLinks()) {
    const robot::RobotSetup& setup = *hw.arm.robot;
    for (const robot::Obstacle& o : env.obstacles) {
      const auto node = graph.find(o.name);
      const EcKind kind = node ? graph.nodes[*node].kind : EcKind::kSurface;
      is_wall.push_back(kind == EcKind::kWall);
      is_good.push_back(kind == EcKind::kPile || kind == EcKind::kObject);
    }
    // Its distances serve the clearance tests; its check() is the motion planner's test of the
    // approach's goal (armApproach(): no sensing link, the clearance as contact distance),
    // which adds self-collision and the hand near the support.
    checker.emplace(std::shared_ptr<const robot::RobotModel>(hw.arm.robot, &setup.model), env,
                    std::vector<std::string>{}, std::max(arm.clearance_m, 1e-3));
    // Links that no joint moves (the base) stand where the cell puts them: not the plan's business.
    const auto& links = setup.model.links();
    const auto& joints = setup.model.joints();
    moves.assign(links.size(), false);
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (int j = links[l].parent_joint; j >= 0 && !moves[l];) {
        moves[l] = joints[static_cast<std::size_t>(j)].dof >= 0;
        j = links[static_cast<std::size_t>(joints[static_cast<std::size_t>(j)].parent_link)].parent_joint;
      }
    }
    home = arm.home();
    // Joint moves are checked every joint_step_rad of their largest joint motion: a step of
    // that size turns the TCP, as far from the base as at home, by about path_step_m.
    const double reach = (setup.tcpPose(home).translation() - setup.X_WB.translation()).norm();
    joint_step_rad = arm.path_step_m / std::max(reach, 0.1);
  }

  // What a move is held to (see armCheck()): on the free moves to the first pose every moving
  // link to the walls, supports and goods, the hand only to the walls and goods (it reaches
  // down to the support); on the descent to touch-down the same without the goods (the hand
  // comes down beside them, and the pile gives way: holding it to their boxes dropped most
  // strategies of a full crate); in contact (push, slide, lift) the arm without the hand to
  // the walls and supports.
  enum class Phase { kFree, kDescent, kContact };

  // "" if q keeps the links clear of what the phase holds them to, else the link and the obstacle.
  std::string clash(const Eigen::VectorXd& q, Phase phase) {
    const auto& links = arm.robot->model.links();
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[static_cast<size_t>(l)].collision.empty() || !moves[static_cast<std::size_t>(l)]) continue;
      const bool is_hand = std::binary_search(hand.begin(), hand.end(), l);
      if (is_hand && phase == Phase::kContact) continue;
      for (std::size_t o = 0; o < env.obstacles.size(); ++o) {
        if (is_good[o] && phase != Phase::kFree) continue;
        if (is_hand && !is_wall[o] && !is_good[o]) continue;
        if (std::string c = near(q, l, o, arm.clearance_m); !c.empty()) return c;
      }
    }
    return "";
  }

  // Which link is in or within clearance of which obstacle at q (every link, the hand and
  // the base included: what the checker's check() holds to), to name a failed check.
  std::string culprit(const Eigen::VectorXd& q) {
    const auto& links = arm.robot->model.links();
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[static_cast<size_t>(l)].collision.empty()) continue;
      for (std::size_t o = 0; o < env.obstacles.size(); ++o) {
        if (std::string c = near(q, l, o, checker->contactTolerance()); !c.empty()) return c;
      }
    }
    return "";
  }

  // "<link> hits <obstacle>" or "<link> comes within X mm of <obstacle>" when link l at q is
  // in obstacle o or closer than limit to it, else "".
  std::string near(const Eigen::VectorXd& q, int l, std::size_t o, double limit) {
    bool penetrating = false;
    const double d = checker->linkSurfaceDistance(q, l, static_cast<int>(o) * 6, nullptr, nullptr, &penetrating);
    if (!penetrating && d >= limit) return "";
    return arm.robot->model.links()[static_cast<std::size_t>(l)].name +
           (penetrating ? " hits " : " comes within " + fmtMm(d) + " of ") + env.obstacles[o].name;
  }

  // The straight joint move from a to b, the hand free: "" if clear, else where it is not.
  std::string jointMoveClash(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / joint_step_rad)));
    for (int k = 1; k <= steps; ++k) {
      if (std::string c = clash(a + (b - a) * (static_cast<double>(k) / steps), Phase::kFree); !c.empty()) return c;
    }
    return "";
  }

  const ArmReach& arm;
  robot::Environment env;
  std::vector<bool> is_wall;  // per obstacle
  std::vector<bool> is_good;  // per obstacle: a pile or an object
  std::optional<robot::CollisionChecker> checker;
  std::vector<int> hand;    // RobotSetup::handLinks()
  std::vector<bool> moves;  // per link: a joint moves it
  Eigen::VectorXd home;     // ArmReach::home()
  double joint_step_rad = 0.02;
};

// The arm check. Decisions (ours; the thesis' Soma GUI checked motions with the real arm):
// - The automaton's first hand pose ("above", or "pre-approach") is reached from the arm's
//   home (arm.seed_rad) by a joint move, every later one by straight Cartesian moves that the
//   executor tracks with inverse kinematics, as here: IK from the previous configuration,
//   every arm.path_step_m.
// - IK is local, so the first pose is tried from several starts: the home, the first-pose
//   configurations of the last ArmSeeds::kMax strategies that passed (this planner's memory,
//   see ArmSeeds), then arm.ik_attempts - 1 random configurations (a fixed seed: the same
//   graph after the same history gives the same plan); the first start whose whole path is
//   clear wins, and its configuration joins the memory.
// - Clear (ArmScene::Phase): no link comes within arm.clearance_m of a wall or the support,
//   nor on the way to the first pose of a pile or object, except the hand (the TCP link and
//   below), which must clear the walls (and the goods, on the way to the first pose) down to
//   touch-down, and touches the support, the walls and the pile on purpose after.
// - The joint move from the home is straight, checked every ArmScene::joint_step_rad. When
//   the motion planner plans it instead (joint_move_clash given: check_motion), a start whose
//   Cartesian path is clear but whose straight joint move is not is kept as a fall-back (the
//   first such), with the clash in *joint_move_clash; a start clear all the way still wins.
Result<std::vector<double>> GraspPlanner::armCheck(const EceGraph& graph, const GraspStrategy& strategy,
                                                   const GraspRequest& request) const {
  if (!config_.hardware.arm.robot) return Result<std::vector<double>>::ok({});
  ArmScene scene(graph, config_.hardware);
  return armCheck(scene, graph, strategy, request, nullptr);
}

Result<std::vector<double>> GraspPlanner::armCheck(ArmScene& scene, const EceGraph& graph,
                                                   const GraspStrategy& strategy, const GraspRequest& request,
                                                   std::string* joint_move_clash, int random_starts) const {
  using R = Result<std::vector<double>>;
  const ArmReach& arm = config_.hardware.arm;
  const StrategyParams& sp = config_.hardware.strategy;
  const StrategyGeometry g = computeGeometry(graph, strategy, request, config_.hardware);
  const robot::RobotSetup& setup = *arm.robot;
  const robot::RobotModel& model = setup.model;
  const Eigen::VectorXd& home = scene.home;

  using Phase = ArmScene::Phase;
  struct Waypoint {
    const char* name;
    Eigen::Vector3d p;
    Phase phase;  // of the move to it
  };
  std::vector<Waypoint> path;
  if (sp.approach_above_m > 0.0) path.push_back({"above", g.p_pre_W + g.up_W * sp.approach_above_m, Phase::kFree});
  path.push_back({"pre-approach", g.p_pre_W, Phase::kFree});
  path.push_back({"touch-down", g.p_touch_W, Phase::kDescent});
  // The push and the slide are guarded moves: their targets lie wall_overshoot_m past the
  // wall (0.30 m slides even farther), but the force guard stops the hand where it meets the
  // wall, so the arm is checked only that far (s: distance along the slide from touch-down).
  const auto toWall = [&](double s) { return g.support_m > 0.0 ? std::min(s, g.support_m) : s; };
  const auto along = [&](double s) -> Eigen::Vector3d { return g.p_touch_W + g.slide_dir_W * toWall(s); };
  double s = 0.0;
  if (g.push_m > 0.0) {
    path.push_back({"end of the push", along(g.push_m), Phase::kContact});
    s = toWall(g.push_m) - sp.connect_pile_retreat_m;
    path.push_back({"retreat", along(s), Phase::kContact});
  }
  if (g.slide_m > 0.0) {
    s += g.slide_m;
    path.push_back({"end of the slide", along(s), Phase::kContact});
  }
  const Eigen::Vector3d p = along(s);
  path.push_back({"lift", p + g.lift_W, Phase::kContact});

  const auto at = [](const Eigen::Vector3d& v) {
    std::ostringstream os;
    os.precision(3);
    os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ") m";
    return os.str();
  };

  robot::IkOptions options;
  options.position_tolerance_m = arm.position_tolerance_m / 5.0;
  options.orientation_tolerance_rad = arm.orientation_tolerance_rad / 5.0;
  options.locked.assign(static_cast<std::size_t>(model.dof()), true);
  for (int d : setup.armDofs()) options.locked[static_cast<std::size_t>(d)] = false;  // the fingers stay
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = g.R_WH;
  const auto reached = [&](const robot::IkResult& r) {
    return r.position_error_m <= arm.position_tolerance_m && r.orientation_error_rad <= arm.orientation_tolerance_rad;
  };
  const auto missed = [&](const robot::IkResult& r, const Eigen::Vector3d& where, const std::string& on_the_way) {
    std::ostringstream os;
    os.precision(3);
    os << "the arm cannot reach " << at(where) << on_the_way << ": " << r.position_error_m * 1000.0 << " mm, "
       << r.orientation_error_rad << " rad off";
    return os.str();
  };

  // One start: "" if the Cartesian path is clear from it, else why not; *straight: the
  // joint move's clash from home ("" when clear).
  const auto tryFrom = [&](const Eigen::VectorXd& start, Eigen::VectorXd* q_first,
                           std::string* straight) -> std::string {
    X.translation() = path.front().p;
    const robot::IkResult first = robot::solveIk(setup, start, X, options);
    if (!reached(first)) return missed(first, path.front().p, " (the " + std::string(path.front().name) + " pose)");
    if (const robot::StateCheck c = scene.checker->check(first.q); !c.valid()) {
      const std::string who = scene.culprit(first.q);
      return "the arm at the " + std::string(path.front().name) + " pose: " + robot::toString(c.reason) +
             (who.empty() ? "" : " (" + who + ")");
    }
    if (const std::string c = scene.jointMoveClash(home, first.q); !c.empty()) {
      *straight = "on the joint move from home to the " + std::string(path.front().name) + " pose, " + c;
      if (!joint_move_clash) return *straight;
    }
    *q_first = first.q;
    Eigen::VectorXd q = first.q;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Waypoint& from = path[i - 1];
      const Waypoint& w = path[i];
      const std::string way = " on the way from the " + std::string(from.name) + " to the " + w.name + " pose";
      const int steps = std::max(1, static_cast<int>(std::ceil((w.p - from.p).norm() / arm.path_step_m)));
      for (int k = 1; k <= steps; ++k) {
        X.translation() = from.p + (w.p - from.p) * (static_cast<double>(k) / steps);
        const robot::IkResult r = robot::solveIk(setup, q, X, options);
        if (!reached(r)) return missed(r, X.translation(), way);
        q = r.q;
        if (const std::string c = scene.clash(q, w.phase); !c.empty()) {
          return way.substr(1) + ", at " + at(X.translation()) + ", " + c;
        }
      }
    }
    return "";
  };

  std::mt19937 rng(1);
  std::string first_reason;
  Eigen::VectorXd start = home;
  std::optional<std::pair<Eigen::VectorXd, std::string>> planned;  // the fall-back, with its clash
  const std::vector<Eigen::VectorXd> seeds = arm_seeds_->get();
  const int n_seeds = static_cast<int>(seeds.size());
  const auto accept = [&](const Eigen::VectorXd& q) {
    arm_seeds_->add(q);
    return R::ok(std::vector<double>(q.data(), q.data() + q.size()));
  };
  const int randoms = random_starts >= 0 ? std::min(random_starts, arm.ik_attempts - 1) : arm.ik_attempts - 1;
  for (int attempt = 0; attempt < 1 + n_seeds + randoms; ++attempt) {
    if (attempt > 0 && attempt <= n_seeds) {
      start = seeds[static_cast<std::size_t>(attempt - 1)];
    } else if (attempt > n_seeds) {
      for (int d : setup.armDofs()) {
        const double lo = model.lowerLimits()(d), hi = model.upperLimits()(d);
        start(d) = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    }
    Eigen::VectorXd q_first;
    std::string straight;
    const std::string why = tryFrom(start, &q_first, &straight);
    if (why.empty() && straight.empty()) {
      if (joint_move_clash) joint_move_clash->clear();
      return accept(q_first);
    }
    if (why.empty() && !planned) planned.emplace(q_first, straight);
    if (attempt == 0) first_reason = why.empty() ? straight : why;
  }
  if (planned) {
    *joint_move_clash = planned->second;
    return accept(planned->first);
  }
  const int others = randoms + n_seeds;
  return R::fail(first_reason + (others > 0 ? " (and from " + std::to_string(others) + " other IK starts)" : ""));
}

// The motion planner's joint path from the home to strategy.arm_q, as the executor will
// move: the hand's joints (the fingers) held at the home's values, which the planner was
// free to vary, and every segment straight. Shortened greedily (from each waypoint the
// farthest one whose straight move is clear) and checked by the same rules as the arm check.
Result<std::vector<std::vector<double>>> GraspPlanner::armPath(ArmScene& scene, const GraspStrategy& strategy,
                                                               const std::vector<std::vector<double>>& planned) const {
  using R = Result<std::vector<std::vector<double>>>;
  const Eigen::Index dof = scene.home.size();
  std::vector<bool> arm_dof(static_cast<std::size_t>(dof), false);
  for (int d : config_.hardware.arm.robot->armDofs()) arm_dof[static_cast<std::size_t>(d)] = true;
  const auto asArm = [&](const std::vector<double>& v) {
    Eigen::VectorXd q = scene.home;
    for (Eigen::Index i = 0; i < dof && i < static_cast<Eigen::Index>(v.size()); ++i) {
      if (arm_dof[static_cast<std::size_t>(i)]) q(i) = v[static_cast<std::size_t>(i)];
    }
    return q;
  };
  std::vector<Eigen::VectorXd> way{scene.home};
  for (std::size_t i = 1; i + 1 < planned.size(); ++i) way.push_back(asArm(planned[i]));
  way.push_back(asArm(strategy.arm_q));
  std::vector<std::vector<double>> out;
  std::size_t i = 0;
  while (i + 1 < way.size()) {
    std::size_t j = way.size() - 1;
    std::string why;
    for (; j > i; --j) {
      why = scene.jointMoveClash(way[i], way[j]);
      if (why.empty()) break;
    }
    if (j == i) {
      return R::fail("the planned arm path is not clear after waypoint " + std::to_string(i) + " of " +
                     std::to_string(way.size() - 1) + ": " + why);
    }
    if (j + 1 < way.size()) out.emplace_back(way[j].data(), way[j].data() + dof);
    i = j;
  }
  return R::ok(std::move(out));
}

namespace {

// "wall grasp of P with W0": short enough for health and error messages.
std::string label(const GraspStrategy& g) {
  return std::string(toString(g.kind)) + " grasp of " + g.target_node + " with " + g.ec_node;
}

}  // namespace

// Touch-down points beside the target's centre for a palm-up wall or lone-pile grasp whose
// hand failed the arm check at the centre and at the target's edge (plan() asks for these only
// when no strategy passed without them): a pile by a side wall (apples along a crate's long
// wall, a thinned pile at the end of its row) leaves the Panda's 0.2 m hand no room at its
// centre, so the hand touches down beside it, by half the region's half-width along the wall,
// then by all of it, towards the support's centre first, each at the standoff and at the
// edge, so that the pile still lies across the fingers' path. A corner fixes a corner grasp's
// place. Our decision.
std::vector<GraspStrategy> GraspPlanner::besideCentre(const EceGraph& graph, const GraspStrategy& g,
                                                      const GraspRequest& request) const {
  std::vector<GraspStrategy> out;
  if (g.kind != StrategyKind::kWall && g.kind != StrategyKind::kPileAlone) return out;
  const bool at_edge = config_.hardware.strategy.approach_standoff_m > 0.0;
  const auto t = graph.find(g.target_node);
  if (!t) return out;
  const EceNode& target = graph.nodes[*t];
  const StrategyGeometry geo = computeGeometry(graph, g, request, config_.hardware);
  const Eigen::Vector3d side = geo.up_W.cross(geo.slide_dir_W);
  double half_width = 0.0;
  for (int k = 0; k < 3; ++k) {
    half_width += std::abs(side.dot(target.hand_region.X_WB.linear().col(k))) * target.hand_region.half_extents_m[k];
  }
  if (half_width < 1e-3) return out;
  double inward = 1.0;  // towards the support's centre
  if (const auto s = graph.find(g.surface_node)) {
    const Eigen::Vector3d to_centre = graph.nodes[*s].hand_region.X_WB.translation() - geo.p_touch_W;
    if (to_centre.dot(side) < 0.0) inward = -1.0;
  }
  for (const double fraction : {0.5, 1.0}) {
    for (const double sign : {inward, -inward}) {
      for (const bool edge : {false, true}) {
        if (edge && !at_edge) continue;
        out.push_back(g);
        out.back().lateral_offset_m = sign * fraction * half_width;
        if (edge) out.back().approach_standoff_m = 0.0;
      }
    }
  }
  return out;
}

GraspPlanResult GraspPlanner::plan(const EceGraph& graph, const GraspRequest& request) const {
  GraspPlanResult result;
  const auto started = std::chrono::steady_clock::now();
  Result<std::vector<GraspStrategy>> all = enumerate(graph, request);
  if (!all) {
    result.error = all.error();
    return result;
  }
  // The geometric filter is O(nodes) per candidate, and a dense graph has tens of
  // thousands: it spends what is left of the search time.
  SearchLimits rest = limits_;
  rest.time_limit_s -= std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  Budget budget(rest, request.cancel);
  std::vector<GraspStrategy> feasible;
  std::optional<ArmScene> arm_scene;  // with an arm: built at its first check
  // With check_motion the motion planner plans the joint move to the first pose.
  const bool planned = request.check_motion && motion_checker_;
  // The arm check of the variant v of a strategy (random_starts: as armCheck()); on success
  // v carries its configuration.
  const auto passes = [&](GraspStrategy& v, int random_starts) -> Result<std::vector<double>> {
    auto q = armCheck(*arm_scene, graph, v, request, planned ? &v.arm_straight_clash : nullptr, random_starts);
    if (q) v.arm_q = *q;
    return q;
  };
  std::vector<std::pair<GraspStrategy, std::string>> arm_failed;  // with the reason at g's own point
  for (GraspStrategy& g : *all) {
    if (request.check_motion) {
      if (!budget.tick()) {
        result.error = budget.why();
        return result;
      }
      if (Status kept = geometricCheck(graph, g); !kept) {
        result.rejected.push_back(g.describe() + ": " + kept.error());
        continue;
      }
    }
    if (config_.hardware.arm.robot) {
      if (!budget.tick()) {
        result.error = budget.why();
        return result;
      }
      if (!arm_scene) arm_scene.emplace(graph, config_.hardware);
      const Result<std::vector<double>> at_centre = passes(g, -1);
      // A pile filling half the bin leaves the hand no room in front of it at the standoff
      // (15 tennis balls reach 0.2 m into the 0.395 m bin): then the palm-up hand touches
      // down at the pile region's edge, its fingertips under the pile's first row. Our decision.
      if (!at_centre) {
        std::string why = at_centre.error();
        bool kept = false;
        if (palmUp(g.kind) && config_.hardware.strategy.approach_standoff_m > 0.0 && budget.tick()) {
          GraspStrategy at_edge = g;
          at_edge.approach_standoff_m = 0.0;
          if (const auto q = passes(at_edge, -1); q) {
            g = std::move(at_edge);
            kept = true;
          } else {
            why += "; at the target's edge: " + q.error();
          }
        }
        if (!kept) {
          arm_failed.emplace_back(std::move(g), why);
          continue;
        }
      }
    }
    feasible.push_back(std::move(g));
  }
  // Touch-down points beside the targets' centres only when no strategy passed at them (up to
  // eight more arm checks per strategy, more than the search budget holds for every candidate
  // of a full bin), best first; the first that passes is the plan's only candidate. Each from
  // the remembered IK starts and kBesideRandomStarts random ones, for the same reason.
  constexpr int kBesideRandomStarts = 7;
  for (auto& [g, why] : arm_failed) {
    bool kept = false;
    if (feasible.empty()) {
      for (GraspStrategy& v : besideCentre(graph, g, request)) {
        if (!budget.tick()) break;
        if (passes(v, kBesideRandomStarts)) {
          feasible.push_back(std::move(v));
          kept = true;
          break;
        }
      }
    }
    if (!kept) result.rejected.push_back(g.describe() + ": " + why);
  }
  std::vector<GraspStrategy*> eligible;  // a motion check adds the arm's planned path
  for (GraspStrategy& g : feasible) {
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
  // A candidate the motion planner did not answer for is not chosen (its motion is
  // unknown), and the reply says so instead of calling the others' failures the reason.
  const std::size_t geometric_rejections = result.rejected.size();
  std::string first_unanswered;  // label and reason of the first candidate without an answer
  std::string last_infeasible;
  bool cancelled = false;
  // The local part of each motion check (a collision sweep over the graph's obstacles)
  // is charged to what is left of the search time; waits for the motion planner are not.
  double waited_s = 0.0;
  int motion_checked = 0;
  bool over_budget = false;
  const auto motionOk = [&](GraspStrategy& g) {
    if (!request.check_motion || !motion_checker_) return true;
    if (cancelled || (request.cancel && request.cancel())) {
      cancelled = true;
      return false;
    }
    const double spent_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() - waited_s;
    if (spent_s > limits_.time_limit_s) {
      over_budget = true;
      return false;
    }
    MotionVerdict v = motion_checker_(graph, g, request);
    waited_s += v.waited_s;
    ++motion_checked;
    if (v.outcome == MotionOutcome::kFeasible && !v.arm_path.empty() && arm_scene) {
      Result<std::vector<std::vector<double>>> path = armPath(*arm_scene, g, v.arm_path);
      if (path) {
        g.arm_path = std::move(*path);
      } else {
        v = MotionVerdict::infeasible("arm approach: " + path.error());
      }
    } else if (v.outcome == MotionOutcome::kFeasible && !g.arm_straight_clash.empty()) {
      // No motion planner planned the way round (none on the bus): the straight move it is.
      v = MotionVerdict::infeasible(g.arm_straight_clash + " (and no arm approach was planned)");
    }
    switch (v.outcome) {
      case MotionOutcome::kFeasible: return true;
      case MotionOutcome::kInfeasible:
        result.rejected.push_back(g.describe() + ": motion infeasible: " + v.reason);
        last_infeasible = result.rejected.back();
        return false;
      case MotionOutcome::kNoAnswer:
        if (request.cancel && request.cancel()) {  // it stopped waiting because we are shutting down
          cancelled = true;
          return false;
        }
        result.unanswered.push_back(g.describe() + ": " + v.reason);
        if (first_unanswered.empty()) first_unanswered = label(g) + " (" + v.reason + ")";
        return false;
    }
    return false;
  };
  const GraspStrategy* chosen = nullptr;
  if (request.mode == SelectionMode::kBest) {
    for (GraspStrategy* g : eligible) {
      if (motionOk(*g)) {
        chosen = g;
        break;
      }
      if (cancelled || over_budget) break;
    }
  } else {
    std::vector<const GraspStrategy*> ok;
    for (GraspStrategy* g : eligible) {
      if (motionOk(*g)) ok.push_back(g);
      if (cancelled || over_budget) break;
    }
    if (!ok.empty() && !cancelled && !over_budget) {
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
  if (cancelled) {
    result.error = "cancelled during the motion checks (the grasp planner is shutting down)";
    result.candidates = std::move(feasible);
    return result;
  }
  if (over_budget) {
    result.error = "search budget exhausted after motion-checking " + std::to_string(motion_checked) + " of " +
                   std::to_string(eligible.size()) +
                   " candidates (search_time_limit_s = " + formatNumber(limits_.time_limit_s) + ", not counting " +
                   formatNumber(waited_s) + " s waiting for the motion planner)";
    result.candidates = std::move(feasible);
    return result;
  }
  if (!chosen) {
    const std::size_t infeasible = result.rejected.size() - geometric_rejections;
    const std::string more = result.unanswered.size() > 1
                                 ? std::to_string(result.unanswered.size() - 1) + " more without an answer"
                                 : std::string();
    if (first_unanswered.empty()) {
      result.error = "every strategy above min_probability is infeasible: " + last_infeasible;
    } else if (infeasible == 0) {
      result.error = "the motion planner did not answer: " + first_unanswered + (more.empty() ? "" : "; " + more);
    } else {
      result.error = "the motion planner did not answer for " + first_unanswered +
                     "; of the other candidates above min_probability " + std::to_string(infeasible) +
                     " are infeasible (last: " + last_infeasible + ")" + (more.empty() ? "" : ", " + more);
    }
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
