// CONVERT(pi) of Alg. 8: a symbolic strategy becomes a hybrid automaton (Sec. 6.1.2
// phases approach / slide / grasp, Sec. 6.1.3 parameters, Sec. 7.2.3 safety switches,
// Sec. 7.2.4 control sets).
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace ece::grasp {

namespace {

constexpr double kDeg = M_PI / 180.0;

const EceNode* node(const EceGraph& g, const std::string& id) {
  const auto i = g.find(id);
  return i ? &g.nodes[*i] : nullptr;
}

double supportAlong(const OrientedBox& b, const Eigen::Vector3d& dir) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) s += std::abs(dir.dot(b.X_WB.linear().col(k))) * b.half_extents_m[k];
  return s;
}

int wrapDeg(int deg) { return ((deg % 360) + 360) % 360; }

int circularDistance(int a, int b) {
  const int d = std::abs(wrapDeg(a) - wrapDeg(b));
  return std::min(d, 360 - d);
}

Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = R;
  X.topRightCorner<3, 1>() = p;
  return X;
}

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

Eigen::MatrixXd wrench(const Eigen::Vector3d& f, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  return column({f.x(), f.y(), f.z(), t.x(), t.y(), t.z()});
}

}  // namespace

GeometryIndex::GeometryIndex(const EceGraph& graph) : walls_of(graph.nodes.size(), 0) {
  by_id.reserve(graph.nodes.size());
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) by_id.emplace(graph.nodes[i].id, i);
  for (const EceEdge& e : graph.edges) {
    if (graph.nodes[e.to].kind == EcKind::kWall) ++walls_of[e.from];
  }
}

