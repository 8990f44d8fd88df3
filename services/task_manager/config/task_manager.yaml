# The task manager (thesis Sec. 7.2.1): bin-picking orders, Sec. 6.2.3's protocol, drop-off
# motions. Every key is optional; these are the defaults (README.md "Configuration").

grasp:                         # what each GraspRequest asks for
  end_effector: rbo_hand2      # must be in the grasp planner's model
  mode: best                   # best | random | sample (GraspRequest.mode)
  min_probability: 0.0
  check_motion: false          # have the grasp planner ask the motion planner
  alpha_deg: 0.0
  beta_deg: 0.0
  seed: 0                      # random / sample: seed + attempt number

timeouts:                      # seconds; each bounds one state
  detect_s: 10                 # DETECT: for an ECE graph newer than the last scene change
  plan_s: 15                   # PLAN: for the grasp planner's reply
  execute_s: 90                # EXECUTE: for the executor's reply to a grasp
  drop_off_s: 60               # DROP_OFF: for the executor's reply to a drop-off motion
  held_s: 3                    # after a motion: for ece/held_objects to settle
  held_settle_s: 0.5           # unchanged this long counts as settled
  order_s: 0                   # the whole order; 0 = no limit

max_attempts: 20               # grasp executions per order (Table 6.3's R)
max_plan_failures: 10          # planner failures in a row end the order (~2 s per look at 0.5 Hz)
execute_time_limit_s: 0        # ExecuteRequest.time_limit_s; 0 = the executor's default
safety_stop_fails_order: true  # Sec. 7.2.3: a safety switch sends the system to idle
fresh_by: stamp                # stamp | receipt: how a graph is judged newer than the last motion
scene_settle_s: 0.5            # and by how much (objects still rolling after a drop)
poll_s: 0.02                   # how often waits look at their topic
source: bin                    # the one place orders pick from ("" in an order = this)
destination: tote              # the one place orders deliver to
max_order_id_chars: 128        # longer order ids are refused

drop_off:                      # the drop-off automata (README "Drop-off motions")
  raise_m: 0.10                # straight up out of the bin first
  move_speed_m_s: 0.2
  hand_open_time_s: 1.5
  # The arm's home (the simulator's initial_positions): the drop-off goes there by a joint
  # move before the place and back after it ([] = no home moves).
  home_joint_config_rad: [0, -0.3, 0, -2.2, 0, 1.9, 0.785]
  home_tolerance_rad: 0.05
  # X_W_EE, the hand above each place: fingers down, palm towards the arm (the arm's home
  # orientation). The defaults fit the simulator's cell (the bin at the origin, the tote
  # beside it, the arm at -y); set them for yours.
  tote_pose: {xyz: [0.5, -0.3, 0.50], rpy: [0, 1.5707963267948966, -1.5707963267948966]}   # above the simulator's tote
  bin_pose: {xyz: [0.0, 0.0, 0.40], rpy: [0, 1.5707963267948966, -1.5707963267948966]}

hardware:                      # as the grasp planner's config/hardware.yaml (same arm, same manager; common/hybrid_automaton/soma_conventions.hpp)
  controllers:
    cartesian_move: InterpolatedHTransformController
    hand: SoftHandController   # or SimpleRBOHandController
    hand_valves: 6
    hold: InterpolatedJointController
    control_set: NakamuraControlSet
  gains:
    joint_kp: [300, 200, 150, 20, 10, 10, 10]
    joint_kv: [2, 4, 2, 0.8, 0.2, 0.2, 0.02]
    joint_v_max_rad_s: 0.2
    cartesian_kp: [0, 0, 0, 0, 0, 0]
    cartesian_kv: [10, 10, 10, 10, 10, 10]
    control_set_js_kp: [300, 200, 150, 20, 10, 10, 10]
    control_set_js_kd: [2, 4, 2, 0.8, 0.2, 0.2, 0.02]
    joint_priority: 0
    cartesian_priority: 1
  safety:
    max_joint_speed_rad_s: [3, 3, 3, 3, 3, 3, 4]
    max_force_l1_n: 35
    max_torque_l1_nm: 2
    safe_mode: hold            # hold | gravity_compensation
  operational_frame: EE
  rotation_speed_rad_s: 0.5
  convergence_epsilon: 0.005
