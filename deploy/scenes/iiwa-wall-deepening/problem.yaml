# iiwa-wall-deepening: the KUKA iiwa14 (no hand: its flange link senses) reaches into a wall deepening; at the goal the flange touches the back face and the wrist the left face, near the bottom.
# q_goal: position-only damped-least-squares IK of the hand's centre point from random seeds,
# the hand pointing into the wall, the nearest point to the back-left-bottom corner whose
# configuration is valid, 0.1 rad inside the joint limits and touching two of the corner's
# faces or more; q_start: the same IK continued from q_goal back out of the deepening to a
# point in free space 0.35 m in front of the wall.
name: iiwa-wall-deepening
robot: ../../../../shared/data/robots/iiwa14/iiwa14_spheres_collision.urdf
environment: environment.yaml
tool_link: iiwa_link_7
sensing_links: [iiwa_link_6, iiwa_link_7]
workspace: {min: [0.15, -0.6, 0.15], max: [0.75, 0.6, 1.15]}
q_start: [2.6484, -0.8137, -0.598, -1.741, 1.9174, -1.6325, -0.2471]
q_goal: [2.2964, -1.5909, -1.021, -1.4627, 1.1373, -1.4735, -0.2471]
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
