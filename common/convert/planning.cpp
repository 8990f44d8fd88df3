#include "common/convert/planning.hpp"

#include "common/core/file.hpp"
#include "common/core/format.hpp"
#include "common/planning/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace ece::convert {

namespace {

template <class T>
Result<T> fail(std::string why) {
  return Result<T>::fail(std::move(why));
}


// "is NaN" / "is not finite (inf)" for a bad number, "" for a good one.
std::string numberProblem(double v) {
  if (std::isnan(v)) return "is NaN";
  if (!std::isfinite(v)) return v > 0 ? "is not finite (inf)" : "is not finite (-inf)";
  return {};
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Surface name -> surface id (obstacle * 6 + face), as Environment::surfaceName spells them.
std::map<std::string, int> surfaceIds(const robot::Environment& env) {
  std::map<std::string, int> ids;
  for (std::size_t o = 0; o < env.obstacles.size(); ++o) {
    const int base = static_cast<int>(o) * 6;
    if (env.obstacles[o].kind == robot::Obstacle::Kind::kPlane) {
      ids.emplace(env.surfaceName(base + 4), base + 4);  // a plane is its +z face
    } else {
      for (int face = 0; face < 6; ++face) ids.emplace(env.surfaceName(base + face), base + face);
    }
  }
  return ids;
}

// Tool-frame box spanned by the obstacles (a default workspace when no scene gives one).
bool environmentBounds(const robot::Environment& env, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  if (env.obstacles.empty()) return false;
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const robot::Obstacle& o : env.obstacles) {
    const Eigen::Vector3d half = 0.5 * o.size;
    const Eigen::Vector3d r = o.X_WO.linear().cwiseAbs() * half;
    *lo = lo->cwiseMin(o.X_WO.translation() - r);
    *hi = hi->cwiseMax(o.X_WO.translation() + r);
  }
  return true;
}

// ---- parameters ----------------------------------------------------------------------

const char* const kWorkspaceNames[2][3] = {{"workspace_min_x", "workspace_min_y", "workspace_min_z"},
                                           {"workspace_max_x", "workspace_max_y", "workspace_max_z"}};

// "sigma_init[3]" -> ("sigma_init", 3); false when the name has no index.
bool splitIndexed(const std::string& name, std::string* base, long* index) {
  const auto open = name.find('[');
  if (open == std::string::npos || name.back() != ']' || open + 2 >= name.size()) return false;
  const std::string digits = name.substr(open + 1, name.size() - open - 2);
  if (digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  *base = name.substr(0, open);
  *index = std::stol(digits);
  return true;
}

struct ParamState {
  planning::PlanRequest* request;
  int dof;
  bool sigma_motion_set = false;
};

// Applies the wire's parameter list through planning::paramFields(): names checked,
// duplicates rejected, bounds as every other reader applies them, whole-vector sigmas before
// per-joint ones so the result does not depend on the list order.
std::string applyParameters(const std::vector<ece::msg::Parameter>& list, ParamState& st) {
  using Kind = planning::ParamField::Kind;
  planning::PlannerParams& params = st.request->params;
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string f = indexed("parameters", i);
    const std::string& name = list[i].name();
    if (name.empty()) return f + ".name is empty";
    if (auto [it, fresh] = seen.emplace(name, i); !fresh) {
      return f + ".name '" + name + "' duplicates " + indexed("parameters", it->second) + ".name";
    }
    if (const planning::ParamField* pf = planning::findParamField(name); pf && !pf->wire_field.empty()) {
      return f + ".name '" + name + "': set the " + pf->wire_field + " field instead";
    }
    if (auto p = numberProblem(list[i].value()); !p.empty()) return f + ".value " + p + " (" + name + ")";
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string f = indexed("parameters", i);
      const std::string& name = list[i].name();
      const double v = list[i].value();
      std::string base;
      long index = -1;
      const bool has_index = splitIndexed(name, &base, &index);
      const planning::ParamField* pf = planning::findParamField(has_index ? base : name);
      if (pf && pf->kind == Kind::kJointVector) {
        if (has_index != (pass == 1)) continue;
        if (v < 0) return f + ".value = " + formatNumber(v) + " (" + name + ") must be >= 0";
        Eigen::VectorXd& sigma = params.*(pf->vector);
        if (!has_index) {
          sigma = Eigen::VectorXd::Constant(st.dof, v);
        } else {
          if (index >= st.dof) {
            return f + ".name '" + name + "': the robot has " + std::to_string(st.dof) + " joints (0.." +
                   std::to_string(st.dof - 1) + ")";
          }
          // Per-joint entries on a vector nobody set start from zero; a scene's vector for
          // another robot is not silently resized.
          if (sigma.size() == 0) sigma = Eigen::VectorXd::Zero(st.dof);
          if (sigma.size() != st.dof) {
            return f + ".name '" + name + "': " + pf->name + " has " + std::to_string(sigma.size()) +
                   " values, the robot has " + std::to_string(st.dof) + " joints (set " + pf->name + " first)";
          }
          sigma[index] = v;
        }
        if (pf->name == "sigma_motion") st.sigma_motion_set = true;
        continue;
      }
      if (pass == 1) continue;
      bool workspace = false;
      for (int m = 0; m < 2 && !workspace; ++m) {
        for (int axis = 0; axis < 3 && !workspace; ++axis) {
          if (name != kWorkspaceNames[m][axis]) continue;
          (m == 0 ? st.request->workspace_min : st.request->workspace_max)[axis] = v;
          workspace = true;
        }
      }
      if (workspace) continue;
      if (!pf || has_index) {
        return f + ".name '" + name + "' is not a known parameter (known: " + joinNames(planParameterNames()) + ")";
      }
      if (auto e = pf->problem(v); !e.empty()) return f + ".value = " + formatNumber(v) + " (" + name + ") " + e;
      pf->set(params, v);
    }
  }
  return {};
}

