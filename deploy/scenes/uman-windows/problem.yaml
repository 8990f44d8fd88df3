# The rod starts through window A; the goal puts its tip into the lower outer corner of
# window B (back x = 1.12, sill z = 0.75, side y = 0.90). Decision: the outer corner, because
# an arm reaching into window B from between the windows leans its rod away from the outer
# side; toward the inner side (wall_middle) the rod's body met the rim's edge before the tip
# touched the side face.
name: uman-windows
robot: uman10.urdf
environment: environment.yaml
tool_link: tip
sensing_links: [rod, tip]
workspace: {min: [0.3, -1.0, 0.6], max: [1.4, 1.0, 1.6]}
q_start: [0.171, -0.4857, -0.05217, -0.02425, 0.7738, 0.0253, 1.301, -0.04467, -0.4963, 0.01657]
q_goal: [-0.01665, 0.4965, 0.1886, 0.1454, 1.114, 0.03929, 1.338, 0.02053, -0.6334, -0.01482]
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
  orientation_weight: 0.0  # position-only STEER, see wam-wall-deepening/problem.yaml
