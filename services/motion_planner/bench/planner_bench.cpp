// planner_bench --scene NAME --planner NAME --runs N --time-limit S --seed K [--validate M] [--sigma S]
//               [--print-policy]
// Prints one JSON object per run (fields as in issue 3, and issue 16's policy_success_probability,
// contingencies and score). Run i uses seed K + i.
// --displace OBSTACLE=dx,dy,dz (repeatable) replays each solved policy --validate times more
// with that obstacle moved by the offset [m] (--exact-start: from q_start itself, as the
// thesis' box-localization runs, Sec. 4.3.3) and prints per offset the success rate and the
// tool's error against the goal moved with the obstacle (field "displaced").
// --noise-factor F (repeatable) replays each solved plan --validate times more with the motion
// noise F times what it was planned for (sigma_motion x F: model mismatch, issue 18) and
// prints per factor the validated success (field "mismatch").
// --replay-noise line|distance replays (validation, mismatch, displaced) with that motion
// noise model instead of the plan's (parameter motion_noise): "distance" is thesis Sec. 3.1's.
// --set NAME=VALUE (repeatable) overrides a scene parameter, in the scene YAML's syntax
// (--set gamma_schedule=beta --set restart_iterations=0): the experiments' planner variants.
// --trace FILE writes CEET's state after every iteration as JSON lines, one object per
// iteration with its run (thesis Fig. 3.11; PlanRequest::trace).
// --print-policy adds the stats and the whole policy at full precision, so that two builds'
// plans for the same seeds can be compared byte for byte (everything but time_s).
#include "common/core/paths.hpp"
#include "common/planning/scene.hpp"
#include "services/motion_planner/motion_planner.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace {

nlohmann::json toJson(const Eigen::VectorXd& v) {
  std::vector<double> x(v.data(), v.data() + v.size());
  return x;
}

nlohmann::json toJson(const ece::robot::ContactState& c) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& k : c.contacts)
    out.push_back(
        {{"link", k.link}, {"surface", k.surface}, {"normal_W", {k.normal_W[0], k.normal_W[1], k.normal_W[2]}}});
  return out;
}

// nlohmann::json writes doubles with round-trip precision.
nlohmann::json toJson(const ece::policy::Policy& p) {
  nlohmann::json nodes = nlohmann::json::array(), edges = nlohmann::json::array();
  for (const auto& n : p.nodes()) {
    nlohmann::json particles = nlohmann::json::array();
    for (const auto& q : n.particles) particles.push_back(toJson(q));
    nodes.push_back({{"mean", toJson(n.mean)},
                     {"sqrt_trace", n.sqrt_trace},
                     {"is_goal", n.is_goal},
                     {"unsolved", n.unsolved},
                     {"contact", toJson(n.contact)},
                     {"particles", particles}});
  }
  for (const auto& e : p.edges())
    edges.push_back({{"from", e.from},
                     {"to", e.to},
                     {"type", ece::policy::toString(e.action.type)},
                     {"dq", toJson(e.action.dq)},
                     {"q_target", toJson(e.action.q_target)},
                     {"observation", toJson(e.observation)},
                     {"probability", e.probability}});
  return {{"nodes", nodes}, {"edges", edges}};
}

struct Displacement {
  std::string obstacle;
  Eigen::Vector3d offset;
};

