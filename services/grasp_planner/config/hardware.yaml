# Hardware- and application-specific parameters of the grasp planner (Sec. 7.2.3: "a
# configuration file defining hardware-specific parameters for grasp strategy selection,
# motion generation, and hybrid automaton generation"). Units in the key names.

strategy:                      # the granular-ECE strategy of Sec. 6.1.2
  hand_speed_m_s: 0.1          # |v_hand|, Sec. 6.1.3
  heavy_hand_speed_m_s: 0.25   # Sec. 6.1.4: heavy objects, 60 % -> 85 % success
  grasp_force_n: 17            # F_grasp, Sec. 6.1.3
  heavy_grasp_force_n: 25      # Sec. 6.1.4
  slide_distance_m: 0.30       # Sec. 6.1.3: "the sliding motion terminated after 30 cm"
  finger_slope_deg: 15         # theta, Sec. 6.1.3
  finger_slope_bin_deg: 30     # theta in the bin, Sec. 6.2.3
  # Not in the thesis (our choices): approach/contact details of the Soma-style plan.
  contact_force_n: 5           # guarded descent stops when the support pushes back this hard
  slide_press_force_n: 3       # normal force held while sliding
  approach_height_m: 0.10
  approach_above_m: 0.20        # through a pose this much higher first (out of the bin); 0 = straight
  approach_standoff_m: 0.05
  descent_overshoot_m: 0.05
  wall_overshoot_m: 0.02
  edge_overhang_m: 0.03
  connect_pile_retreat_m: 0.10
  hand_close_time_s: 2.0
  wrist_pitch_deg: 15
  lift_height_m: 0.15
  rotation_speed_rad_s: 0.5
  convergence_epsilon: 0.005

safety:                        # Soma defaults (Sec. 7.2.3 safety switches)
  max_joint_speed_rad_s: [3, 3, 3, 3, 3, 3, 4]   # > 4 rad/s for the last joint; its length is the arm's joint count
  max_force_l1_n: 35
  max_torque_l1_nm: 2
  safe_mode: hold              # hold (the joints) | gravity_compensation (Soma's SafetyMode: an empty rxControlSet)

controllers:                   # class names the executing hybrid automaton manager knows
  joint_move: InterpolatedJointController
  cartesian_move: InterpolatedHTransformController
  guarded_move: InterpolatedHTransformController
  slide: ForceHTransformController
  hand: SoftHandController     # or SimpleRBOHandController (the hand types a Soma robot registers)
  hand_valves: 6               # SoftHandController: one goal / valve_times row per valve
  hold: InterpolatedJointController
  control_set: NakamuraControlSet

gains:                         # written into every controller (hatools' defaults for a 7-joint arm)
  joint_kp: [300, 200, 150, 20, 10, 10, 10]   # joint-space controllers; one per joint
  joint_kv: [2, 4, 2, 0.8, 0.2, 0.2, 0.02]
  joint_v_max_rad_s: 0.2
  cartesian_kp: [0, 0, 0, 0, 0, 0]            # task-space controllers (x, y, z, roll, pitch, yaw)
  cartesian_kv: [10, 10, 10, 10, 10, 10]
  control_set_js_kp: [300, 200, 150, 20, 10, 10, 10]   # NakamuraControlSet js_kp / js_kd
  control_set_js_kd: [2, 4, 2, 0.8, 0.2, 0.2, 0.02]
  joint_priority: 0
  cartesian_priority: 1

home_joint_config_rad: []      # e.g. [0, 0.7, 0, 1.57, 0, 0, 0]; empty = no home move
wall_clearance_m: 0.05         # epsilon of the geometric filter (Sec. 7.2.3)
# arm:                         # optional: drop strategies the arm cannot execute (GraspPlanner::armCheck);
#                              # deploy/cell/grasp_arm.yaml is the simulator's cell (the grasp planner's arm: key)
#   robot: {urdf: ..., base_xyz: [...], base_rpy: [...], tcp_link: ..., tcp_xyz: [...], tcp_rpy: [...]}
#   seed_rad: [...]              # the arm's home: the joint move to the first hand pose starts here
#   position_tolerance_m: 0.005
#   orientation_tolerance_rad: 0.05
#   clearance_m: 0.003           # from walls and the support (a URDF's spheres are already padded)
#   path_step_m: 0.02
#   ik_attempts: 16              # IK starts for the first pose: the home, then random ones

operational_frame: EE          # frame_id of pose sensors and task-space controllers
force_frame: world             # frame_id of the contact conditions' ForceTorqueSensor: world | EE

motion_check:                  # requests with check_motion (not in the thesis: our model)
  hand_length_m: 0.16          # the hand as a box: along the fingers,
  hand_width_m: 0.10           #   across the palm,
  hand_thickness_m: 0.05       #   along the palm normal
  wall_height_m: 0.30          # walls whose ECE graph node has no height_m
  slab_thickness_m: 0.05       # surfaces and walls become slabs this deep
  approach_clearance_m: 0.02   # approach goal above the touch-down point (the guarded move does the rest)
  contact_gap_m: 0.002         # sliding hand above the surface (in contact: < contact_tolerance_m)
  contact_tolerance_m: 0.01
  slide_step_m: 0.005          # straight-slide sweep resolution
  planner: rrt_connect         # motion_planner planner per phase; belief planners use the sigmas
  arm_planner: rrt_connect     # with an arm: its approach in joint space (home to the first hand pose)
  time_limit_s: 2.0            # per phase
  particles: 1
  sigma_init_m: 0.0
  sigma_motion_m: 0.0
  server_wait_s: 0.5           # no motion_planner found within this: geometric filter only