StrategyGeometry computeGeometry(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                                 const HardwareConfig& hw, const GeometryIndex* index) {
  const StrategyParams& sp = hw.strategy;
  StrategyGeometry g;
  const auto lookup = [&](const std::string& id) -> const EceNode* {
    if (!index) return node(graph, id);
    const auto it = index->by_id.find(id);
    return it == index->by_id.end() ? nullptr : &graph.nodes[it->second];
  };
  const EceNode* target = lookup(strategy.target_node);
  const EceNode* ec = lookup(strategy.ec_node);
  const EceNode* surface = lookup(strategy.surface_node);
  if (!target || !ec) return g;  // enumerate() only produces strategies over existing nodes

  const Eigen::Vector3d c_t = target->X_WN.translation();
  g.up_W = surface ? Eigen::Vector3d(surface->X_WN.linear().col(2)) : Eigen::Vector3d::UnitZ();
  const double h_t = supportAlong(target->hand_region, g.up_W);
  const Eigen::Vector3d o_S =
      surface ? Eigen::Vector3d(surface->X_WN.translation()) : Eigen::Vector3d(c_t - g.up_W * h_t);
  const auto horizontal = [&](const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
    const Eigen::Vector3d h = v - g.up_W * g.up_W.dot(v);
    if (h.norm() > 1e-9) return Eigen::Vector3d(h.normalized());
    const Eigen::Vector3d f = fallback - g.up_W * g.up_W.dot(fallback);
    return Eigen::Vector3d(f.norm() > 1e-9 ? f.normalized() : g.up_W.unitOrthogonal());
  };
  const auto onSurface = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(p - g.up_W * (p - o_S).dot(g.up_W)); };
  const bool pushed = strategy.usesConnectPile();
  const Eigen::Vector3d o_E = ec->X_WN.translation();
  const Eigen::Vector3d n_E = ec->X_WN.linear().col(2);
  const Eigen::Vector3d x_t = target->X_WN.linear().col(0);

  // Direction of motion d (horizontal).
  Eigen::Vector3d d;
  switch (strategy.kind) {
    case StrategyKind::kWall:
      d = horizontal(-n_E, o_E - c_t);  // into the wall: alpha is measured from its normal
      break;
    case StrategyKind::kCorner:
      // Along the interior bisector (Sec. 6.1.4). A pile pushed into the corner by
      // ConnectPile travels on the line pile -> corner; the grasp keeps that line.
      d = pushed ? horizontal(o_E - c_t, -n_E) : horizontal(-n_E, o_E - c_t);
      break;
    case StrategyKind::kPileAlone:
    case StrategyKind::kSurface:
      d = horizontal(x_t, Eigen::Vector3d::UnitX());  // the target frame's x: perception's approach direction
      break;
    case StrategyKind::kEdge:
      d = horizontal(o_E - c_t, x_t);  // push towards the edge
      break;
  }
  if (strategy.kind == StrategyKind::kWall || strategy.kind == StrategyKind::kCorner) {
    d = Eigen::AngleAxisd(request.alpha_deg * kDeg, g.up_W) * d;
  }

  // Hand yaw = direction of the fingers (d turned by beta), snapped to the ECE's R
  // (R_ec intersected with R_target where both are given; Eq. 6.2's orientation sets).
  const Eigen::Vector3d f0 = Eigen::AngleAxisd(request.beta_deg * kDeg, g.up_W) * d;
  const int desired = wrapDeg(static_cast<int>(std::lround(std::atan2(f0.y(), f0.x()) / kDeg)));
  std::vector<int> allowed = ec->orientations_deg;
  if (ec != target && !target->orientations_deg.empty()) {
    std::vector<int> both;
    std::set_intersection(allowed.begin(), allowed.end(), target->orientations_deg.begin(),
                          target->orientations_deg.end(), std::back_inserter(both));
    if (!both.empty()) allowed = std::move(both);
  }
  g.hand_yaw_deg = desired;
  if (!allowed.empty()) {
    g.hand_yaw_deg = *std::min_element(allowed.begin(), allowed.end(), [&](int a, int b) {
      return circularDistance(a, desired) < circularDistance(b, desired);
    });
  }
  if (g.hand_yaw_deg != desired) {  // the snapped fingers carry the motion with them
    const double yaw = g.hand_yaw_deg * kDeg - request.beta_deg * kDeg;
    d = horizontal(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0), d);
  }
  g.slide_dir_W = d;
  const Eigen::Vector3d fingers = Eigen::AngleAxisd(request.beta_deg * kDeg, g.up_W) * d;

  // Sec. 6.2.3 raised theta from 15 to 30 deg in the bin. Decision: the support surface
  // is "in a bin" when it connects to three or more walls (a table beside a room wall or
  // in a room corner has one or two).
  if (surface) {
    const auto si = static_cast<std::size_t>(surface - graph.nodes.data());
    int walls = 0;
    if (index) {
      walls = index->walls_of[si];
    } else {
      for (const EceEdge& e : graph.edges) {
        if (e.from == si && graph.nodes[e.to].kind == EcKind::kWall) ++walls;
      }
    }
    g.in_bin = walls >= 3;
  }

  const bool palm_up = strategy.kind != StrategyKind::kSurface && strategy.kind != StrategyKind::kEdge;
  if (palm_up) {
    g.finger_slope_deg = g.in_bin ? sp.finger_slope_bin_deg : sp.finger_slope_deg;
    Eigen::Matrix3d R0;
    R0.col(0) = fingers;
    R0.col(2) = g.up_W;
    R0.col(1) = g.up_W.cross(fingers);
    // Tilt the fingers up by theta: the slope objects roll onto (Fig. 6.4).
    g.R_WH = R0 * Eigen::AngleAxisd(-g.finger_slope_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  } else {
    Eigen::Matrix3d R;
    R.col(0) = fingers;
    R.col(2) = -g.up_W;
    R.col(1) = R.col(2).cross(fingers);
    g.R_WH = R;
  }

  const double r_t = supportAlong(target->hand_region, d);
  if (palm_up) {
    g.p_touch_W = onSurface(c_t) - d * (r_t + sp.approach_standoff_m);
    g.p_pre_W = g.p_touch_W + g.up_W * sp.approach_height_m;
    g.descent_m = sp.approach_height_m + sp.descent_overshoot_m;
    // Distance along d from the touch-down point to the wall plane / corner point.
    double to_support = -1.0;
    if (strategy.kind == StrategyKind::kWall) {
      const double den = d.dot(n_E);
      if (den < -1e-3) to_support = (g.p_touch_W - o_E).dot(n_E) / -den;
    } else if (strategy.kind == StrategyKind::kCorner) {
      to_support = (onSurface(o_E) - g.p_touch_W).dot(d);
    }
    if (strategy.kind == StrategyKind::kPileAlone) {
      // Through the pile: the max-distance trigger of Sec. 6.1.4 for unsupported piles.
      g.slide_m = std::max(sp.slide_distance_m, 2.0 * r_t + sp.approach_standoff_m);
    } else if (pushed && to_support > 0.0) {
      g.push_m = to_support + sp.wall_overshoot_m;
      g.slide_m = sp.connect_pile_retreat_m + sp.wall_overshoot_m;
    } else {
      // 0.30 m (Sec. 6.1.3), longer when the wall is farther, so that F_grasp can fire.
      g.slide_m = std::max(sp.slide_distance_m, to_support > 0.0 ? to_support + sp.wall_overshoot_m : 0.0);
      if (pushed) g.push_m = g.slide_m;
    }
  } else {
    g.p_touch_W = c_t + g.up_W * h_t;
    g.p_pre_W = g.p_touch_W + g.up_W * sp.approach_height_m;
    g.descent_m = sp.approach_height_m + h_t + sp.descent_overshoot_m;
    if (strategy.kind == StrategyKind::kEdge) {
      Eigen::Vector3d to_edge = o_E - c_t;
      to_edge -= g.up_W * g.up_W.dot(to_edge);
      g.slide_m = to_edge.norm() + sp.edge_overhang_m;
    }
  }
  return g;
}

