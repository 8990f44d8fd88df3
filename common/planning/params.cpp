#include "common/planning/params.hpp"

#include "common/core/format.hpp"

#include <cmath>
#include <limits>

namespace ece::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using P = PlannerParams;
using K = ParamField::Kind;

// Field builders. Lambdas without captures convert to the plain function pointers.
#define ECE_REAL(member) [](const P& p) { return p.member; }, [](P& p, double v) { p.member = v; }
#define ECE_INT(member) \
  [](const P& p) { return static_cast<double>(p.member); }, [](P& p, double v) { p.member = static_cast<int>(v); }

ParamField real(const char* name, const char* symbol, const char* meaning, double min, double max, bool min_exclusive,
                double (*get)(const P&), void (*set)(P&, double)) {
  ParamField f;
  f.name = name;
  f.symbol = symbol;
  f.meaning = meaning;
  f.kind = K::kReal;
  f.min = min;
  f.max = max;
  f.min_exclusive = min_exclusive;
  f.get = get;
  f.set = set;
  return f;
}

// Integer maxima keep one request from holding the service inside a loop that does not look
// at the time limit.
ParamField integer(const char* name, const char* symbol, const char* meaning, double min, double max,
                   double (*get)(const P&), void (*set)(P&, double)) {
  ParamField f = real(name, symbol, meaning, min, max, false, get, set);
  f.kind = K::kInteger;
  return f;
}

ParamField choice(const char* name, const char* meaning, std::vector<std::string> choices, double (*get)(const P&),
                  void (*set)(P&, double)) {
  ParamField f;
  f.name = name;
  f.meaning = meaning;
  f.kind = K::kChoice;
  f.min = 0;
  f.max = static_cast<double>(choices.size()) - 1;
  f.choices = std::move(choices);
  f.get = get;
  f.set = set;
  return f;
}

ParamField jointVector(const char* name, const char* symbol, const char* meaning, Eigen::VectorXd P::*member) {
  ParamField f;
  f.name = name;
  f.symbol = symbol;
  f.meaning = meaning;
  f.kind = K::kJointVector;
  f.min = 0;
  f.max = kInf;
  f.vector = member;
  return f;
}

