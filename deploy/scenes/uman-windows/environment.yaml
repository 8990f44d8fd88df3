# uman-windows (thesis Fig. 3.8 right): a wall (front face x = 1.0 m, 0.15 m thick) with two
# 0.3 x 0.3 m windows centred at z = 1.1 m: window A (y = -0.5) goes through the wall,
# window B (y = +0.5) is closed at the back (x = 1.12) so the arm can be localized in it.
obstacles:
  - {name: wall_below,  type: box, position: [1.075, 0, 0.475],     size: [0.15, 3.0, 0.95]}
  - {name: wall_above,  type: box, position: [1.075, 0, 1.625],     size: [0.15, 3.0, 0.75]}
  - {name: wall_left,   type: box, position: [1.075, -1.075, 1.1],  size: [0.15, 0.85, 0.3]}
  - {name: wall_middle, type: box, position: [1.075, 0, 1.1],       size: [0.15, 0.7, 0.3]}
  - {name: wall_right,  type: box, position: [1.075, 1.075, 1.1],   size: [0.15, 0.85, 0.3]}
  - {name: window_b_back, type: box, position: [1.135, 0.5, 1.1],   size: [0.03, 0.3, 0.3]}
