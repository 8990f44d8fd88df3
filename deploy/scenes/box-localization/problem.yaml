# Box localization by touch (thesis Sec. 4.3.3, Figs. 4.9-4.10, Table 4.1 real-robot column):
# the hand must end centred in front of the box with both fingertips on its front face. Where
# the box stands relative to the hand is uncertain by sigma_init = 3 cm sideways (the thesis
# moved it 0, 2, 4 and 6 cm either way); only the index and little fingers sense contact, each
# its own patch, and no slides are planned (soft fingers do not slide reliably).
# Evaluated by replaying one policy against displaced boxes:
#   planner_bench --scene box-localization --planner concerrt --validate 20 --exact-start \
#     --displace box=-0.06,0,0 ... --displace box=0.06,0,0
name: box-localization
robot: hand.urdf
environment: environment.yaml
tool_link: hand
sensing_links: [index_finger, little_finger]
sensing: {model: tactile, patches: {index_finger: index, little_finger: little}}
workspace: {min: [-0.3, -0.1, 0.0], max: [0.3, 0.4, 0.0]}
q_start: [0.0, 0.0]
q_goal: [0.0, 0.198]
parameters:            # Table 4.1, 7D real robot column, in metres for the planar hand
  # Thesis Ch. 4's figures (BENCHMARKS.md, "Contingent planners") were measured with the
  # straight-line noise; under Sec. 3.1's (the default) ConCERRT's P(pi) on
  # wam-container-force fell from 1.0 to 0.17-0.87 (issue 18). Kept until they are re-tuned.
  motion_noise: line
  particles: 100       # N
  delta_step: 0.005    # the thesis' 0.5 is in its joint units; 5 mm resolves the 2 cm fingers
  epsilon_goal: 0.035  # epsilon_d [m]
  goal_space: tool
  gamma: 0.85          # gamma
  goal_bias: 0.3       # p(b_g)
  sigma_init: [0.03, 0.005]
  sigma_motion: [0.01, 0.01]
  slides: off
  # implementation parameters (README.md)
  contact_tolerance: 0.003
  range: 0.1
  epsilon_ec: 0.02
  min_sphere_radius: 0.02
  robot_radius: 0.07