bool validSceneName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name.find('\0') == std::string::npos;
}

std::vector<std::string> sceneNames(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (fs::exists(it->path() / "problem.yaml", ec)) names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// ---- configurations -------------------------------------------------------------------

ece::msg::Configuration toConfigurationMsg(const Eigen::VectorXd& q) {
  ece::msg::Configuration m;
  m.q().assign(q.data(), q.data() + q.size());
  return m;
}

Result<Eigen::VectorXd> fromMsg(const ece::msg::Configuration& msg, int dof, const std::string& field) {
  if (dof >= 0 && msg.q().size() != static_cast<std::size_t>(dof)) {
    return fail<Eigen::VectorXd>(field + ".q has " + std::to_string(msg.q().size()) + " values, the robot has " +
                                 std::to_string(dof) + " joints");
  }
  for (std::size_t i = 0; i < msg.q().size(); ++i) {
    if (auto p = numberProblem(msg.q()[i]); !p.empty())
      return fail<Eigen::VectorXd>(indexed(field + ".q", i) + " " + p);
  }
  return Result<Eigen::VectorXd>::ok(
      Eigen::Map<const Eigen::VectorXd>(msg.q().data(), static_cast<Eigen::Index>(msg.q().size())));
}

// ---- contact states -------------------------------------------------------------------

ece::msg::ContactState toMsg(const robot::ContactState& contact, const robot::RobotModel& model,
                             const robot::Environment& env) {
  ece::msg::ContactState m;
  for (const robot::Contact& c : contact.contacts) {
    ece::msg::Contact mc;
    mc.robot_link(model.links()[static_cast<std::size_t>(c.link)].name);
    mc.surface(env.surfaceName(c.surface));
    mc.normal(toMsg(Eigen::Vector3d(c.normal_W)));
    m.contacts().push_back(std::move(mc));
  }
  return m;
}

Result<robot::ContactState> fromMsg(const ece::msg::ContactState& msg, const robot::RobotModel& model,
                                    const robot::Environment& env, const std::string& field) {
  using R = Result<robot::ContactState>;
  const std::map<std::string, int> surfaces = surfaceIds(env);
  robot::ContactState out;
  for (std::size_t i = 0; i < msg.contacts().size(); ++i) {
    const ece::msg::Contact& mc = msg.contacts()[i];
    const std::string f = indexed(field + ".contacts", i);
    robot::Contact c;
    c.link = model.linkIndex(mc.robot_link());
    if (c.link < 0) return R::fail(f + ".robot_link '" + mc.robot_link() + "' is not a link of the robot");
    const auto s = surfaces.find(mc.surface());
    if (s == surfaces.end()) return R::fail(f + ".surface '" + mc.surface() + "' is not a surface of the environment");
    c.surface = s->second;
    auto n = fromMsg(mc.normal(), f + ".normal");
    if (!n) return R::fail(n.error());
    c.normal_W = env.surfaceNormal(c.surface);
    if ((*n - c.normal_W).norm() > 1e-3) {
      return R::fail(f + ".normal (" + formatNumber((*n)[0]) + ", " + formatNumber((*n)[1]) + ", " +
                     formatNumber((*n)[2]) + ") is not the outward normal of '" + mc.surface() + "' (" +
                     formatNumber(c.normal_W[0]) + ", " + formatNumber(c.normal_W[1]) + ", " +
                     formatNumber(c.normal_W[2]) + ")");
    }
    for (const robot::Contact& prev : out.contacts) {
      if (prev.link == c.link && prev.surface == c.surface) {
        return R::fail(f + ": (" + mc.robot_link() + ", " + mc.surface() + ") is listed twice");
      }
    }
    out.contacts.push_back(c);
  }
  std::sort(out.contacts.begin(), out.contacts.end());  // the domain's canonical order
  return R::ok(std::move(out));
}

ece::msg::ContactState toMsg(const robot::NamedContacts& contacts) {
  ece::msg::ContactState m;
  for (const robot::NamedContact& c : contacts) {
    ece::msg::Contact mc;
    mc.robot_link(c.robot_link);
    mc.surface(c.surface);
    mc.normal(toMsg(c.normal_W));
    m.contacts().push_back(std::move(mc));
  }
  return m;
}

Result<robot::NamedContacts> fromMsg(const ece::msg::ContactState& msg, const std::string& field) {
  using R = Result<robot::NamedContacts>;
  robot::NamedContacts out;
  for (std::size_t i = 0; i < msg.contacts().size(); ++i) {
    const ece::msg::Contact& mc = msg.contacts()[i];
    const std::string f = indexed(field + ".contacts", i);
    if (mc.robot_link().empty()) return R::fail(f + ".robot_link is empty");
    if (mc.surface().empty()) return R::fail(f + ".surface is empty");
    auto n = fromMsg(mc.normal(), f + ".normal");
    if (!n) return R::fail(n.error());
    out.push_back({mc.robot_link(), mc.surface(), *n});
  }
  return R::ok(std::move(out));
}

// ---- beliefs --------------------------------------------------------------------------

namespace {

ece::msg::Belief beliefMsg(const std::vector<Eigen::VectorXd>& particles, const Eigen::VectorXd& mean,
                           const Eigen::MatrixXd& covariance, double sqrt_trace, const robot::ContactState& contact,
                           const robot::RobotModel& model, const robot::Environment& env) {
  ece::msg::Belief m;
  for (const Eigen::VectorXd& p : particles) m.particles().push_back(toConfigurationMsg(p));
  m.mean(toConfigurationMsg(mean));
  for (Eigen::Index r = 0; r < covariance.rows(); ++r) {
    for (Eigen::Index c = 0; c < covariance.cols(); ++c) m.covariance().push_back(covariance(r, c));
  }
  m.sqrt_trace(sqrt_trace);
  m.contact_state(toMsg(contact, model, env));
  return m;
}

// The checked content of a wire belief, before it becomes a domain Belief or PolicyNode.
struct BeliefParts {
  std::vector<Eigen::VectorXd> particles;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  double sqrt_trace = 0;
  robot::ContactState contact;
};

Result<BeliefParts> beliefParts(const ece::msg::Belief& msg, const robot::RobotModel& model,
                                const robot::Environment& env, const std::string& field) {
  using R = Result<BeliefParts>;
  const int dof = model.dof();
  BeliefParts b;
  if (msg.particles().empty()) return R::fail(field + ".particles is empty");
  for (std::size_t i = 0; i < msg.particles().size(); ++i) {
    auto q = fromMsg(msg.particles()[i], dof, indexed(field + ".particles", i));
    if (!q) return R::fail(q.error());
    b.particles.push_back(std::move(*q));
  }
  auto mean = fromMsg(msg.mean(), dof, field + ".mean");
  if (!mean) return R::fail(mean.error());
  b.mean = std::move(*mean);
  const std::size_t n = static_cast<std::size_t>(dof) * static_cast<std::size_t>(dof);
  if (msg.covariance().size() != n) {
    return R::fail(field + ".covariance has " + std::to_string(msg.covariance().size()) + " values, DOF x DOF = " +
                   std::to_string(dof) + " x " + std::to_string(dof) + " needs " + std::to_string(n));
  }
  b.covariance.resize(dof, dof);
  for (std::size_t i = 0; i < n; ++i) {
    if (auto p = numberProblem(msg.covariance()[i]); !p.empty())
      return R::fail(indexed(field + ".covariance", i) + " " + p);
    b.covariance(static_cast<Eigen::Index>(i) / dof, static_cast<Eigen::Index>(i) % dof) = msg.covariance()[i];
  }
  if (auto p = numberProblem(msg.sqrt_trace()); !p.empty()) return R::fail(field + ".sqrt_trace " + p);
  if (msg.sqrt_trace() < 0) return R::fail(field + ".sqrt_trace = " + formatNumber(msg.sqrt_trace()) + " is negative");
  b.sqrt_trace = msg.sqrt_trace();
  auto contact = fromMsg(msg.contact_state(), model, env, field + ".contact_state");
  if (!contact) return R::fail(contact.error());
  b.contact = std::move(*contact);
  return R::ok(std::move(b));
}

}  // namespace

ece::msg::Belief toMsg(const belief::Belief& b, const robot::RobotModel& model, const robot::Environment& env) {
  return beliefMsg(b.particles(), b.mean(), b.covariance(), b.sqrtTrace(), b.contact(), model, env);
}

ece::msg::Belief toBeliefMsg(const policy::PolicyNode& n, const robot::RobotModel& model,
                             const robot::Environment& env) {
  return beliefMsg(n.particles, n.mean, n.covariance, n.sqrt_trace, n.contact, model, env);
}

Result<belief::Belief> fromMsg(const ece::msg::Belief& msg, const robot::RobotModel& model,
                               const robot::Environment& env, const std::string& field) {
  auto parts = beliefParts(msg, model, env, field);
  if (!parts) return fail<belief::Belief>(parts.error());
  return Result<belief::Belief>::ok(belief::Belief(std::move(parts->particles), std::move(parts->contact)));
}

// ---- policies -------------------------------------------------------------------------

ece::msg::ContactSensing toMsg(const policy::SensorModel& s) {
  ece::msg::ContactSensing m;
  m.model(policy::toString(s.kind));
  for (const auto& [link, patch] : s.patches) {
    ece::msg::SensorPatch p;
    p.link(link);
    p.patch(patch);
    m.patches().push_back(std::move(p));
  }
  m.normal_tolerance(s.normal_tolerance_deg);
  return m;
}

Result<policy::SensorModel> fromMsg(const ece::msg::ContactSensing& msg, const std::string& field) {
  using R = Result<policy::SensorModel>;
  policy::SensorModel s;
  if (!msg.model().empty() && !policy::sensorKindFromString(msg.model(), &s.kind))
    return R::fail(field + ".model = '" + msg.model() + "' is not a sensor model (contact_state, tactile or force)");
  for (std::size_t i = 0; i < msg.patches().size(); ++i) {
    const auto& p = msg.patches()[i];
    const std::string f = field + ".patches[" + std::to_string(i) + "]";
    if (p.link().empty() || p.patch().empty()) return R::fail(f + " has an empty link or patch name");
    if (!s.patches.emplace(p.link(), p.patch()).second) return R::fail(f + ": link '" + p.link() + "' is listed twice");
  }
  if (msg.normal_tolerance() != 0.0) {
    if (auto pr = numberProblem(msg.normal_tolerance()); !pr.empty()) return R::fail(field + ".normal_tolerance " + pr);
    s.normal_tolerance_deg = msg.normal_tolerance();
  }
  if (auto st = s.check(); !st) return R::fail(field + ": " + st.error());
  return R::ok(std::move(s));
}

ece::msg::ActionType toMsg(policy::ActionType type) {
  switch (type) {
    case policy::ActionType::kConnect: return ece::msg::ACTION_CONNECT;
    case policy::ActionType::kGuardedMove: return ece::msg::ACTION_GUARDED_MOVE;
    case policy::ActionType::kSlide: return ece::msg::ACTION_SLIDE;
    case policy::ActionType::kGuardedSlide: return ece::msg::ACTION_GUARDED_SLIDE;
  }
  return ece::msg::ACTION_CONNECT;
}

Result<policy::ActionType> fromMsg(ece::msg::ActionType type, const std::string& field) {
  using R = Result<policy::ActionType>;
  switch (type) {
    case ece::msg::ACTION_CONNECT: return R::ok(policy::ActionType::kConnect);
    case ece::msg::ACTION_GUARDED_MOVE: return R::ok(policy::ActionType::kGuardedMove);
    case ece::msg::ACTION_SLIDE: return R::ok(policy::ActionType::kSlide);
    case ece::msg::ACTION_GUARDED_SLIDE: return R::ok(policy::ActionType::kGuardedSlide);
  }
  return R::fail(field + " = " + std::to_string(static_cast<std::uint32_t>(type)) +
                 " is not a known ActionType (0..3)");
}

ece::msg::Policy toMsg(const policy::Policy& p, const robot::RobotModel& model, const robot::Environment& env,
                       const std::string& planner) {
  ece::msg::Policy m;
  m.header().frame_id(model.links().empty() ? "" : model.links().front().name);
  m.planner(planner);
  m.joint_names(model.jointNames());
  m.root(0);
  for (std::size_t i = 0; i < p.nodes().size(); ++i) {
    ece::msg::PolicyNode n;
    n.id(static_cast<std::uint32_t>(i));
    n.belief(toBeliefMsg(p.nodes()[i], model, env));
    n.is_goal(p.nodes()[i].is_goal);
    n.unsolved(p.nodes()[i].unsolved);
    m.nodes().push_back(std::move(n));
  }
  m.sensing(toMsg(p.sensing));
  bool contingent = false;
  for (const policy::PolicyEdge& e : p.edges()) contingent = contingent || e.action.contingent;
  m.contingent(contingent);
  m.success_probability(policy::successProbability(p));
  for (const policy::PolicyEdge& e : p.edges()) {
    ece::msg::PolicyEdge me;
    me.from_node(static_cast<std::uint32_t>(e.from));
    me.to_node(static_cast<std::uint32_t>(e.to));
    me.action(toMsg(e.action.type));
    me.target(toConfigurationMsg(e.action.q_target));
    me.expected_contact(toMsg(e.observation, model, env));
    me.probability(e.probability);
    m.edges().push_back(std::move(me));
  }
  return m;
}

Result<policy::Policy> fromMsg(const ece::msg::Policy& msg, const robot::RobotModel& model,
                               const robot::Environment& env) {
  using R = Result<policy::Policy>;
  const auto joints = model.jointNames();
  if (msg.joint_names() != joints) {
    return R::fail("joint_names [" + joinNames(msg.joint_names()) + "] are not the robot's joints [" +
                   joinNames(joints) + "]");
  }
  const std::size_t n_nodes = msg.nodes().size();
  if (n_nodes > 0 && msg.root() != 0) {
    return R::fail("root = " + std::to_string(msg.root()) + ": the policy must start at node 0");
  }
  policy::Policy out;
  for (std::size_t i = 0; i < n_nodes; ++i) {
    const ece::msg::PolicyNode& mn = msg.nodes()[i];
    const std::string f = indexed("nodes", i);
    if (mn.id() != i) return R::fail(f + ".id = " + std::to_string(mn.id()) + " is not its index " + std::to_string(i));
    auto parts = beliefParts(mn.belief(), model, env, f + ".belief");
    if (!parts) return R::fail(parts.error());
    policy::PolicyNode node;
    node.particles = std::move(parts->particles);
    node.mean = std::move(parts->mean);
    node.covariance = std::move(parts->covariance);
    node.sqrt_trace = parts->sqrt_trace;
    node.contact = std::move(parts->contact);
    node.is_goal = mn.is_goal();
    node.unsolved = mn.unsolved();
    out.addNode(std::move(node));
  }
  auto sensing = fromMsg(msg.sensing(), "sensing");
  if (!sensing) return R::fail(sensing.error());
  out.sensing = std::move(*sensing);
  // Structure first, on the names the wire carries (the rules the executor checks too).
  std::vector<policy::GraphNode> graph_nodes;
  for (const auto& mn : msg.nodes()) graph_nodes.push_back({mn.is_goal(), mn.unsolved()});
  std::vector<policy::GraphEdge> graph_edges;
  for (std::size_t i = 0; i < msg.edges().size(); ++i) {
    const ece::msg::PolicyEdge& me = msg.edges()[i];
    const std::string f = indexed("edges", i);
    for (const auto& [name, id] : {std::pair{"from_node", me.from_node()}, std::pair{"to_node", me.to_node()}}) {
      if (id >= n_nodes) {
        return R::fail(f + "." + name + " = " + std::to_string(id) + " refers to a missing node (policy has " +
                       std::to_string(n_nodes) + " nodes)");
      }
    }
    policy::GraphEdge g;
    g.from = static_cast<int>(me.from_node());
    g.to = static_cast<int>(me.to_node());
    auto type = fromMsg(me.action(), f + ".action");
    if (!type) return R::fail(type.error());
    g.type = *type;
    auto target = fromMsg(me.target(), model.dof(), f + ".target");
    if (!target) return R::fail(target.error());
    g.target = std::move(*target);
    auto named = fromMsg(me.expected_contact(), f + ".expected_contact");
    if (!named) return R::fail(named.error());
    g.observation = std::move(*named);
    g.probability = me.probability();
    graph_edges.push_back(std::move(g));
  }
  if (auto st = policy::checkPolicyGraph(graph_nodes, graph_edges, out.sensing, ""); !st) return R::fail(st);
  for (std::size_t i = 0; i < msg.edges().size(); ++i) {
    const ece::msg::PolicyEdge& me = msg.edges()[i];
    policy::PolicyEdge e;
    e.from = graph_edges[i].from;
    e.to = graph_edges[i].to;
    e.action.type = graph_edges[i].type;
    e.action.q_target = graph_edges[i].target;
    e.action.dq = e.action.q_target - out.nodes()[static_cast<std::size_t>(e.from)].mean;
    e.action.contingent = msg.contingent();
    auto observation = fromMsg(me.expected_contact(), model, env, indexed("edges", i) + ".expected_contact");
    if (!observation) return R::fail(observation.error());
    e.observation = std::move(*observation);
    e.probability = me.probability();
    out.addEdge(std::move(e));
  }
  return R::ok(std::move(out));
}

// ---- environment ----------------------------------------------------------------------

std::vector<ece::msg::Surface> toSurfaceMsgs(const robot::Environment& env) {
  std::vector<ece::msg::Surface> out;
  for (const robot::Obstacle& o : env.obstacles) {
    ece::msg::Surface s;
    s.name(o.name);
    s.box().pose(toMsg(o.X_WO));
    const bool plane = o.kind == robot::Obstacle::Kind::kPlane;
    s.box().half_extents(toMsg(Eigen::Vector3d(0.5 * o.size[0], 0.5 * o.size[1], plane ? 0.0 : 0.5 * o.size[2])));
    out.push_back(std::move(s));
  }
  return out;
}

Result<robot::Environment> environmentFromMsg(const std::vector<ece::msg::Surface>& surfaces,
                                              const std::string& field) {
  using R = Result<robot::Environment>;
  robot::Environment env;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ece::msg::Surface& s = surfaces[i];
    const std::string f = indexed(field, i);
    if (s.name().empty()) return R::fail(f + ".name is empty");
    if (s.name().find('/') != std::string::npos) {
      return R::fail(f + ".name '" + s.name() + "' contains '/' (reserved for box faces, e.g. 'table/+z')");
    }
    if (auto [it, fresh] = names.emplace(s.name(), i); !fresh) {
      return R::fail(f + ".name '" + s.name() + "' duplicates " + indexed(field, it->second) + ".name");
    }
    auto box = fromMsg(s.box(), f + ".box");
    if (!box) return R::fail(box.error());
    const ece::msg::Vector3& h = s.box().half_extents();
    if (!(h.x() > 0 && h.y() > 0)) return R::fail(f + ".box.half_extents: x and y must be positive");
    robot::Obstacle o;
    o.name = s.name();
    o.kind = h.z() > 0 ? robot::Obstacle::Kind::kBox : robot::Obstacle::Kind::kPlane;
    auto pose = fromMsg(s.box().pose(), f + ".box.pose");
    if (!pose) return R::fail(pose.error());
    o.X_WO = *pose;
    o.size = Eigen::Vector3d(2 * h.x(), 2 * h.y(), 2 * h.z());
    env.obstacles.push_back(std::move(o));
  }
  return R::ok(std::move(env));
}

