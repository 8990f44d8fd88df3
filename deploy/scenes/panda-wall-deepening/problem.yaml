# panda-wall-deepening: the Panda with its hand (the fingers half open and still) reaches into a wall deepening; at the goal the hand touches the back and bottom faces of the deepening, its left finger the back face, its right finger the left face.
# q_goal: position-only damped-least-squares IK of a point of the hand (a collision sphere's
# centre, or between the fingertips) from random seeds towards the deepening's back-left-bottom
# corner, the offset from the corner grown 1 cm at a time until the configuration is valid,
# 0.1 rad inside the joint limits and touching all three of the corner's faces (goals touching
# two localize the tool along two axes only: the iiwa solved 3/5 with one, 5/5 with this);
# q_start: the same IK continued from q_goal back out of the deepening to a point in free
# space 0.35 m in front of the wall (where that hit a joint limit: from random seeds, the
# solution nearest to q_goal 0.15 rad inside the limits).
name: panda-wall-deepening
robot: ../../../../shared/data/robots/panda/panda_arm_hand.urdf
environment: environment.yaml
tool_link: panda_hand
sensing_links: [panda_hand, panda_leftfinger, panda_rightfinger]
# The hand and its fingers sense as one body (the Panda senses contact through its joint
# torques, not per finger): contact states are per patch. Without it CEET_b solved 0/3 here,
# the hand touching a face in some particles and a finger in others (BENCHMARKS.md).
sensing: {model: contact_state, patches: {panda_hand: hand, panda_leftfinger: hand, panda_rightfinger: hand}}
workspace: {min: [0.10, -0.6, 0.05], max: [0.70, 0.6, 1.05]}
q_start: [-0.1998, -1.4437, 0.8608, -2.483, -1.3197, 2.3265, -0.3738, 0.02, 0.02]
q_goal: [-2.0331, -1.5663, 1.2171, -2.2693, -1.0436, 3.6013, 1.2197, 0.02, 0.02]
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