std::vector<ParamField> makeFields() {
  std::vector<ParamField> f;
  // --- Table 3.1 ---
  f.push_back(integer("particles", "N", "particles per belief", 1, 1e6, ECE_INT(particles)));
  f.back().wire_field = "particles";
  // Below 1e-4 a simulation takes more steps than a request can afford.
  f.push_back(
      real("delta_step", "δ_step", "simulation step (joint-space length)", 1e-4, kInf, false, ECE_REAL(delta_step)));
  f.push_back(real("epsilon_goal", "ε_goal", "goal region: every particle within this distance of the goal", 0, kInf,
                   true, ECE_REAL(epsilon_goal)));
  f.back().wire_field = "goal_tolerance";
  f.push_back(choice(
      "goal_space", "goal metric: joint-space distance, or tool position distance [m]", {"joint", "tool"},
      [](const P& p) { return p.goal_space == GoalSpace::kTool ? 1.0 : 0.0; },
      [](P& p, double v) { p.goal_space = v == 1 ? GoalSpace::kTool : GoalSpace::kJoint; }));
  f.push_back(real("gamma", "γ", "NN weight of d_Σ; CERRT/CET: P(contact action)", 0, 1, false, ECE_REAL(gamma)));
  f.push_back(choice(
      "gamma_schedule",
      "CEET: γ while planning: constant (gamma), beta_init, beta, k_s (β_init (1 + α)^k_s), r_s (1 − r_next / r_max); "
      "Sec. 3.3.3",
      {"constant", "beta_init", "beta", "k_s", "r_s"},
      [](const P& p) { return static_cast<double>(static_cast<int>(p.gamma_schedule)); },
      [](P& p, double v) { p.gamma_schedule = static_cast<PlannerParams::GammaSchedule>(static_cast<int>(v)); }));
  f.push_back(real("beta_init", "β_init", "initial exploration balance", 0, 1, true, ECE_REAL(beta_init)));
  f.push_back(real("alpha", "α", "rate of β increase", 0, kInf, false, ECE_REAL(alpha)));
  f.push_back(jointVector("sigma_init", "σ_init", "initial std per joint (list, or one number for every joint)",
                          &P::sigma_init));
  f.push_back(jointVector("sigma_motion", "σ_motion", "motion noise per joint (list, or one number for every joint)",
                          &P::sigma_motion));
  // --- implementation parameters ---
  f.push_back(real("contact_tolerance", "", "distance below which a link and a surface are in contact [m]", 0, kInf,
                   true, ECE_REAL(contact_tolerance)));
  f.push_back(
      real("goal_bias", "", "CERRT/CET/RRTConnect: P(sample = goal) (thesis: 10 %)", 0, 1, false, ECE_REAL(goal_bias)));
  // Sec. 4.3.3: the soft hand's policy was planned without slides (sliding is unreliable
  // with a soft manipulator); CERRT, CET and CEET need slides to reduce uncertainty and keep them.
  f.push_back(choice(
      "slides", "ConCERRT/ConCET: guarded slides among the contact actions (off: guarded moves only)", {"off", "on"},
      [](const P& p) { return p.slides ? 1.0 : 0.0; }, [](P& p, double v) { p.slides = v == 1; }));
  f.push_back(choice(
      "motion_noise",
      "growth of a guarded action's noise along its travel t: distance (t σ², Sec. 3.1) or line (t² σ² / ‖dq‖, the "
      "contingent scenes)",
      {"line", "distance"}, [](const P& p) { return p.noise_per_distance ? 1.0 : 0.0; },
      [](P& p, double v) { p.noise_per_distance = v == 1; }));
  f.push_back(
      real("range", "", "max joint-space length of a CONNECT / SLIDE extension", 0, kInf, true, ECE_REAL(range)));
  f.push_back(real("epsilon_ec", "ε_EC", "wavefront: surfaces within r_s + robot_radius + ε_EC are a sphere's ECs [m]",
                   0, kInf, false, ECE_REAL(epsilon_ec)));
  f.push_back(real("epsilon_position", "ε_position", "STEER stop precision [m] (0: min(δ_step, min_sphere_radius / 2))",
                   0, kInf, false, ECE_REAL(epsilon_position)));
  f.push_back(real("epsilon_angle", "ε_angle", "STEER: ‖n × P̂‖ below this breaks contact (CONNECT)", 0, kInf, false,
                   ECE_REAL(epsilon_angle)));
  f.push_back(real("singularity_threshold", "", "STEER: sqrt(det J Jᵀ) below this is singular (RAND())", 0, kInf, false,
                   ECE_REAL(singularity_threshold)));
  f.push_back(real("orientation_weight", "", "STEER: weight of the orientation error (0: position only)", 0, kInf,
                   false, ECE_REAL(orientation_weight)));
  // Below 1 mm the wavefront would fill the workspace with spheres.
  f.push_back(
      real("min_sphere_radius", "", "smallest wavefront sphere [m]", 1e-3, kInf, false, ECE_REAL(min_sphere_radius)));
  f.push_back(real("robot_radius", "", "wavefront: body clearance around the tool point [m]", 0, kInf, false,
                   ECE_REAL(robot_radius)));
  f.push_back(integer("sphere_samples", "", "wavefront: candidate children per expanded sphere", 4, 10000,
                      ECE_INT(sphere_samples)));
  f.push_back(integer("max_steer_steps", "", "STEER iteration cap", 1, 100000, ECE_INT(max_steer_steps)));
  f.push_back(integer("restart_iterations", "",
                      "CEET: iterations without progress along the sphere sequence before a restart on a new one "
                      "(× the attempt's Luby term; 0: never)",
                      0, 1e9, ECE_INT(restart_iterations)));
  f.push_back(integer("acceptance_runs", "",
                      "most replays of a candidate plan by the sequential acceptance test (undecided there: rejected; "
                      "0: off)",
                      0, 100000, ECE_INT(acceptance_runs)));
  f.push_back(real("acceptance_target", "",
                   "success rate a returned plan must exceed: one at or below it passes with probability ≤ "
                   "acceptance_error (H₀)",
                   0, 1, true, ECE_REAL(acceptance_target)));
  f.push_back(real("acceptance_good", "",
                   "success rate the acceptance test accepts with probability ≥ 1 − acceptance_error (H₁, above "
                   "acceptance_target)",
                   0, 1, true, ECE_REAL(acceptance_good)));
  f.push_back(real("acceptance_error", "", "both error rates of the acceptance test", 0, 0.5, true,
                   ECE_REAL(acceptance_error)));
  f.push_back(real("belief_inflation", "", "sentinel particles at this multiple of the particles' deviation (≤ 1: off)",
                   0, kInf, false, ECE_REAL(belief_inflation)));
  f.push_back(
      real("guard_overshoot", "", "guarded travel margin (× spread)", 0, kInf, false, ECE_REAL(guard_overshoot)));
  f.push_back(integer("threads", "",
                      "threads propagating particles and replaying candidates (the plan does not depend on it)", 1, 2,
                      ECE_INT(threads)));
  return f;
}