// "box=0.02,0,0"
std::optional<Displacement> parseDisplacement(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return std::nullopt;
  Displacement d{text.substr(0, eq), Eigen::Vector3d::Zero()};
  std::stringstream in(text.substr(eq + 1));
  for (int i = 0; i < 3; ++i) {
    std::string item;
    if (!std::getline(in, item, ',')) return std::nullopt;
    try {
      std::size_t used = 0;
      d.offset[i] = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(d.offset[i])) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  std::string rest;
  if (std::getline(in, rest)) return std::nullopt;
  return d;
}

// Replays `policy` with d's obstacle moved. A run succeeds when it ends at a goal leaf of
// the policy with the tool within epsilon_goal of where the goal puts it relative to the
// moved obstacle (the tool position at q_goal plus the offset).
nlohmann::json replayDisplaced(const ece::motion_planner::PlanRequest& request, const ece::policy::Policy& policy,
                               const Displacement& d, bool exact_start, int runs, std::uint64_t seed) {
  ece::motion_planner::PlanRequest req = request;
  for (auto& o : req.environment.obstacles)
    if (o.name == d.obstacle) o.X_WO.translation() += d.offset;
  if (exact_start) req.params.sigma_init.setZero();
  const auto v = ece::motion_planner::validatePlan(req, policy, runs, seed);
  const auto problem = ece::planning::makePlanningProblem(req).value();
  const int tool = problem.model->linkIndex(problem.tool_link);
  const Eigen::Vector3d goal = problem.model->linkPose(problem.q_goal, tool).translation() + d.offset;
  int successes = 0;
  std::map<std::string, int> failures;
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& end : v.ends) {
    const Eigen::Vector3d e = problem.model->linkPose(end.q, tool).translation() - goal;
    errors.push_back({e[0], e[1], e[2]});
    const bool at_leaf = end.failure.empty() || end.failure == "goal not reached";
    if (at_leaf && e.norm() <= req.params.epsilon_goal)
      ++successes;
    else
      ++failures[at_leaf ? "tool error above epsilon_goal" : end.failure];
  }
  return {{"obstacle", d.obstacle}, {"offset", {d.offset[0], d.offset[1], d.offset[2]}},
          {"runs", v.runs},         {"success", v.runs ? static_cast<double>(successes) / v.runs : 0.0},
          {"failures", failures},   {"tool_error_m", errors}};
}

