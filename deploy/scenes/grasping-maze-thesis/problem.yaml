# grasping-maze with thesis Sec. 3.3.1's proportions (environment.yaml). Start in the top
# corridor right of the pocket's partition; goal: fingertips on the floor, right finger
# against the object in the bottom corridor (reached through both shelf gaps).
name: grasping-maze-thesis
robot: gripper.urdf
environment: environment.yaml
tool_link: hand
sensing_links: [finger_left, finger_right]
workspace: {min: [0.3, 0.0, 0.4], max: [23.7, 0.0, 15.7]}
q_start: [14.0, 13.2]
q_goal: [19.495, 0.605]
parameters:            # Table 3.1, 2-DOF gripper column
  particles: 20
  delta_step: 0.05
  epsilon_goal: 0.1
  gamma: 0.3
  beta_init: 0.1
  alpha: 0.1
  sigma_init: [0.2, 0.2]
  sigma_motion: [0.2, 0.2]
  contact_tolerance: 0.01
  range: 3.0
  epsilon_ec: 0.3
  min_sphere_radius: 0.2
  robot_radius: 0.5     # wavefront clearance for the hand around its frame
