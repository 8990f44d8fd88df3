# Reach from free space into the deepening: the goal puts the rod tip into the deepening's
# bottom-left-back corner (back face x = 0.87, bottom z = 0.62, side y = -0.08).
name: wam-wall-deepening
robot: wam7.urdf
environment: environment.yaml
tool_link: tip
sensing_links: [rod, tip]
workspace: {min: [0.2, -0.6, 0.3], max: [0.9, 0.6, 1.3]}
q_start: [0.35, 0.35, 0.08543, 1.0, -0.1208, -0.3, 0.05174]
q_goal: [-0.1297, 0.645, 0.08543, 1.461, -0.1208, -0.5331, 0.05174]
parameters:            # Table 3.1, 7-DOF WAM column
  particles: 20
  # Table 3.1 lists delta_step = 1.0; as a joint step in radians that would skip through the
  # 4 cm walls of the deepening, and the motion-model variance |dq| sigma^2 accumulates the
  # same over a path whatever the step, so we simulate at 0.05 rad.
  delta_step: 0.05
  epsilon_goal: 0.05   # tool-space (see goal_space)
  goal_space: tool
  gamma: 0.3
  beta_init: 0.3
  alpha: 0.01
  sigma_init: 0.02
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.0]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  robot_radius: 0.0
  orientation_weight: 0.1
