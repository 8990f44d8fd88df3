# Same task as grasping-maze inside the large hall. Start in the top corridor; goal: fingertips on the floor, right finger against the object
# in the bottom corridor (reached through both shelf gaps).
name: grasping-large-maze
robot: gripper.urdf
environment: environment.yaml
tool_link: hand
sensing_links: [finger_left, finger_right]
workspace: {min: [0.3, 0.0, 0.4], max: [51.7, 0.0, 35.7]}
q_start: [6.0, 13.2]
q_goal: [19.495, 0.605]
parameters:            # Table 3.1, 2-DOF gripper column
  # CEET restarts off here: measured, CEET_b seeds 1-10 in 20 s solve 6/10 without and 3/10
  # with the default patience of 1000 iterations (~1.7 s here): between two spheres of this
  # maze's long sequence the search often needs longer than that, and a restart loses it.
  restart_iterations: 0
  particles: 20
  delta_step: 0.05
  epsilon_goal: 0.1
  gamma: 0.3
  beta_init: 0.1
  alpha: 0.1
  sigma_init: [0.2, 0.2]
  sigma_motion: [0.2, 0.2]
  contact_tolerance: 0.01
  range: 3.0
  epsilon_ec: 0.3
  min_sphere_radius: 0.2
  robot_radius: 0.5     # wavefront clearance for the hand around its frame