namespace {

// The modes of one automaton as they are built: each mode with its regular exits. Safety
// switches and the safe mode are added by finish(), because every mode needs them.
// CONVERT maps each ECE of the strategy to a set of controllers and each transition
// between ECEs to a contact event (Sec. 6.2.2, line 8 of Alg. 8); the add* functions
// below are those mode groups, in execution order.
class AutomatonBuilder {
 public:
  AutomatonBuilder(const HardwareConfig& hw, const GraspStrategy& strategy, const StrategyGeometry& geo)
      : hw_(hw),
        sp_(hw.strategy),
        strategy_(strategy),
        geo_(geo),
        speed_(strategy.heavy ? sp_.heavy_hand_speed_m_s : sp_.hand_speed_m_s),
        f_grasp_(strategy.heavy ? sp_.heavy_grasp_force_n : sp_.grasp_force_n),
        n_joints_(hw.safety.max_joint_speed_rad_s.size()),
        palm_up_(strategy.kind != StrategyKind::kSurface && strategy.kind != StrategyKind::kEdge) {}

  // Optional joint move to a configured home pose, so that every grasp starts from the
  // same arm configuration (Soma's first mode).
  void addHome() {
    if (hw_.home_joint_config_rad.empty()) return;
    HaController home = controller("go_home", hw_.controllers.joint_move, "joint_move");
    home.goal = Eigen::Map<const Eigen::VectorXd>(hw_.home_joint_config_rad.data(),
                                                  static_cast<Eigen::Index>(hw_.home_joint_config_rad.size()));
    home.matrices["v_max"] = Eigen::MatrixXd::Constant(home.goal.rows(), 1, 0.2);
    home.attributes["interpolation_type"] = "cubic";
    HaJumpCondition at_home;
    at_home.sensor_type = "JointConfigurationSensor";
    at_home.criterion = JumpCriterion::kNormLInf;
    at_home.controller = "go_home";
    at_home.epsilon = 0.05;
    addMode("home", {home}, {{"home_reached", "approach", at_home}});
  }

  // MoveHand(free, surface), the approach of Sec. 6.1.2: a free-space move to the
  // pre-approach pose above the touch-down point, opening the hand on the way.
  void addApproach() {
    addMode("approach",
            {cartesianMove("go_to_pre_approach", pose(geo_.R_WH, geo_.p_pre_W), sp_.hand_speed_m_s),
             hand("open_hand", false)},
            {{"pre_approach_reached", "descend", converged("go_to_pre_approach")}});
  }

