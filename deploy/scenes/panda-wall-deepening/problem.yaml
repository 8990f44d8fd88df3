# panda-wall-deepening: the Panda with its hand (the fingers half open and still) reaches into a wall deepening; at the goal the hand touches the back and bottom faces of the deepening, 2 cm from its left face.
# q_goal: position-only damped-least-squares IK of the hand's centre point from random seeds,
# the hand pointing into the wall, the nearest point to the back-left-bottom corner whose
# configuration is valid, 0.1 rad inside the joint limits and touching two of the corner's
# faces or more; q_start: the same IK continued from q_goal back out of the deepening to a
# point in free space 0.35 m in front of the wall.
name: panda-wall-deepening
robot: ../../../../shared/data/robots/panda/panda_arm_hand.urdf
environment: environment.yaml
tool_link: panda_hand
sensing_links: [panda_hand, panda_leftfinger, panda_rightfinger]
workspace: {min: [0.10, -0.6, 0.05], max: [0.70, 0.6, 1.05]}
q_start: [1.4733, -0.4192, 0.1869, -2.4674, -1.7525, 0.6266, 1.0839, 0.02, 0.02]
q_goal: [1.3212, -0.3845, -1.3499, -2.2799, -1.9985, 2.0211, 1.0839, 0.02, 0.02]
parameters:            # wam-wall-deepening's, unchanged (issue 19); sigma 0 on joints that do not move
  particles: 20
  delta_step: 0.05
  epsilon_goal: 0.05   # tool-space (see goal_space)
  goal_space: tool
  gamma: 0.3
  beta_init: 0.3
  alpha: 0.01
  sigma_init: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0, 0]
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0, 0]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  robot_radius: 0.0
  orientation_weight: 0.0
