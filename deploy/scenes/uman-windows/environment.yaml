# uman-windows (thesis Fig. 3.8 right): a wall (front face x = 1.0 m, 0.15 m thick) with two
# 0.7 x 0.7 m windows centred at z = 1.1 m: window A (y = -0.55) goes through the wall,
# window B (y = +0.55) is closed at the back (x = 1.12) so the arm can be localized in it.
# Decision (the thesis gives no dimensions): the windows are sized to the belief. The rod
# tip's spread is ~5 cm (sd) at the start and 10-15 cm (largest particle distance from the
# mean) after the base has crossed to window B; in 0.3 m windows 0.6 % of single start
# samples already touched the frame, and in 0.5 m ones CEET_b's guarded moves into window B
# mostly ended with particles on the rim's edges (2 of 4 runs solved in 60 s, against 4 of 4
# at 0.7 m; services/motion_planner/bench/RESULTS.md).
obstacles:
  - {name: wall_below,  type: box, position: [1.075, 0, 0.375],     size: [0.15, 3.0, 0.75]}
  - {name: wall_above,  type: box, position: [1.075, 0, 1.725],     size: [0.15, 3.0, 0.55]}
  - {name: wall_left,   type: box, position: [1.075, -1.2, 1.1],    size: [0.15, 0.6, 0.7]}
  - {name: wall_middle, type: box, position: [1.075, 0, 1.1],       size: [0.15, 0.4, 0.7]}
  - {name: wall_right,  type: box, position: [1.075, 1.2, 1.1],     size: [0.15, 0.6, 0.7]}
  - {name: window_b_back, type: box, position: [1.135, 0.55, 1.1],  size: [0.03, 0.7, 0.7]}
