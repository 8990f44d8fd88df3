# ur5-wall-deepening: the UR5 with its Robotiq 85 gripper (on its 0.91 m pedestal) reaches down into a wall deepening; at the goal the fingertips touch the deepening's left, bottom and back faces (this goal's offset was grown along -x only).
# q_goal: position-only damped-least-squares IK of a point of the hand (a collision sphere's
# centre, or between the fingertips) from random seeds towards the deepening's back-left-bottom
# corner, the offset from the corner grown 1 cm at a time until the configuration is valid,
# 0.1 rad inside the joint limits and touching all three of the corner's faces (goals touching
# two localize the tool along two axes only: the iiwa solved 3/5 with one, 5/5 with this);
# q_start: the same IK continued from q_goal back out of the deepening to a point in free
# space 0.35 m in front of the wall (where that hit a joint limit: from random seeds, the
# solution nearest to q_goal 0.15 rad inside the limits).
name: ur5-wall-deepening
robot: ../../../../shared/data/robots/ur5/ur5_spherized.urdf
environment: environment.yaml
tool_link: tool0
sensing_links: [robotiq_85_base_link, robotiq_85_left_finger_tip_link, robotiq_85_right_finger_tip_link, robotiq_85_left_finger_link, robotiq_85_right_finger_link, robotiq_85_left_knuckle_link, robotiq_85_right_knuckle_link, robotiq_85_left_inner_knuckle_link, robotiq_85_right_inner_knuckle_link]
workspace: {min: [0.10, -0.6, -0.05], max: [0.70, 0.6, 0.95]}
q_start: [-0.7629, -0.2477, 2.372, -1.3002, 1.773, -2.1845]
q_goal: [-1.8435, 0.4861, 1.0034, -1.1626, 2.0143, -2.1845]
parameters:            # wam-wall-deepening's, unchanged (issue 19); sigma 0 on joints that do not move
  particles: 20
  delta_step: 0.05
  epsilon_goal: 0.05   # tool-space (see goal_space)
  goal_space: tool
  gamma: 0.3
  beta_init: 0.3
  alpha: 0.01
  sigma_init: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  robot_radius: 0.0
  orientation_weight: 0.0