// ---- plan request ---------------------------------------------------------------------

std::vector<std::string> planParameterNames() {
  std::vector<std::string> names;
  for (const planning::ParamField& f : planning::paramFields()) {
    if (!f.wire_field.empty()) continue;
    names.push_back(f.name);
    if (f.kind == planning::ParamField::Kind::kJointVector) names.push_back(f.name + "[i]");
  }
  for (const auto& row : kWorkspaceNames)
    for (const char* s : row) names.push_back(s);
  return names;
}

ece::msg::PlanRequest toMsg(const planning::PlanRequest& r) {
  ece::msg::PlanRequest m;
  std::string urdf = r.robot_urdf;
  if (urdf.empty() && !r.robot_urdf_path.empty()) {
    // An unreadable file leaves robot_urdf empty, which the motion planner rejects.
    if (auto text = readFile(r.robot_urdf_path)) urdf = std::move(*text);
  }
  m.robot_urdf(urdf);
  m.sensing_links(r.sensing_links);
  m.sensing(toMsg(r.sensing));
  m.tool_frame(r.tool_link);
  m.surfaces(toSurfaceMsgs(r.environment));
  m.start(toConfigurationMsg(r.q_start));
  m.goal(toConfigurationMsg(r.q_goal));
  const planning::PlannerParams& p = r.params;
  m.sigma_init(p.sigma_init.size() > 0 ? p.sigma_init[0] : 0.0);
  m.particles(p.particles > 0 ? static_cast<std::uint32_t>(p.particles) : 0u);
  m.goal_tolerance(p.epsilon_goal);
  m.planner(r.planner);
  auto add = [&m](const std::string& name, double value) {
    ece::msg::Parameter par;
    par.name(name);
    par.value(value);
    m.parameters().push_back(std::move(par));
  };
  // Every parameter explicit, so that the server's defaults do not matter.
  for (const planning::ParamField& f : planning::paramFields()) {
    if (!f.wire_field.empty()) continue;
    if (f.kind == planning::ParamField::Kind::kJointVector) {
      const Eigen::VectorXd& v = p.*(f.vector);
      for (Eigen::Index i = 0; i < v.size(); ++i) add(f.name + "[" + std::to_string(i) + "]", v[i]);
    } else {
      add(f.name, f.get(p));
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    add(kWorkspaceNames[0][axis], r.workspace_min[axis]);
    add(kWorkspaceNames[1][axis], r.workspace_max[axis]);
  }
  m.time_limit(r.time_limit_s);
  m.seed(r.seed);
  return m;
}

Result<planning::PlanRequest> fromMsg(const ece::msg::PlanRequest& msg, const std::string& scenes_dir,
                                      const planning::RequestLimits& limits) {
  using R = Result<planning::PlanRequest>;
  namespace fs = std::filesystem;

  // What only the wire can get wrong; the request's content is makePlanningProblem's to
  // check (once, in planMotion). Cheap checks first: a bad request is answered before any
  // file is read.
  if (auto p = numberProblem(msg.time_limit()); !p.empty()) return R::fail("time_limit " + p);
  if (msg.particles() > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
    return R::fail("particles = " + std::to_string(msg.particles()) + " is too large");
  }
  if (auto p = numberProblem(msg.sigma_init()); !p.empty()) return R::fail("sigma_init " + p);
  if (msg.sigma_init() < 0) return R::fail("sigma_init = " + formatNumber(msg.sigma_init()) + " must be >= 0");
  if (auto p = numberProblem(msg.goal_tolerance()); !p.empty()) return R::fail("goal_tolerance " + p);
  if (msg.goal_tolerance() < 0)
    return R::fail("goal_tolerance = " + formatNumber(msg.goal_tolerance()) + " must be >= 0");
  const bool has_scene = !msg.scene().empty();
  if (!has_scene && msg.robot_urdf().empty()) return R::fail("robot_urdf is empty and no scene is named");
  if (msg.robot_urdf().size() > limits.max_urdf_bytes) {
    return R::fail("robot_urdf is " + std::to_string(msg.robot_urdf().size()) +
                   " bytes, more than max_urdf_bytes = " + std::to_string(limits.max_urdf_bytes));
  }
  if (has_scene && !msg.surfaces().empty()) {
    return R::fail("surfaces has " + std::to_string(msg.surfaces().size()) + " entries, but scene '" + msg.scene() +
                   "' brings its own environment (send one or the other)");
  }

  planning::PlanRequest req;
  if (has_scene) {
    if (!validSceneName(msg.scene())) return R::fail("scene '" + msg.scene() + "' is not a scene name (a folder name)");
    if (scenes_dir.empty()) return R::fail("scene '" + msg.scene() + "': this service has no scenes directory");
    const fs::path dir = fs::path(scenes_dir) / msg.scene();
    std::error_code ec;
    if (!fs::exists(dir / "problem.yaml", ec)) {
      return R::fail("scene '" + msg.scene() + "' is not known (known: " + joinNames(sceneNames(scenes_dir)) + ")");
    }
    auto scene = planning::loadScene(dir.string());
    if (!scene) return R::fail("scene '" + msg.scene() + "': " + scene.error());
    req = std::move(scene->request);
  } else {
    auto env = environmentFromMsg(msg.surfaces());
    if (!env) return R::fail(env.error());
    req.environment = std::move(*env);
    Eigen::Vector3d lo, hi;
    if (environmentBounds(req.environment, &lo, &hi)) {
      req.workspace_min = lo;
      req.workspace_max = hi;
    }
  }

  // The robot is parsed here, once: the parameters need its joint count, and the request
  // carries the model on to makePlanningProblem.
  const std::string robot_field = msg.robot_urdf().empty() ? "scene '" + msg.scene() + "' robot" : "robot_urdf";
  try {
    if (!msg.robot_urdf().empty()) {
      req.robot_urdf = msg.robot_urdf();
      req.robot_urdf_path.clear();
      req.robot =
          std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfString(req.robot_urdf, limits.urdf()));
    } else {
      req.robot = std::make_shared<const robot::RobotModel>(
          robot::RobotModel::fromUrdfFile(req.robot_urdf_path, limits.urdf()));
    }
  } catch (const std::exception& e) {
    return R::fail(robot_field + " does not load: " + e.what());
  }
  const int dof = req.robot->dof();
  if (dof == 0) return R::fail(robot_field + " has no movable joints");

  if (!msg.tool_frame().empty()) req.tool_link = msg.tool_frame();
  if (!msg.sensing_links().empty()) req.sensing_links = msg.sensing_links();
  if (!msg.sensing().model().empty()) {
    auto sensing = fromMsg(msg.sensing(), "sensing");
    if (!sensing) return R::fail(sensing.error());
    req.sensing = std::move(*sensing);
  } else if (!msg.sensing().patches().empty()) {
    return R::fail("sensing.patches are given but sensing.model is empty");
  }

  // start / goal: the wire's, or the scene's when the wire leaves them empty.
  for (const auto& [name, wire, q] :
       {std::tuple{"start", &msg.start(), &req.q_start}, std::tuple{"goal", &msg.goal(), &req.q_goal}}) {
    const std::string field = name;
    if (!wire->q().empty() || !has_scene) {
      if (wire->q().empty()) return R::fail(field + ".q is empty");
      auto v = fromMsg(*wire, dof, field);
      if (!v) return R::fail(v.error());
      *q = std::move(*v);
    }
  }

  planning::PlannerParams& params = req.params;
  params.particles = static_cast<int>(msg.particles());
  if (msg.goal_tolerance() > 0) params.epsilon_goal = msg.goal_tolerance();
  if (msg.sigma_init() > 0 || !has_scene) params.sigma_init = Eigen::VectorXd::Constant(dof, msg.sigma_init());
  ParamState st{&req, dof};
  st.sigma_motion_set = has_scene;
  if (auto e = applyParameters(msg.parameters(), st); !e.empty()) return R::fail(e);
  if (!st.sigma_motion_set) return R::fail("parameters: sigma_motion is not set (no scene provides it)");
  // Every belief the planner allocates holds particles x dof numbers.
  if (static_cast<long>(params.particles) * dof > limits.max_belief_values) {
    return R::fail("particles x dof = " + std::to_string(params.particles) + " x " + std::to_string(dof) + " = " +
                   std::to_string(static_cast<long>(params.particles) * dof) +
                   ", more than max_belief_values = " + std::to_string(limits.max_belief_values));
  }

  req.planner = msg.planner();
  req.time_limit_s = msg.time_limit();
  req.seed = msg.seed();
  return R::ok(std::move(req));
}