#undef ECE_REAL
#undef ECE_INT

}  // namespace

const std::vector<ParamField>& paramFields() {
  static const std::vector<ParamField> fields = makeFields();
  return fields;
}

const ParamField* findParamField(const std::string& name) {
  for (const ParamField& f : paramFields())
    if (f.name == name) return &f;
  return nullptr;
}

std::string paramNames() {
  std::string out;
  for (const ParamField& f : paramFields()) out += (out.empty() ? "" : ", ") + f.name;
  return out;
}

std::string ParamField::bounds() const {
  if (kind == Kind::kChoice) {
    std::string out;
    for (const std::string& c : choices) out += (out.empty() ? "" : " or ") + c;
    return out;
  }
  if (max == kInf) return (min_exclusive ? "> " : ">= ") + formatNumber(min);
  return (min_exclusive ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) + "]";
}

std::string ParamField::problem(double v) const {
  if (std::isnan(v)) return "is NaN";
  if (!std::isfinite(v)) return "is not finite";
  if ((kind == Kind::kInteger || kind == Kind::kChoice) && v != std::floor(v)) return "must be an integer";
  if (kind == Kind::kChoice) {
    if (v < 0 || v >= static_cast<double>(choices.size())) {
      std::string names;
      for (std::size_t i = 0; i < choices.size(); ++i)
        names += (i ? ", " : "") + std::to_string(i) + " (" + choices[i] + ")";
      return "must be one of " + names;
    }
    return {};
  }
  const bool below = min_exclusive ? !(v > min) : !(v >= min);
  if (below || v > max) return "must be " + std::string(max == kInf ? "" : "in ") + bounds();
  return {};
}

std::string ParamField::format(double v) const {
  if (kind == Kind::kChoice) return choices.at(static_cast<std::size_t>(v));
  if (kind == Kind::kInteger) return std::to_string(static_cast<long>(v));
  return formatNumber(v);
}

Status validate(const PlannerParams& params, int dof) {
  for (const ParamField& f : paramFields()) {
    if (f.kind == ParamField::Kind::kJointVector) {
      const Eigen::VectorXd& v = params.*(f.vector);
      if (v.size() != dof) {
        return Status::fail(f.name + " has " + std::to_string(v.size()) + " values, the robot has " +
                            std::to_string(dof) + " joints");
      }
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i]) || v[i] < 0) {
          return Status::fail(f.name + "[" + std::to_string(i) + "] = " + formatNumber(v[i]) +
                              " must be finite and >= 0");
        }
      }
      continue;
    }
    const double v = f.get(params);
    if (auto p = f.problem(v); !p.empty()) return Status::fail(f.name + " = " + formatNumber(v) + " " + p);
  }
  if (params.acceptance_runs > 0 && !(params.acceptance_good > params.acceptance_target)) {
    return Status::fail("acceptance_good = " + formatNumber(params.acceptance_good) +
                        " must be above acceptance_target = " + formatNumber(params.acceptance_target) +
                        " (the sequential test tells the two apart)");
  }
  return Status::ok();
}

}  // namespace ece::planning
