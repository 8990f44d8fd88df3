// PDDL 2.1 export of the symbolic grasp problem (Sec. 6.2.2, Alg. 8 line 7).
#include "services/grasp_planner/pddl_export.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace ece::grasp {

namespace {

std::string num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

// PDDL names: a letter, then letters, digits, '-' and '_'; case-insensitive, so lower it.
std::string pddlName(const std::string& node_id) {
  std::string out;
  for (char c : node_id) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_')
      out += static_cast<char>(std::tolower(u));
    else
      out += '_';
  }
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out.front()))) out = "n_" + out;
  return out;
}

// Thesis domain with its three actions. Decisions where the thesis is silent:
//  - T = {hand, ECE} collapses to one type `ece`: there is one hand, so Hand(~Y) is the
//    unary predicate (hand ?e) as in the thesis' P.
//  - GraspProbability(~Y) becomes the binary fluent (grasp-probability ?e ?p): the
//    probability of grasping target ?p while exploiting ?e, precomputed by the model for
//    this object type and end-effector (h and g are not linear, so PDDL cannot compute
//    them). A granular ECE is connected with itself (Sec. 6.2.2): (connected p p).
//  - The numeric fluent (pile-cardinality ?p) guards the grasp and drops by one.
//  - "maximize probability, then fewest steps" becomes one metric with the steps
//    weighted 1e-4, exact for any probability gap > 1e-4 * plan length.
//  - free-space is an extra ECE for the hand before the approach; connected to every
//    support surface.
std::string exportPddlDomain() {
  return R"PDDL(; ECE grasp planning domain (thesis Sec. 6.2.2), PDDL 2.1 with numeric fluents.
(define (domain ece-grasp)
  (:requirements :strips :typing :negative-preconditions :fluents)
  (:types ece)
  (:predicates
    (connected ?from ?to - ece)   ; Eq. 6.2 transition ~Y_i -> ~Y_j
    (hand ?e - ece)               ; the hand currently exploits ?e
    (is-surface ?e - ece)
    (is-support ?e - ece)         ; a wall or corner
    (is-target ?e - ece)          ; a pile or single object of the requested type
    (pile-pushed)                 ; ConnectPile has been used
    (object-grasped))
  (:functions
    (pile-cardinality ?p - ece)
    (grasp-probability ?e ?p - ece)
    (grasp-score)
    (total-steps))

  (:action move-hand
    :parameters (?from ?to - ece)
    :precondition (and (hand ?from) (connected ?from ?to) (not (object-grasped)))
    :effect (and (not (hand ?from)) (hand ?to) (increase (total-steps) 1)))

  ; Push part of pile ?p along surface ?s next to wall/corner ?to: adds the connection.
  (:action connect-pile
    :parameters (?p ?s ?to - ece)
    :precondition (and (hand ?p) (is-target ?p) (is-surface ?s) (is-support ?to)
                       (connected ?s ?p) (connected ?s ?to) (not (connected ?p ?to))
                       (not (pile-pushed)) (not (object-grasped))
                       (>= (pile-cardinality ?p) 1))
    :effect (and (connected ?p ?to) (connected ?to ?p) (pile-pushed)
                 (not (hand ?p)) (hand ?to) (increase (total-steps) 1)))

  ; Grasp target ?p exploiting ?e (?e = ?p: granular EC alone).
  (:action grasp-object
    :parameters (?p ?e - ece)
    :precondition (and (hand ?e) (is-target ?p) (connected ?p ?e) (not (object-grasped))
                       (>= (pile-cardinality ?p) 1) (> (grasp-probability ?e ?p) 0))
    :effect (and (object-grasped) (decrease (pile-cardinality ?p) 1)
                 (increase (grasp-score) (grasp-probability ?e ?p)) (increase (total-steps) 1)))
)
)PDDL";
}

