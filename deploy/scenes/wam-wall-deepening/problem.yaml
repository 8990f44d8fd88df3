# Reach from free space into the deepening: the goal puts the rod tip into the deepening's
# bottom-left-back corner (back face x = 0.87, bottom z = 0.50, side y = -0.20), where the
# three faces localize it.
name: wam-wall-deepening
robot: wam7.urdf
environment: environment.yaml
tool_link: tip
sensing_links: [rod, tip]
workspace: {min: [0.2, -0.6, 0.3], max: [0.9, 0.6, 1.3]}
q_start: [0.3544, -0.006553, 0.08964, 1.415, -0.1233, -0.07682, 0.05174]
q_goal: [-0.2393, 0.5622, 0.02144, 1.753, -0.1165, -0.4238, 0.05174]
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
  # Decision: STEER drags the tool position only. SAMPLE draws the orientation uniformly
  # (Sec. 3.2.3); steering the rod toward uniform orientations ran the wrist into its joint
  # limits (STEER targets at j6 = -1.6, j7 = 3.0; ~40 % of the CONNECTs from the deepening's
  # entrance failed on joint limits) and CEET_b never entered the deepening. The rod's
  # spherical tip makes the same contacts whatever its orientation.
  orientation_weight: 0.0
