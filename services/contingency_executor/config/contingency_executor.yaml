# contingency_executor configuration (services/contingency_executor/README.md). Every key but
# robot is optional; --set key=value overrides one.

# The robot: the same section the simulator (or a robot driver) reads, so both mean the same
# pose by "EE" (common/robot/robot_setup.hpp). A relative urdf is relative to this file.
robot:
  urdf: ../../../../shared/data/robots/panda/panda_arm_hand.urdf
  base_xyz: [0.0, -0.45, 0.0]   # the simulator's default placement, beside the bin
  base_rpy: [0, 0, 1.5707963267948966]
  tcp_link: panda_hand
  tcp_xyz: [0, 0, 0.1034]
  tcp_rpy: [0, -1.5707963267948966, 0]

control_rate_hz: 100         # set-points per second while a run is active
sensor_timeout_s: 0.2        # no joint state or no wrench for this long: CMD_STOP, run failed
default_time_limit_s: 60     # a request with time_limit_s = 0 gets this
max_time_limit_s: 600        # longer requests are clamped to it
ready_timeout_s: 1.0         # a request waits this long for the robot's first readings
guard_force_n: 20            # RobotCommand.max_force of guarded moves, wrist rotations and (at least) slides [N]; 0 = none

# Approach policies (joint space).
policy_joint_speed_rad_s: 0.5     # speed of the interpolated set-points along an edge
policy_tolerance_rad: 0.01        # target reached when every joint is this close
policy_settle_time_s: 2.0         # extra time past the nominal duration before "not reached"
policy_observation_delay_s: 0.1   # rest at the target before the contact state is read

# Request size limits, checked before conversion.
max_modes: 1000
max_switches: 20000
max_policy_nodes: 10000
max_policy_edges: 20000
