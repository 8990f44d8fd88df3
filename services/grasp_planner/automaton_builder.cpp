// CONVERT(pi) of Alg. 8: a symbolic strategy becomes a hybrid automaton (Sec. 6.1.2
// phases approach / slide / grasp, Sec. 6.1.3 parameters, Sec. 7.2.3 safety switches,
// Sec. 7.2.4 control sets).
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <map>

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
  g.lift_W = g.up_W * sp.lift_height_m;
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

  const bool palm_up = palmUp(strategy.kind);
  if (palm_up) {
    g.finger_slope_deg = g.in_bin ? sp.finger_slope_bin_deg : sp.finger_slope_deg;
    Eigen::Matrix3d R0;
    R0.col(0) = fingers;
    R0.col(2) = g.up_W;
    R0.col(1) = g.up_W.cross(fingers);
    // Theta is the slope objects roll up onto the fingers (Fig. 6.4): a ramp that starts at
    // the surface, so the fingertips point down by theta and the palm is raised behind them.
    g.R_WH = R0 * Eigen::AngleAxisd(g.finger_slope_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  } else {
    Eigen::Matrix3d R;
    R.col(0) = fingers;
    R.col(2) = -g.up_W;
    R.col(1) = R.col(2).cross(fingers);
    g.R_WH = R;
  }

  const double r_t = supportAlong(target->hand_region, d);
  if (palm_up) {
    const double standoff = strategy.approach_standoff_m >= 0.0 ? strategy.approach_standoff_m : sp.approach_standoff_m;
    g.p_touch_W = onSurface(c_t) - d * (r_t + standoff) + g.up_W.cross(d) * strategy.lateral_offset_m;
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
    g.support_m = std::max(0.0, to_support);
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
    // The lift starts where the guard stopped the hand, pressed onto the wall or corner with
    // up to the slide's force limit. Decision (the thesis lifts straight up): back off by
    // the overshoot while lifting, so that the fingers leave the wall instead of dragging up
    // it, and the drop-off, whose limits are the arm's unscaled ones, starts out of contact.
    if (g.support_m > 0.0) g.lift_W -= g.slide_dir_W * sp.wall_overshoot_m;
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

// The safety force limit stays above what the strategy itself commands: the wall's push of
// F_grasp may reach 1.4 F_grasp (the executor's guard lets it to 1.2 F_grasp, and a control
// cycle of the heavy slide, 2.5 mm into a 2000 N/m contact, adds 5 N), and measured in the
// hand's frame tilted by up to 45 deg it counts up to sqrt(2) times in the L1 norm. Our
// decision: heavy objects' 25 N (Sec. 6.1.4) read 35.4 N L1 at 45 deg, past Soma's 35.
// The torque limit follows the same force at kContactLeverM from the TCP, where the wall,
// the floor and the pile touch fingers and palm while the hand closes: against Soma's
// 2 N m, a simulated apple wall grasp (17 N) read 2.28 N m and stopped the order.
constexpr double kContactLeverM = 0.1;  // our estimate: the Panda's fingers and palm, the RBO Hand 2's fingers

soma::Conventions strategyConventions(const HardwareConfig& hw, double f_grasp) {
  soma::Conventions c = somaConventions(hw);
  const double f_max = std::sqrt(2.0) * 1.4 * f_grasp;
  c.safety.max_force_l1_n = std::max(c.safety.max_force_l1_n, f_max);
  c.safety.max_torque_l1_nm = std::max(c.safety.max_torque_l1_nm, f_max * kContactLeverM);
  return c;
}

// The modes of one automaton as they are built: each mode with its regular exits. Safety
// switches and the safe mode are added by finish(), because every mode needs them.
// CONVERT maps each ECE of the strategy to a set of controllers and each transition
// between ECEs to a contact event (Sec. 6.2.2, line 8 of Alg. 8); the add* functions
// below are those mode groups, in execution order.
class AutomatonBuilder {
 public:
  AutomatonBuilder(const HardwareConfig& hw, const GraspStrategy& strategy, const StrategyGeometry& geo)
      : hw_(hw),
        w_(strategyConventions(hw, strategy.heavy ? hw.strategy.heavy_grasp_force_n : hw.strategy.grasp_force_n)),
        sp_(hw.strategy),
        strategy_(strategy),
        geo_(geo),
        speed_(strategy.heavy ? sp_.heavy_hand_speed_m_s : sp_.hand_speed_m_s),
        f_grasp_(strategy.heavy ? sp_.heavy_grasp_force_n : sp_.grasp_force_n),
        palm_up_(palmUp(strategy.kind)) {}

  // Optional joint move to a configured home pose, so that every grasp starts from the
  // same arm configuration (Soma's first mode). With an arm whose path was checked from its
  // home (arm.seed_rad), the grasp starts there too, wherever the last motion left the arm.
  void addHome() {
    std::vector<double> q = hw_.home_joint_config_rad;
    if (q.empty() && !strategy_.arm_q.empty() && hw_.arm.robot) {
      const Eigen::VectorXd home = hw_.arm.home();
      q = armJoints(std::vector<double>(home.data(), home.data() + home.size()));
    }
    if (q.empty()) return;
    const HaController home = jointMove("go_home", q);
    const std::string next = !strategy_.arm_path.empty() ? "via_1" : sp_.approach_above_m > 0.0 ? "above" : "approach";
    // The arm's way on was checked from the home itself: 0.05 rad off at the shoulder is
    // 3 cm at the hand, more than the walls' clearance.
    addMode("home", {home}, {{"home_reached", next, atJoints(home, strategy_.arm_q.empty() ? 0.05 : kJointTolerance)}});
  }

  // The motion planner's way from the home round what the straight joint move would hit
  // (GraspStrategy::arm_path): one joint move per waypoint, via_1 ... via_n, then on to the
  // first hand pose.
  void addArmPath() {
    const std::size_t n = strategy_.arm_path.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string k = std::to_string(i + 1);
      const std::string next = i + 1 < n ? "via_" + std::to_string(i + 2) : sp_.approach_above_m > 0.0 ? "above" : "approach";
      const HaController move = jointMove("go_via_" + k, armJoints(strategy_.arm_path[i]));
      addMode("via_" + k, {move}, {{"via_" + k + "_reached", next, atJoints(move, kJointTolerance)}});
    }
  }

  // MoveHand(free, surface), the approach of Sec. 6.1.2: a free-space move to the
  // pre-approach pose above the touch-down point, opening the hand on the way. It goes
  // through a pose approach_above_m higher first, so that the straight Cartesian moves come
  // down into a bin from above its rim instead of through a wall (until the arm's approach
  // is planned in joint space).
  // With an arm, the first of these poses is a joint move to the configuration the arm check
  // found (GraspStrategy::arm_q): the arm's approach in joint space, on the IK branch whose
  // path the check cleared; the Cartesian moves after it stay on that branch.
  void addApproach() {
    const bool by_joints = !strategy_.arm_q.empty() && hw_.arm.robot;
    if (sp_.approach_above_m > 0.0) {
      if (by_joints) {
        const HaController above = jointMove("go_above", armJoints(strategy_.arm_q));
        addMode("above", {above}, {{"above_reached", "approach", atJoints(above, kJointTolerance)}});
      } else {
        const HaController above = w_.cartesianMove(
            "go_above", pose(geo_.R_WH, geo_.p_pre_W + geo_.up_W * sp_.approach_above_m), sp_.hand_speed_m_s);
        addMode("above", {above}, {{"above_reached", "approach", converged(above)}});
      }
    }
    if (by_joints && sp_.approach_above_m <= 0.0) {
      const HaController move = jointMove("go_to_pre_approach", armJoints(strategy_.arm_q));
      addMode("approach", {move, hand("open_hand", false)},
              {{"pre_approach_reached", "descend", atJoints(move, kJointTolerance)}});
      return;
    }
    const HaController move = w_.cartesianMove("go_to_pre_approach", pose(geo_.R_WH, geo_.p_pre_W), sp_.hand_speed_m_s);
    addMode("approach", {move, hand("open_hand", false)}, {{"pre_approach_reached", "descend", converged(move)}});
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
    addMode("push_pile", {slide("push_to_support", d, geo_.push_m, speed_)},
            {{"push_contact", "retreat", forceAlong(-d, f_grasp_)},
             {"push_done", "retreat", travelled(geo_.push_m)},
             {"push_timed_out", "retreat", stalled(geo_.push_m)}});
    const HaController back_off = guardedMove("back_off", -d * sp_.connect_pile_retreat_m, speed_);
    addMode("retreat", {back_off}, {{"retreat_done", "slide", converged(back_off)}});
  }

  // MoveHand(surface, ECE) of the granular strategies: slide along the surface into the
  // pile towards the wall / corner (Sec. 6.1.3). It ends when the pile or wall pushes back
  // with F_grasp, or after the slide length (unsupported piles, Sec. 6.1.4). An edge grasp
  // instead pushes the flat object over the edge (Sec. 7.1.3); a surface grasp has no slide.
  void addSlide() {
    const Eigen::Vector3d& d = geo_.slide_dir_W;
    if (palm_up_) {
      addMode("slide", {slide("slide_into_pile", d, geo_.slide_m, speed_)},
              {{"grasp_force", "grasp", forceAlong(-d, f_grasp_)},
               {"slide_distance", "grasp", travelled(geo_.slide_m)},
               {"slide_timed_out", "grasp", stalled(geo_.slide_m)}});
    } else if (strategy_.kind == StrategyKind::kEdge) {
      addMode("slide", {slide("push_over_edge", d, geo_.slide_m, speed_)},
              {{"over_edge", "grasp", travelled(geo_.slide_m)}, {"slide_timed_out", "grasp", stalled(geo_.slide_m)}});
    }
  }

  // GraspObject: close the hand for a fixed time (the hand has no grasp sensor), lift, and
  // hold in the final mode.
  void addGraspAndLift() {
    std::vector<HaController> grasp_set{hand("close_hand", true)};
    if (strategy_.kind == StrategyKind::kWall || strategy_.kind == StrategyKind::kCorner) {
      // Sec. 7.2.4 / 7.3.3: a task-space controller rolls the wrist while the fingers close,
      // about the hand's own y axis (the palm's side axis): an EE-frame relative goal. It
      // raises the fingertips, so that the objects roll towards the palm (Sec. 7.3.3); a
      // positive angle about y would press them into the support instead.
      HaController wrist = w_.taskController("rotate_wrist", hw_.controllers.cartesian_move, "wrist_rotation", 0.0);
      wrist.attributes["interpolation_type"] = "cubic";
      wrist.goal = pose(Eigen::AngleAxisd(-sp_.wrist_pitch_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                        Eigen::Vector3d::Zero());
      wrist.goal_is_relative = true;
      wrist.attributes["reference_frame"] = "EE";
      grasp_set.push_back(std::move(wrist));
    }
    addMode("grasp", grasp_set, {{"hand_closed", "lift", elapsed(sp_.hand_close_time_s)}});
    // The lift leaves the contacts: a relative Cartesian move, not a guarded one. A robot-side
    // guard would hold it while the fingers still press on the wall, since the wall's
    // friction grows with the first step up.
    const HaController lift = w_.relativeMove("lift_up", hw_.controllers.cartesian_move, geo_.lift_W, sp_.hand_speed_m_s);
    addMode("lift", {lift}, {{"lifted", "finished", converged(lift)}});
    addMode("finished", {hold("hold_pose")}, {});
  }

  // Sec. 7.2.3: the safety switches of every working mode and the safe mode (the shared
  // Soma conventions, common/hybrid_automaton/soma_conventions.hpp).
  void finish(HybridAutomaton& ha) { w_.finish(ha, std::move(seq_)); }

 private:
  using Exit = soma::Exit;

  void addMode(const std::string& name, std::vector<HaController> cs, std::vector<Exit> exits) {
    seq_.push_back({w_.mode(name, std::move(cs)), std::move(exits)});
  }

  // --- controllers beyond the shared ones (soma::Writer)
  HaController guardedMove(const std::string& name, const Eigen::Vector3d& t, double v) const {
    return w_.guardedMove(name, hw_.controllers.guarded_move, t, v);
  }
  // Sliding in contact (Soma's ForceHTransformController): move along world direction d by
  // `distance` while keeping the hand pressed onto the support with slide_press_force_n
  // (Sec. 6.1.4: the shovel needed it). Its parameters are in the hand (EE) frame, which the
  // slide does not rotate, so they follow from the planned hand orientation R_WH; the F/T
  // sensor is taken to be aligned with EE. desired_displacement is the displacement per
  // second (the hand speed), force_gradient the correction step into the support while the
  // force is out of [desired_min_force, desired_max_force]; the force along
  // desired_force_dimension (the press direction) reads negative while pressing.
  HaController slide(const std::string& name, const Eigen::Vector3d& d, double distance, double v) const {
    HaController c = w_.taskController(name, hw_.controllers.slide, "slide", v);
    const Eigen::Matrix3d R_HW = geo_.R_WH.transpose();
    const Eigen::Vector3d press_H = R_HW * -geo_.up_W;
    c.goal = Eigen::Matrix4d::Identity();
    c.goal_is_relative = true;
    c.matrices["desired_displacement"] = pose(Eigen::Matrix3d::Identity(), R_HW * d * v);
    c.parameters["desired_distance"] = distance;
    c.matrices["force_gradient"] = pose(Eigen::Matrix3d::Identity(), press_H * sp_.slide_force_gradient_m);
    c.matrices["desired_force_dimension"] = wrench(press_H);
    c.parameters["desired_min_force"] = -(sp_.slide_press_force_n + sp_.slide_press_tolerance_n);
    c.parameters["desired_max_force"] = -(sp_.slide_press_force_n - sp_.slide_press_tolerance_n);
    c.attributes["interpolation_type"] = "linear";
    c.attributes["reference_frame"] = "EE";  // its parameters are hand-frame quantities
    return c;
  }
  // The hand closes and opens in hand_close_time_s (the valve times of both).
  HaController hand(const std::string& name, bool close) const { return w_.hand(name, close, sp_.hand_close_time_s); }
  HaController hold(const std::string& name) const { return w_.hold(name); }

  // --- jump conditions (their meaning: common/hybrid_automaton/evaluator.hpp)
  HaJumpCondition converged(const HaController& c) const { return w_.converged(c); }
  // Joint moves: to `q` (one value per arm joint), done within `tolerance_rad` of it.
  static constexpr double kJointTolerance = 0.01;  // [rad]: ~1 cm at the hand of a 1 m arm
  HaController jointMove(const std::string& name, const std::vector<double>& q) const {
    return w_.jointMove(name, hw_.controllers.joint_move, q);
  }
  static HaJumpCondition atJoints(const HaController& c, double tolerance_rad) {
    return soma::Writer::atJoints(c, tolerance_rad);
  }
  // The arm joints' values of a full configuration of the arm's model.
  std::vector<double> armJoints(const std::vector<double>& q) const {
    std::vector<double> out;
    for (int d : hw_.arm.robot->armDofs()) out.push_back(q[static_cast<std::size_t>(d)]);
    return out;
  }
  // The hand moved more than `distance` (less the convergence tolerance) since the mode
  // started: the slide's length trigger (FrameDisplacementSensor, NORM_L2, negated).
  HaJumpCondition travelled(double distance) const {
    HaJumpCondition j;
    j.sensor_type = "FrameDisplacementSensor";
    j.sensor_frame = hw_.operational_frame;
    j.criterion = JumpCriterion::kNormL2;
    j.goal = Eigen::MatrixXd::Zero(3, 1);
    j.goal_is_relative = true;
    j.epsilon = std::max(0.0, distance - sp_.convergence_epsilon);
    j.negate = true;
    return j;
  }
  // Contact event: the reaction force on the hand along unit u (world frame) grew by f
  // since the mode started. As Soma writes it: the sensor's `frame` has u as its z axis, a
  // one-hot weight picks that component, THRESH_UPPER_BOUND with epsilon 0 asks for
  // u . (F - F_entry) >= f; sideways noise does not matter.
  HaJumpCondition forceAlong(const Eigen::Vector3d& u_W, double f) const {
    const Eigen::Vector3d u = hw_.force_frame == "world" ? u_W : Eigen::Vector3d(geo_.R_WH.transpose() * u_W);
    Eigen::Matrix3d R;
    R.col(2) = u.normalized();
    R.col(0) = R.col(2).unitOrthogonal();
    R.col(1) = R.col(2).cross(R.col(0));
    HaJumpCondition j;
    j.sensor_type = "ForceTorqueSensor";
    j.sensor_frame = hw_.force_frame;
    j.sensor_transform = pose(R, Eigen::Vector3d::Zero());
    j.criterion = JumpCriterion::kThreshUpperBound;
    j.goal = wrench(Eigen::Vector3d(0, 0, f));
    j.goal_is_relative = true;
    j.norm_weights = wrench(Eigen::Vector3d::UnitZ());
    return j;
  }
  static HaJumpCondition elapsed(double seconds) { return soma::Writer::elapsed(seconds); }
  // A push or slide that neither feels F_grasp nor travels its length within 1.5 x its
  // nominal time + 2 s is held by the robot-side guard, which acts on the force's norm:
  // pressed on the support and the wall, the norm reaches the guard before the component
  // against the motion reaches F_grasp (a 180 g ball order waited out the 60 s time limit).
  // Decision: the contact it stalled at is the one it was heading for, so go on.
  HaJumpCondition stalled(double distance_m) const { return elapsed(1.5 * distance_m / speed_ + 2.0); }

  const HardwareConfig& hw_;
  const soma::Writer w_;
  const StrategyParams& sp_;
  const GraspStrategy& strategy_;
  const StrategyGeometry& geo_;
  const double speed_;    // v_hand, heavy or light (Sec. 6.1.4)
  const double f_grasp_;  // F_grasp, heavy or light
  const bool palm_up_;  // granular strategies; surface and edge grasps are palm down
  std::vector<soma::Step> seq_;
};

}  // namespace

HybridAutomaton GraspPlanner::toHybridAutomaton(const EceGraph& graph, const GraspStrategy& strategy,
                                                const GraspRequest& request) const {
  const StrategyGeometry geo = computeGeometry(graph, strategy, request, config_.hardware);
  AutomatonBuilder b(config_.hardware, strategy, geo);
  b.addHome();
  b.addArmPath();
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
