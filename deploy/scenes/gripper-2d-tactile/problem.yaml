# Contingent planning with tactile sensing (thesis Sec. 4.3.1-4.3.2, Fig. 4.5 left, Fig. 4.6):
# from an uncertain start above the object, put the fingers around it with the fingertips on
# the surface (the 1.3 gap leaves 0.15 on either side of the object, within epsilon_goal).
# Fingers and fingertips sense contact, each its own patch; the palm does not.
# sigma_init = sigma_motion = [sigma, sigma], swept over 0.01-0.5 by planner_bench --sigma.
name: gripper-2d-tactile
robot: gripper.urdf
environment: environment.yaml
tool_link: hand
sensing_links: [finger_left, fingertip_left, finger_right, fingertip_right]
sensing: {model: tactile}
workspace: {min: [0.0, 0.0, 0.6], max: [10.0, 0.0, 5.0]}
q_start: [5.0, 3.0]
q_goal: [5.0, 0.605]
parameters:            # Table 4.1, 2D gripper column
  # Thesis Ch. 4's figures (BENCHMARKS.md, "Contingent planners") were measured with the
  # straight-line noise; under Sec. 3.1's (the default) ConCERRT's P(pi) on
  # wam-container-force fell from 1.0 to 0.17-0.87 (issue 18). Kept until they are re-tuned.
  motion_noise: line
  particles: 50        # N
  delta_step: 0.05     # delta_step
  epsilon_goal: 0.2    # epsilon_d
  gamma: 0.7           # gamma
  goal_bias: 0.1       # p(b_g)
  sigma_init: [0.2, 0.2]
  sigma_motion: [0.2, 0.2]
  # implementation parameters (README.md)
  contact_tolerance: 0.01
  range: 2.0
  epsilon_ec: 0.3
  min_sphere_radius: 0.2
  robot_radius: 0.5    # wavefront clearance for the hand around its frame (ConCET)