// ---- plan result ----------------------------------------------------------------------

ece::msg::PlanResult toMsg(const planning::PlanResult& result, const planning::PlanRequest& request,
                           const robot::RobotModel& model) {
  ece::msg::PlanResult m;
  switch (result.status) {
    case planning::PlanResult::Status::kSolved:
      m.success(true);
      m.policy(toMsg(result.policy, model, request.environment, request.planner));
      break;
    case planning::PlanResult::Status::kBadRequest: m = failedPlanResultMsg("invalid request: " + result.error); break;
    case planning::PlanResult::Status::kNotSolved:
      m = failedPlanResultMsg("no solution: " + (result.error.empty() ? std::string("planner gave up") : result.error) +
                              " (" + request.planner + ", " + formatNumber(result.time_s) + " s)");
      break;
  }
  m.planning_time(result.time_s);
  m.collision_checks(result.stats.collision_checks);
  m.tree_nodes(static_cast<std::uint32_t>(
      std::clamp<long>(result.stats.nodes, 0, static_cast<long>(std::numeric_limits<std::uint32_t>::max()))));
  return m;
}

ece::msg::PlanResult failedPlanResultMsg(const std::string& error) {
  ece::msg::PlanResult m;
  m.success(false);
  m.error(error);
  return m;
}