Result<std::string> exportPddlProblem(const EceGraph& graph, const GraspModel& model, const GraspRequest& request) {
  const auto fail = [](const std::string& why) { return Result<std::string>::fail(why); };
  if (graph.nodes.empty()) return fail("empty ECE graph: no nodes");
  if (Status v = validate(graph); !v) return fail("invalid ECE graph: " + v.error());
  if (Status v = validateRequest(model, request); !v) return fail("invalid request: " + v.error());
  const ObjectType& type = *model.objectType(request.object_type);
  const RequestProbability probability(model, request);

  // Unique PDDL names (sanitising may merge ids: suffix the index then).
  std::vector<std::string> names;
  std::set<std::string> used{"free-space"};
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    std::string nm = pddlName(graph.nodes[i].id);
    if (used.count(nm)) nm += "_" + std::to_string(i);
    used.insert(nm);
    names.push_back(nm);
  }
  const auto isTarget = [&](const EceNode& n) {
    return (n.kind == EcKind::kPile || n.kind == EcKind::kObject) && n.object_type == request.object_type;
  };

  std::ostringstream os;
  os << "; ECE grasp problem: " << graph.nodes.size() << " ECEs, object type " << request.object_type
     << ", end-effector " << request.end_effector << "\n";
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    os << ";   " << names[i] << " = node \"" << graph.nodes[i].id << "\" (" << toString(graph.nodes[i].kind) << ")\n";
  }
  os << "(define (problem ece-grasp-" << pddlName(request.object_type) << ")\n";
  os << "  (:domain ece-grasp)\n";
  os << "  (:objects free-space";
  for (const std::string& nm : names) os << ' ' << nm;
  os << " - ece)\n";
  os << "  (:init\n";
  if (request.start_node.empty()) {
    os << "    (hand free-space)\n";
  } else {
    const auto s = graph.find(request.start_node);
    if (!s) return fail("start_node \"" + request.start_node + "\" is not a node of the graph");
    os << "    (hand " << names[*s] << ")\n";
  }
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const EceNode& n = graph.nodes[i];
    if (n.kind == EcKind::kSurface)
      os << "    (is-surface " << names[i] << ") (connected free-space " << names[i] << ")\n";
    if (n.kind == EcKind::kWall || n.kind == EcKind::kCorner) os << "    (is-support " << names[i] << ")\n";
    if (isTarget(n)) os << "    (is-target " << names[i] << ") (connected " << names[i] << ' ' << names[i] << ")\n";
    // Defined for every object (0 for non-targets), like grasp-probability below.
    os << "    (= (pile-cardinality " << names[i] << ") " << (isTarget(n) ? n.pile_cardinality : 0) << ")\n";
  }
  os << "    (= (pile-cardinality free-space) 0)\n";
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const EceEdge& e : graph.edges) edges.insert({e.from, e.to});
  for (const auto& [a, b] : edges) os << "    (connected " << names[a] << ' ' << names[b] << ")\n";
  // Probabilities for every pair of objects (free-space included), with the same model
  // terms as the search (GraspPlanner::enumerate). Pairs no grasp can use get an explicit 0:
  // a precondition on an unset function is false for some planners and an error for others,
  // so every grounding is defined ((n + 1)^2 lines; --pddl is opt-in).
  const std::size_t n = graph.nodes.size();
  const auto objectName = [&](std::size_t i) { return i < n ? names[i] : std::string("free-space"); };
  for (std::size_t t = 0; t <= n; ++t) {
    for (std::size_t e = 0; e <= n; ++e) {
      double p = 0.0;
      if (t < n && e < n && isTarget(graph.nodes[t])) {
        const EceNode& tn = graph.nodes[t];
        const EceNode& en = graph.nodes[e];
        if (e == t) {
          if (tn.pile_cardinality >= 2) p = probability(GraspEc::kPileAlone, tn.pile_cardinality);
        } else if (en.kind == EcKind::kWall || en.kind == EcKind::kCorner) {
          p = probability(GraspEc::kSupported, tn.pile_cardinality,
                          en.kind == EcKind::kWall ? 180.0 : en.corner_angle_deg);
        } else if (en.kind == EcKind::kSurface && tn.pile_cardinality == 1) {
          p = probability(GraspEc::kSurface, 1);
        } else if (en.kind == EcKind::kEdge && tn.pile_cardinality == 1 && type.shape == ObjectShape::kFlat) {
          p = probability(GraspEc::kEdge, 1);
        }
      }
      os << "    (= (grasp-probability " << objectName(e) << ' ' << objectName(t) << ") " << num(p) << ")\n";
    }
  }
  os << "    (= (grasp-score) 0)\n    (= (total-steps) 0))\n";
  os << "  (:goal (and (object-grasped) (>= (grasp-score) " << num(request.min_probability) << ")))\n";
  os << "  (:metric maximize (- (grasp-score) (* 0.0001 (total-steps)))))\n";
  return Result<std::string>::ok(os.str());
}

Status writePddlFiles(const std::string& domain_path, const std::string& problem_path, const EceGraph& graph,
                      const GraspModel& model, const GraspRequest& request) {
  const Result<std::string> problem = exportPddlProblem(graph, model, request);
  if (!problem) return problem.status();
  for (const auto& [path, text] : {std::pair{domain_path, exportPddlDomain()}, std::pair{problem_path, *problem}}) {
    std::ofstream out(path);
    out << text;
    if (!out) return Status::fail(path + ": cannot write");
  }
  return Status::ok();
}

Result<PddlWrite> writePddlForGraph(const std::string& dir, const EceGraph& graph, const GraspModel& model,
                                    const std::string& end_effector, std::uint64_t graph_number) {
  namespace fs = std::filesystem;
  std::set<std::string> types;
  for (const EceNode& n : graph.nodes) {
    if ((n.kind == EcKind::kPile || n.kind == EcKind::kObject) && !n.object_type.empty()) types.insert(n.object_type);
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Result<PddlWrite>::fail("cannot create " + dir + ": " + ec.message());
  PddlWrite out;
  for (const std::string& type : types) {
    GraspRequest req;
    req.object_type = type;
    req.end_effector = end_effector;
    const std::string problem =
        (fs::path(dir) / ("problem_" + std::to_string(graph_number) + "_" + pddlName(type) + ".pddl")).string();
    const Status s = writePddlFiles((fs::path(dir) / "domain.pddl").string(), problem, graph, model, req);
    if (s) {
      out.written.push_back(problem);
    } else {
      out.failed.push_back("object_type \"" + type + "\": " + s.error());
    }
  }
  return Result<PddlWrite>::ok(std::move(out));
}

}  // namespace ece::grasp