  // Going down to the support: a guarded move until the support (or, palm down, the
  // object) pushes back. Contact, not the planned height, ends it: that is what removes
  // the height uncertainty. The contact leads to the ConnectPile push, the slide, or
  // straight to the grasp (surface grasp).
  void addDescent() {
    const std::string after_descent = strategy_.usesConnectPile()
                                          ? "push_pile"
                                          : (palm_up_ || strategy_.kind == StrategyKind::kEdge ? "slide" : "grasp");
    addMode("descend", {guardedMove("guarded_descent", -geo_.up_W * geo_.descent_m, speed_)},
            {{"support_contact", after_descent, forceAlong(geo_.up_W, sp_.contact_force_n)}});
  }

  // ConnectPile(pile, support): push the pile portion against the wall / into the corner,
  // back off so the fingers are outside the pushed objects, then the normal supported slide.
  void addConnectPile() {
    if (!strategy_.usesConnectPile()) return;
    const Eigen::Vector3d& d = geo_.slide_dir_W;
    addMode("push_pile", {slide("push_to_support", d * geo_.push_m, speed_)},
            {{"push_contact", "retreat", forceAlong(-d, f_grasp_)},
             {"push_done", "retreat", converged("push_to_support")}});
    addMode("retreat", {guardedMove("back_off", -d * sp_.connect_pile_retreat_m, speed_)},
            {{"retreat_done", "slide", converged("back_off")}});
  }

  // MoveHand(surface, ECE) of the granular strategies: slide along the surface into the
  // pile towards the wall / corner (Sec. 6.1.3). It ends when the pile or wall pushes back
  // with F_grasp, or after the slide length (unsupported piles, Sec. 6.1.4). An edge grasp
  // instead pushes the flat object over the edge (Sec. 7.1.3); a surface grasp has no slide.
  void addSlide() {
    const Eigen::Vector3d& d = geo_.slide_dir_W;
    if (palm_up_) {
      addMode("slide", {slide("slide_into_pile", d * geo_.slide_m, speed_)},
              {{"grasp_force", "grasp", forceAlong(-d, f_grasp_)},
               {"slide_distance", "grasp", converged("slide_into_pile")}});
    } else if (strategy_.kind == StrategyKind::kEdge) {
      addMode("slide", {slide("push_over_edge", d * geo_.slide_m, speed_)},
              {{"over_edge", "grasp", converged("push_over_edge")}});
    }
  }

  // GraspObject: close the hand for a fixed time (the hand has no grasp sensor), lift, and
  // hold in the final mode.
  void addGraspAndLift() {
    std::vector<HaController> grasp_set{hand("close_hand", true)};
    if (strategy_.kind == StrategyKind::kWall || strategy_.kind == StrategyKind::kCorner) {
      // Sec. 7.2.4 / 7.3.3: a task-space controller rolls the wrist while the fingers close.
      const Eigen::Vector3d axis = geo_.R_WH.col(1);
      const Eigen::Matrix3d R_rel = Eigen::AngleAxisd(sp_.wrist_pitch_deg * kDeg, axis).toRotationMatrix();
      HaController wrist = controller("rotate_wrist", hw_.controllers.cartesian_move, "wrist_rotation");
      wrist.matrices["v_max"] = column({0.0, sp_.rotation_speed_rad_s});
      wrist.attributes["operational_frame"] = hw_.operational_frame;
      grasp_set.push_back(relative(wrist, Eigen::Vector3d::Zero(), R_rel));
    }
    addMode("grasp", grasp_set, {{"hand_closed", "lift", elapsed(sp_.hand_close_time_s)}});
    addMode("lift", {guardedMove("lift_up", geo_.up_W * sp_.lift_height_m, sp_.hand_speed_m_s)},
            {{"lifted", "finished", converged("lift_up")}});
    addMode("finished", {hold("hold_pose")}, {});
  }

