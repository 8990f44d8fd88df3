# simulator service configuration (services/simulator/README.md, "Configuration"). Every
# key but robot.urdf / robot.tcp_link is optional; --set key=value overrides one,
# --faults FILE adds faults. Relative paths are relative to this file.

control_rate_hz: 100      # joint states, wrench and command execution [Hz]
camera_rate_hz: 0.5       # point clouds of the current scene [Hz] (and at once after a scene change)
command_timeout_s: 0.5    # watchdog: no command for this long while moving -> stop and hold

# The robot (common/robot/robot_setup.hpp): the contingency executor reads the same section.
robot:
  urdf: ../../../../shared/data/robots/panda/panda_arm_hand.urdf
  base_xyz: [0.0, -0.45, 0.0]   # beside the bin's -y wall, facing +y: the bin floor 0.25-0.65 m away
  base_rpy: [0, 0, 1.5707963267948966]
  tcp_link: panda_hand
  tcp_xyz: [0, 0, 0.1034]       # between the fingertips
  tcp_rpy: [0, -1.5707963267948966, 0]  # x along the fingers, z the palm normal

arm:
  velocity_scale: 0.5           # of the URDF velocity limits
  default_joint_velocity: 1.0   # [rad/s or m/s] where the URDF gives none
  joint_velocity_limits: {}     # {joint: limit}, overrides the two above
  # The Panda's ready pose, hand above the bin.
  initial_positions: {panda_joint1: 0.0, panda_joint2: -0.3, panda_joint3: 0.0, panda_joint4: -2.2,
                      panda_joint5: 0.0, panda_joint6: 1.9, panda_joint7: 0.785}
  max_tcp_speed_m_s: 0.25       # Cartesian set-points are approached at most this fast
  max_tcp_angular_speed_rad_s: 1.0
  ik_damping: 0.05              # DLS lambda (common/robot/inverse_kinematics.hpp)
  position_tolerance_m: 0.0005  # a Cartesian target counts as reached within these
  orientation_tolerance_rad: 0.005

noise:
  relative: 0.02     # executed joint increment dq += N(0, relative*|dq| + absolute)
  absolute: 0.0      # [rad or m] per moving control cycle
  wrench_n: 0.02     # F/T sensor noise per force component [N] (torque: x 0.1 m)
  seed: 1

hand:
  joints: []            # empty: the active joints below the TCP link (the Panda's fingers)
  open: []              # joint positions at closure 0 (empty: upper limits)
  closed: []            # at closure 1 (empty: lower limits)
  speed_per_s: 1.0      # closure per second
  grasp_closure: 0.6    # closing past it in a pile draws the pile outcome
  release_closure: 0.3  # opening below it releases what the hand holds

contact:
  stiffness_n_per_m: 2000   # F = k * penetration: 4 N at 2 mm
  friction: 0.3             # Coulomb mu against the sliding velocity
  tolerance_m: 0.001        # closer than this counts as a contact (2x to lose it)
  slip_velocity_m_s: 0.005  # friction is viscous below this sliding speed
  links: []                 # links whose contacts are reported; empty: the hand (TCP link and below)

# The world's pile outcome model (README "Pile outcome model"): fitted to the thesis'
# Sec. 6.1.4 experiments; the fit is a unit test (pile_model_test FitReproducesTheConfig).
pile_model:
  end_effector: rbo_hand2     # whose experiments the outcomes follow (rbo_hand2 | shovel)
  capture_radius_m: 0.07      # objects this close to the TCP when the hand closes are in its reach
  support_distance_m: 0.08    # walls this close to the TCP support the pile (two: a corner)
  intercept: -4.46
  log_cardinality: 1.77
  wall: 3.00
  corner_extra: 0.5
  heavy_supported: -2.59
  cylinder: 0.45
  cube: -3.31
  shovel: -1.93
  multi_rate_hand: 0.15
  multi_rate_shovel: 0.0875
  hand_width_m: 0.10
  shovel_width_m: 0.12

# The world (services/simulator/sim_scene.hpp, common/render scene format).
scene:
  seed: 1
  ground_z: 0.0
  camera:
    width: 640
    height: 480
    fx: 525
    fy: 525
    cx: 319.5
    cy: 239.5
    # Above the bin's centre: from the embedded demo's eye (y = -0.08) the near wall's inner
    # face is seen within 6 deg of edge-on, and perception took it for an edge in 5 of 8 looks.
    look_at: {eye: [0.05, 0.0, 1.15], target: [0, 0.02, 0]}
  noise: {sigma_m: 0.0008, sigma_quadratic: 0.0012, dropout: 0.01, seed: 7}
  bins:
    - name: bin
      pose: {xyz: [0, 0, 0.01], yaw_deg: 0}
      inner_size: [0.595, 0.395]
      wall_height: 0.12        # a 600 x 400 x 120 mm crate: the Panda, palm up, reaches over its near wall
      wall_thickness: 0.01
      floor_thickness: 0.01
  bin_tilt_deg: 5           # Sec. 6.2.3: the pile stays by the low wall
  bin_tilt_toward: +y       # the far wall, seen from the robot
  piles:
    - {type: tennis_ball_60g, count: 15, at: wall, side: +y}
  tote: {xyz: [0.5, -0.3, 0.3], size: [0.3, 0.3, 0.6]}     # region beside the bin [m]; the drop-off opens the hand at 0.5 m

faults: []
# faults:
#   - {type: force_spike, at_s: 2.0, duration_s: 0.05, force: [0, 0, 50]}   # TCP frame [N]
#   - {type: force_spike, on_contact: true, force: [30, 0, 0]}
#   - {type: phantom_contact, at_s: 1.0, duration_s: 0.5, link: panda_leftfinger, surface: bin_wall_1, normal: [1, 0, 0]}