const char* eventName(ece::planning::SearchTrace::Event e) {
  using E = ece::planning::SearchTrace::Event;
  switch (e) {
    case E::kIteration: return "iteration";
    case E::kSphereReached: return "sphere_reached";
    case E::kBacktrack: return "backtrack";
    case E::kRandomPhase: return "random_phase";
    case E::kNewSequence: return "new_sequence";
    case E::kPlanRejected: return "plan_rejected";
  }
  return "iteration";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Belief-space planner benchmark"};
  std::string scene_name, planner, scenes_dir = ece::dataPath("scenes");
  int runs = 1, validate = 0;
  bool verbose = false, print_policy = false, exact_start = false;
  std::vector<std::string> displace_args;
  std::vector<double> noise_factors;
  std::string replay_noise, trace_path;
  std::vector<std::string> assignments;
  double time_limit = 10.0, sigma = -1.0, sigma_motion = -1.0;
  std::uint64_t seed = 1;
  app.add_option("--scene", scene_name, "scene folder name under --scenes-dir")->required();
  app.add_option("--planner", planner, "planner name")->required();
  app.add_option("--runs", runs, "number of runs")->check(CLI::PositiveNumber);
  app.add_option("--time-limit", time_limit, "seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the first run");
  app.add_option("--validate", validate, "Monte-Carlo validation executions per solved plan")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sigma", sigma,
                 "uncertainty override: every non-zero entry of the scene's sigma_init and sigma_motion becomes S "
                 "(entries the scene sets to 0 stay 0, as Table 4.1's 7-DOF column)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sigma-motion", sigma_motion,
                 "motion noise override: every non-zero entry of the scene's sigma_motion becomes S (thesis Figs. "
                 "3.9-3.10; after --sigma)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--displace", displace_args,
                 "OBSTACLE=dx,dy,dz: also replay each solved policy --validate times with that obstacle moved [m] "
                 "(repeatable)");
  app.add_option("--noise-factor", noise_factors,
                 "F: also replay each solved plan --validate times with sigma_motion x F (model mismatch; repeatable)")
      ->check(CLI::PositiveNumber);
  app.add_option("--replay-noise", replay_noise,
                 "motion noise model of the replays: line or distance (default: the plan's motion_noise)")
      ->check(CLI::IsMember({"line", "distance"}));
  app.add_flag("--exact-start", exact_start, "--displace replays start at q_start itself (no initial spread)");
  app.add_option("--set", assignments,
                 "NAME=VALUE: override a scene parameter (YAML syntax, e.g. gamma_schedule=beta; repeatable)");
  app.add_option("--trace", trace_path, "write CEET's state after every iteration to this file (JSON lines)");
  app.add_option("--scenes-dir", scenes_dir, "folder holding the scenes");
  app.add_flag("--verbose", verbose, "print each policy and validation failures to stderr");
  app.add_flag("--print-policy", print_policy, "add the policy (full precision) to the JSON");
  CLI11_PARSE(app, argc, argv);

  namespace mp = ece::motion_planner;
  auto loaded = ece::planning::loadScene(scenes_dir + "/" + scene_name);
  if (!loaded) {
    std::cerr << "planner_bench: " << loaded.error() << "\n";
    return 2;
  }
  ece::planning::Scene scene = std::move(*loaded);
  std::vector<Displacement> displacements;
  for (const auto& text : displace_args) {
    auto d = parseDisplacement(text);
    if (!d) {
      std::cerr << "planner_bench: --displace '" << text << "': expected OBSTACLE=dx,dy,dz (metres)\n";
      return 2;
    }
    const auto& obstacles = scene.request.environment.obstacles;
    if (std::none_of(obstacles.begin(), obstacles.end(), [&](const auto& o) { return o.name == d->obstacle; })) {
      std::string names;
      for (const auto& o : obstacles) names += (names.empty() ? "" : ", ") + o.name;
      std::cerr << "planner_bench: --displace '" << text << "': scene " << scene.name << " has no obstacle '"
                << d->obstacle << "' (obstacles: " << names << ")\n";
      return 2;
    }
    if (validate == 0) {
      std::cerr << "planner_bench: --displace needs --validate M (the replays per offset)\n";
      return 2;
    }
    displacements.push_back(*d);
  }
  if (!noise_factors.empty() && validate == 0) {
    std::cerr << "planner_bench: --noise-factor needs --validate M (the replays per factor)\n";
    return 2;
  }
  for (const auto& a : assignments) {
    if (auto s = ece::planning::setParameter(scene.request.params, a, static_cast<int>(scene.request.q_start.size()));
        !s) {
      std::cerr << "planner_bench: --set " << s.error() << "\n";
      return 2;
    }
  }
  std::ofstream trace_out;
  if (!trace_path.empty()) {
    trace_out.open(trace_path);
    if (!trace_out) {
      std::cerr << "planner_bench: --trace " << trace_path << ": cannot write\n";
      return 2;
    }
  }
  // Entries the scene sets to 0 stay 0 (Table 4.1's 7-DOF column).
  const auto setNonZero = [](Eigen::VectorXd& v, double value) {
    for (int i = 0; i < v.size(); ++i)
      if (v[i] != 0.0) v[i] = value;
  };
  if (sigma >= 0.0) {
    setNonZero(scene.request.params.sigma_init, sigma);
    setNonZero(scene.request.params.sigma_motion, sigma);
  }
  if (sigma_motion >= 0.0) setNonZero(scene.request.params.sigma_motion, sigma_motion);
  for (int run = 0; run < runs; ++run) {
    mp::PlanRequest req = scene.request;
    req.planner = planner;
    req.time_limit_s = time_limit;
    req.seed = seed + static_cast<std::uint64_t>(run);
    // P(pi) at each improvement of an anytime (contingent) planner: thesis Fig. 4.8.
    nlohmann::json trace = nlohmann::json::array();
    req.progress = [&trace](const ece::planning::PlanProgress& p) {
      if (p.policy) trace.push_back({p.elapsed_s, p.success_probability});
    };
    if (trace_out.is_open()) {
      req.trace = [&trace_out, run](const ece::planning::SearchTrace& t) {
        nlohmann::json line{{"run", run},
                            {"iteration", t.iteration},
                            {"elapsed_s", t.elapsed_s},
                            {"event", eventName(t.event)},
                            {"sphere", t.sphere},
                            {"next_sphere", t.next_sphere},
                            {"beta", t.beta},
                            {"k_s", t.stuck_count},
                            {"gamma", t.gamma}};
        if (!t.spheres.empty()) {
          nlohmann::json spheres = nlohmann::json::array();
          for (const auto& s : t.spheres) spheres.push_back({s[0], s[1], s[2], s[3]});
          line["spheres"] = spheres;
        }
        trace_out << line.dump() << "\n";
      };
    }
    const mp::PlanResult r = mp::planMotion(req);
    if (r.status == mp::PlanResult::Status::kBadRequest) {
      std::cerr << "planner_bench: bad request: " << r.error << "\n";
      return 2;
    }
    if (!replay_noise.empty()) req.params.noise_per_distance = replay_noise == "distance";  // the replays' model
    nlohmann::json j;
    j["scene"] = scene.name;
    j["planner"] = planner;
    j["run"] = run;
    j["seed"] = req.seed;
    if (!replay_noise.empty()) j["replay_noise"] = replay_noise;
    if (sigma >= 0.0) j["sigma"] = sigma;
    if (sigma_motion >= 0.0) j["sigma_motion"] = sigma_motion;
    j["solved"] = r.solved();
    j["time_s"] = r.time_s;
    j["nodes"] = r.stats.nodes;
    j["collision_checks"] = r.stats.collision_checks;
    j["iterations"] = r.stats.iterations;
    j["restarts"] = r.stats.restarts;
    j["rejected_plans"] = r.stats.rejected_plans;
    j["acceptance_replays"] = r.stats.acceptance_replays;
    j["path_length"] = r.solved() ? nlohmann::json(r.policy.pathLength()) : nlohmann::json(nullptr);
    j["final_sqrt_trace"] = r.solved() ? nlohmann::json(r.policy.nodes().back().sqrt_trace) : nlohmann::json(nullptr);
    if (verbose && !r.solved()) std::cerr << "not solved: " << r.error << "\n";
    if (verbose)
      std::cerr << "iterations: " << r.stats.iterations << ", restarts: " << r.stats.restarts
                << ", candidates rejected by the acceptance test: " << r.stats.rejected_plans << "\n";
    if (verbose && r.solved()) {
      for (const auto& e : r.policy.edges()) {
        const auto& to = r.policy.nodes()[static_cast<size_t>(e.to)];
        std::cerr << "  " << ece::policy::toString(e.action.type) << " dq=" << e.action.dq.transpose()
                  << " -> mean=" << to.mean.transpose() << " sqrt_trace=" << to.sqrt_trace
                  << " contacts=" << to.contact.contacts.size() << "\n";
      }
    }
    // P(pi) (1 for conformant plans).
    j["policy_success_probability"] = r.success_probability;
    j["contingencies"] = r.policy.branchCount();
    double validated = 0.0;
    if (validate > 0 && r.solved()) {
      const auto v = mp::validatePlan(req, r.policy, validate, req.seed * 7919 + 17);
      validated = v.success_rate();
      j["validated_success"] = v.success_rate();
      if (verbose) {
        for (const auto& [why, n] : v.failures) std::cerr << "  validation failure x" << n << ": " << why << "\n";
        for (size_t e = 0; e < v.edge_failures.size(); ++e)
          if (v.edge_failures[e] > 0) std::cerr << "  failures at edge " << e << ": " << v.edge_failures[e] << "\n";
      }
    } else {
      j["validated_success"] = nullptr;  // nothing returned: no plan to validate
    }
    if (!noise_factors.empty()) {
      nlohmann::json mismatch = nlohmann::json::array();
      for (std::size_t k = 0; k < noise_factors.size(); ++k) {
        nlohmann::json m{{"noise_factor", noise_factors[k]}, {"validated_success", nullptr}};
        if (r.solved()) {
          mp::PlanRequest noisier = req;
          noisier.params.sigma_motion *= noise_factors[k];
          const auto v = mp::validatePlan(noisier, r.policy, validate, req.seed * 7919 + 101 + k);
          m["validated_success"] = v.success_rate();
          m["failures"] = v.failures;
        }
        mismatch.push_back(m);
      }
      j["mismatch"] = mismatch;
    }
    if (!displacements.empty()) {
      nlohmann::json displaced = nlohmann::json::array();
      for (std::size_t k = 0; k < displacements.size(); ++k)
        displaced.push_back(r.solved() ? replayDisplaced(req, r.policy, displacements[k], exact_start, validate,
                                                         req.seed * 7919 + 31 + k)
                                       : nlohmann::json(nullptr));
      j["displaced"] = displaced;
    }
    // Decision (score): Sec. 4.3.2's P_success = P(pi) N_succ(t) / N, with N_succ(t) / N "the
    // ratio of found solutions", is per run the success probability of what was returned (0
    // when nothing was). We estimate it by the replays for every planner: for a policy they
    // estimate P(pi) itself, for a conformant plan (P(pi) = 1) and RRT-Connect's path they are
    // what makes it a solution. Multiplying P(pi) by the replays would count a policy's
    // unsolved mass twice (P(pi) = 0.5 would score 0.25 though half of its runs succeed).
    j["score"] = validate > 0 ? nlohmann::json(validated) : nlohmann::json(nullptr);
    if (!trace.empty()) j["p_trace"] = trace;
    if (!r.solved()) j["error"] = r.error;
    if (print_policy) {
      j["error"] = r.error;
      j["policy"] = toJson(r.policy);
    }
    std::cout << j.dump() << std::endl;
  }
  return 0;
}
