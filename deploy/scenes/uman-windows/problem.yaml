# The rod starts through window A; the goal puts its tip into the lower inner corner of
# window B (back x = 1.12, sill z = 0.95, side y = 0.35).
name: uman-windows
robot: uman10.urdf
environment: environment.yaml
tool_link: tip
sensing_links: [rod, tip]
workspace: {min: [0.3, -0.9, 0.6], max: [1.4, 0.9, 1.6]}
q_start: [0.2458, -0.4731, -0.03558, -0.009957, 0.7828, 0.03284, 1.288, -0.04646, -0.4995, 0.01657]
q_goal: [0.0102, 0.3444, 0.03211, 0.01028, 0.9581, -0.02493, 1.29, 0.04476, -0.6775, -0.01482]
parameters:            # Table 3.1, 10-DOF Uman column
  particles: 20
  delta_step: 0.05     # Table 3.1 lists 1.0; see wam-wall-deepening/problem.yaml
  epsilon_goal: 0.05   # tool-space
  goal_space: tool
  gamma: 0.5
  beta_init: 0.1
  alpha: 0.1
  sigma_init: 0.02
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.0]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  orientation_weight: 0.1