namespace {

// Worst-case CDR sizes (XCDR1): a sequence or string length is 4 bytes, doubles align to 8.
constexpr std::size_t kLength = 4;
constexpr std::size_t kAlign = 7;  // at most 7 padding bytes before an 8-byte value

std::size_t stringBytes(std::size_t chars) { return kLength + chars + 1 + 3; }
std::size_t doublesBytes(std::size_t n) { return kLength + kAlign + 8 * n; }

std::size_t contactStateBytes(const robot::ContactState& contact, const robot::RobotModel& model,
                              const robot::Environment& env) {
  std::size_t bytes = kLength;
  for (const robot::Contact& c : contact.contacts) {
    bytes += stringBytes(model.links()[static_cast<std::size_t>(c.link)].name.size()) +
             stringBytes(env.surfaceName(c.surface).size()) + kAlign + 3 * 8;
  }
  return bytes;
}

}  // namespace

std::size_t estimatePlanResultBytes(const planning::PlanResult& result, const planning::PlanRequest& request,
                                    const robot::RobotModel& model) {
  std::size_t bytes = 512 + stringBytes(result.error.size() + 64);  // id, header, numbers, the error's prefix
  if (!result.solved()) return bytes;
  const std::size_t dof = static_cast<std::size_t>(model.dof());
  bytes += stringBytes(model.links().empty() ? 0 : model.links()[0].name.size()) + stringBytes(request.planner.size());
  bytes += kLength;
  for (const std::string& name : model.jointNames()) bytes += stringBytes(name.size());
  bytes += 3 * kLength;  // root, nodes, edges
  for (const policy::PolicyNode& n : result.policy.nodes()) {
    bytes += 4 + kLength + n.particles.size() * doublesBytes(dof) + doublesBytes(dof) + doublesBytes(dof * dof) +
             kAlign + 8 + contactStateBytes(n.contact, model, request.environment) + 2;
  }
  for (const policy::PolicyEdge& e : result.policy.edges()) {
    bytes += 3 * 4 + doublesBytes(dof) + contactStateBytes(e.observation, model, request.environment) + kAlign + 8;
  }
  // sensing (model name, patches, tolerance), contingent, success_probability
  bytes += stringBytes(16) + kLength + kAlign + 8 + 1 + kAlign + 8;
  for (const auto& [link, patch] : result.policy.sensing.patches) bytes += stringBytes(link.size()) + stringBytes(patch.size());
  return bytes;
}

}  // namespace ece::convert
