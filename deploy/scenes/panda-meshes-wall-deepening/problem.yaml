# panda-meshes-wall-deepening: the Panda arm without its hand, with the manufacturer's collision meshes (STL), reaches into a wall deepening; at the goal link 6 touches the back and bottom faces of the deepening and link 7 its left face.
# q_goal: position-only damped-least-squares IK of a point of the hand (a collision sphere's
# centre, or between the fingertips) from random seeds towards the deepening's back-left-bottom
# corner, the offset from the corner grown 1 cm at a time until the configuration is valid,
# 0.1 rad inside the joint limits and touching all three of the corner's faces (goals touching
# two localize the tool along two axes only: the iiwa solved 3/5 with one, 5/5 with this);
# q_start: the same IK continued from q_goal back out of the deepening to a point in free
# space 0.35 m in front of the wall (where that hit a joint limit: from random seeds, the
# solution nearest to q_goal 0.15 rad inside the limits).
name: panda-meshes-wall-deepening
robot: ../../../../shared/data/robots/panda/panda_arm_meshes.urdf
environment: environment.yaml
tool_link: panda_link8
sensing_links: [panda_link6, panda_link7]
workspace: {min: [0.10, -0.6, 0.05], max: [0.70, 0.6, 1.05]}
q_start: [-0.4734, -1.3132, 0.8858, -2.569, -2.4233, 0.1565, 2.1155]
q_goal: [-0.9574, 0.4506, 0.9312, -2.0805, -2.5692, 0.7208, 2.1155]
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
