# Start high on the left; goal: fingertips on the floor with the right finger against the
# object's left side (a corner, so contact can collapse the belief to epsilon_goal).
name: grasping-pomdp
robot: gripper.urdf
environment: environment.yaml
tool_link: hand
sensing_links: [finger_left, finger_right]
workspace: {min: [0.3, 0.0, 0.4], max: [9.7, 0.0, 5.0]}
q_start: [2.0, 4.0]
q_goal: [6.495, 0.605]
parameters:            # Table 3.1, 2-DOF gripper column
  particles: 20        # N
  delta_step: 0.05     # delta_step
  epsilon_goal: 0.1    # epsilon_goal
  gamma: 0.3           # gamma
  beta_init: 0.1       # beta_init
  alpha: 0.1           # alpha
  sigma_init: [0.2, 0.2]
  sigma_motion: [0.2, 0.2]
  # implementation parameters (README.md)
  contact_tolerance: 0.01
  range: 2.0
  epsilon_ec: 0.3
  min_sphere_radius: 0.2
  robot_radius: 0.5     # wavefront clearance for the hand around its frame
