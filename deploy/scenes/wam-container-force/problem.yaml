name: wam-container-force
robot: wam7.urdf
environment: environment.yaml
tool_link: tip
sensing_links: [rod, tip]
sensing: {model: force, patches: {rod: rod, tip: rod}}
workspace: {min: [0.25, -0.25, 0.3], max: [0.75, 0.25, 0.9]}
q_start: [-0.01234, 0.1889, 0.01643, 1.457, -3.145, -1.495, 0.004029]
q_goal: [0.03188, 0.6559, -0.2272, 1.532, -2.975, -0.9731, -0.2439]
parameters:
  # Thesis Ch. 4's figures (BENCHMARKS.md, "Contingent planners") were measured with the
  # straight-line noise; under Sec. 3.1's (the default) ConCERRT's P(pi) on
  # wam-container-force fell from 1.0 to 0.17-0.87 (issue 18). Kept until they are re-tuned.
  motion_noise: line
  particles: 40
  delta_step: 0.05
  epsilon_goal: 0.03
  goal_space: tool
  gamma: 0.9
  goal_bias: 0.1
  sigma_init: 0.0
  sigma_motion: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.0]
  contact_tolerance: 0.005
  range: 0.5
  epsilon_ec: 0.05
  min_sphere_radius: 0.03
  robot_radius: 0.0
  orientation_weight: 0.0
