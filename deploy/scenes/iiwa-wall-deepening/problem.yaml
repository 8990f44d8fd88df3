# iiwa-wall-deepening: the KUKA iiwa14 (no hand: its flange link senses) reaches into a wall deepening; at the goal the flange sits in the back-left-bottom corner, touching all three faces.
# q_goal: position-only damped-least-squares IK of a point of the hand (a collision sphere's
# centre, or between the fingertips) from random seeds towards the deepening's back-left-bottom
# corner, the offset from the corner grown 1 cm at a time until the configuration is valid,
# 0.1 rad inside the joint limits and touching all three of the corner's faces (goals touching
# two localize the tool along two axes only: the iiwa solved 3/5 with one, 5/5 with this);
# q_start: the same IK continued from q_goal back out of the deepening to a point in free
# space 0.35 m in front of the wall (where that hit a joint limit: from random seeds, the
# solution nearest to q_goal 0.15 rad inside the limits).
name: iiwa-wall-deepening
robot: ../../../../shared/data/robots/iiwa14/iiwa14_spheres_collision.urdf
environment: environment.yaml
tool_link: iiwa_link_7
sensing_links: [iiwa_link_6, iiwa_link_7]
workspace: {min: [0.15, -0.6, 0.15], max: [0.75, 0.6, 1.15]}
q_start: [-0.0329, -0.4819, 0.6841, -1.8333, 2.6652, -0.7054, 1.2524]
q_goal: [0.4787, 0.8479, -1.0144, -1.5766, -2.1005, 0.1464, -1.7395]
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