  // Sec. 7.2.3: every working mode gets one switch to safety_stop per hardware limit (one
  // switch each, because the conditions of one switch are ANDed), listed after the mode's
  // regular exits as in the Soma files; then the safe mode itself.
  void finish(HybridAutomaton& ha) {
    HaJumpCondition joint_speed;
    joint_speed.sensor_type = "JointVelocitySensor";
    joint_speed.criterion = JumpCriterion::kNormLInf;
    joint_speed.goal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_joints_), 1);
    joint_speed.norm_weights = Eigen::MatrixXd(static_cast<Eigen::Index>(n_joints_), 1);
    for (std::size_t i = 0; i < n_joints_; ++i) {
      joint_speed.norm_weights(static_cast<Eigen::Index>(i), 0) = 1.0 / hw_.safety.max_joint_speed_rad_s[i];
    }
    joint_speed.epsilon = 1.0;  // max_i |qdot_i| / limit_i >= 1
    joint_speed.negate = true;  // fire when the norm is NOT below epsilon
    HaJumpCondition force;
    force.sensor_type = "ForceTorqueSensor";
    force.sensor_frame = hw_.operational_frame;
    force.criterion = JumpCriterion::kNormL1;
    force.goal = Eigen::MatrixXd::Zero(6, 1);
    force.norm_weights = column({1, 1, 1, 0, 0, 0});
    force.epsilon = hw_.safety.max_force_l1_n;
    force.negate = true;
    HaJumpCondition torque = force;
    torque.norm_weights = column({0, 0, 0, 1, 1, 1});
    torque.epsilon = hw_.safety.max_torque_l1_nm;

