# panda-meshes-wall-deepening: the Panda arm without its hand, with the manufacturer's collision meshes (STL), reaches into a wall deepening; at the goal its flange link touches the back and bottom faces.
# q_goal: position-only damped-least-squares IK of the hand's centre point from random seeds,
# the hand pointing into the wall, the nearest point to the back-left-bottom corner whose
# configuration is valid, 0.1 rad inside the joint limits and touching two of the corner's
# faces or more; q_start: the same IK continued from q_goal back out of the deepening to a
# point in free space 0.35 m in front of the wall.
name: panda-meshes-wall-deepening
robot: ../../../../shared/data/robots/panda/panda_arm_meshes.urdf
environment: environment.yaml
tool_link: panda_link8
sensing_links: [panda_link6, panda_link7]
workspace: {min: [0.10, -0.6, 0.05], max: [0.70, 0.6, 1.05]}
q_start: [2.0494, -1.1302, -0.3388, -2.478, -1.4221, 1.427, -0.1143]
q_goal: [1.8193, -0.6083, -2.0149, -2.2702, -0.2422, 3.2981, -0.7627]
parameters:            # wam-wall-deepening's, unchanged (issue 19); sigma 0 on joints that do not move
  particles: 20
  delta_step: 0.05
  epsilon_goal: 0.05   # tool-space (see goal_space)
  goal_space: tool
  gamma: 0.3
  beta_init: 0.3
  alpha: 0.01
  sigma_init: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  robot_radius: 0.0
  orientation_weight: 0.0