    ha.initial_mode = seq_.front().first.name;
    for (auto& [mode, exits] : seq_) {
      for (Exit& e : exits) {
        HaControlSwitch s;
        s.name = e.name;
        s.source = mode.name;
        s.target = e.target;
        s.conditions.push_back(std::move(e.condition));
        ha.switches.push_back(std::move(s));
      }
      for (const auto& [suffix, cond] : {std::pair{"joint_speed_limit", &joint_speed}, std::pair{"force_limit", &force},
                                         std::pair{"torque_limit", &torque}}) {
        HaControlSwitch s;
        s.name = mode.name + "_" + suffix;
        s.source = mode.name;
        s.target = "safety_stop";
        s.is_safety = true;
        s.conditions.push_back(*cond);
        ha.switches.push_back(std::move(s));
      }
      ha.modes.push_back(std::move(mode));
    }
    // The safe mode: hold still until the task manager takes over (Idle mode, Sec. 7.2.1).
    HaControlMode safe;
    safe.name = "safety_stop";
    safe.control_set_type = hw_.controllers.control_set;
    safe.control_set_name = "safety_stop_set";
    safe.controllers.push_back(hold("stop"));
    ha.modes.push_back(std::move(safe));
  }

 private:
  struct Exit {
    std::string name;
    std::string target;
    HaJumpCondition condition;
  };

  void addMode(const std::string& name, std::vector<HaController> cs, std::vector<Exit> exits) {
    HaControlMode m;
    m.name = name;
    m.control_set_type = hw_.controllers.control_set;
    m.control_set_name = name + "_set";
    m.controllers = std::move(cs);
    seq_.emplace_back(std::move(m), std::move(exits));
  }

  // --- controllers. The role attribute says what a controller does, for executors that
  // do not know the Soma class names (the Soma reader ignores it).
  static HaController controller(const std::string& name, const std::string& type, const std::string& role) {
    HaController c;
    c.name = name;
    c.type = type;
    c.attributes["role"] = role;
    return c;
  }
  HaController cartesianMove(const std::string& name, const Eigen::Matrix4d& X_goal, double v) const {
    HaController c = controller(name, hw_.controllers.cartesian_move, "cartesian_move");
    c.goal = X_goal;
    c.matrices["v_max"] = column({v, sp_.rotation_speed_rad_s});
    c.attributes["operational_frame"] = hw_.operational_frame;
    c.attributes["interpolation_type"] = "cubic";
    return c;
  }
  // Relative goals are world-frame displacements (and rotations about the hand origin)
  // applied to the hand pose when the mode starts.
  static HaController relative(HaController c, const Eigen::Vector3d& t,
                               const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    c.goal = pose(R, t);
    c.goal_is_relative = true;
    return c;
  }
  HaController guardedMove(const std::string& name, const Eigen::Vector3d& t, double v) const {
    HaController c = controller(name, hw_.controllers.guarded_move, "guarded_move");
    c.matrices["v_max"] = column({v, sp_.rotation_speed_rad_s});
    c.attributes["operational_frame"] = hw_.operational_frame;
    c.attributes["interpolation_type"] = "linear";
    return relative(c, t);
  }
  // Sliding in contact: move along the surface while an impedance term keeps pressing the
  // hand onto it with slide_press_force_n (Sec. 6.1.4: the shovel needed it).
  HaController slide(const std::string& name, const Eigen::Vector3d& t, double v) const {
    HaController c = controller(name, hw_.controllers.slide, "slide");
    c.matrices["v_max"] = column({v, sp_.rotation_speed_rad_s});
    c.matrices["desired_force"] = wrench(-geo_.up_W * sp_.slide_press_force_n);
    c.attributes["operational_frame"] = hw_.operational_frame;
    c.attributes["interpolation_type"] = "linear";
    return relative(c, t);
  }
  HaController hand(const std::string& name, bool close) const {
    HaController c = controller(name, hw_.controllers.hand, close ? "hand_close" : "hand_open");
    c.goal = column({close ? 1.0 : 0.0});  // synergy activation: 0 open, 1 closed
    c.parameters["duration"] = sp_.hand_close_time_s;
    return c;
  }
  HaController hold(const std::string& name) const {
    HaController c = controller(name, hw_.controllers.hold, "hold");
    c.goal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_joints_), 1);
    c.goal_is_relative = true;  // stay where the mode started
    return c;
  }

  // --- jump conditions
  HaJumpCondition converged(const std::string& controller_name) const {
    HaJumpCondition j;
    j.sensor_type = "FramePoseSensor";
    j.sensor_frame = hw_.operational_frame;
    j.criterion = JumpCriterion::kNormTransform;
    j.controller = controller_name;
    j.norm_weights = column({1.0, 0.1});  // translation [m], rotation [rad]
    j.epsilon = sp_.convergence_epsilon;
    return j;
  }
  // Contact event: the reaction force on the hand along unit u exceeds f (projection
  // w.s > w.goal with w = u; for an axis-aligned u exactly Soma's one-component check).
  HaJumpCondition forceAlong(const Eigen::Vector3d& u, double f) const {
    HaJumpCondition j;
    j.sensor_type = "ForceTorqueSensor";
    j.sensor_frame = hw_.force_frame;
    j.criterion = JumpCriterion::kThreshUpperBound;
    j.goal = wrench(u * f);
    j.norm_weights = wrench(u);
    return j;
  }
  static HaJumpCondition elapsed(double seconds) {
    HaJumpCondition j;
    j.sensor_type = "ClockSensor";
    j.criterion = JumpCriterion::kThreshUpperBound;
    j.goal = column({seconds});
    j.goal_is_relative = true;  // time since the mode started
    return j;
  }

  const HardwareConfig& hw_;
  const StrategyParams& sp_;
  const GraspStrategy& strategy_;
  const StrategyGeometry& geo_;
  const double speed_;    // v_hand, heavy or light (Sec. 6.1.4)
  const double f_grasp_;  // F_grasp, heavy or light
  const std::size_t n_joints_;
  const bool palm_up_;  // granular strategies; surface and edge grasps are palm down
  std::vector<std::pair<HaControlMode, std::vector<Exit>>> seq_;
};

}  // namespace

HybridAutomaton GraspPlanner::toHybridAutomaton(const EceGraph& graph, const GraspStrategy& strategy,
                                                const GraspRequest& request) const {
  const StrategyGeometry geo = computeGeometry(graph, strategy, request, config_.hardware);
  AutomatonBuilder b(config_.hardware, strategy, geo);
  b.addHome();
  b.addApproach();
  b.addDescent();
  b.addConnectPile();
  b.addSlide();
  b.addGraspAndLift();
  HybridAutomaton ha;
  ha.name = std::string("grasp_") + toString(strategy.kind) + "_" + strategy.target_node;
  b.finish(ha);
  return ha;
}

}  // namespace ece::grasp
