# wam-wall-deepening (thesis Fig. 3.8 left): a wall in front of the WAM (front face at
# x = 0.75 m) with a 0.40 x 0.40 m deepening, 0.12 m deep, centred at y = 0, z = 0.70 m.
# Decision (the thesis gives no dimensions): the opening is sized to the belief. With
# sigma_init = sigma_motion = 0.02 rad per joint the rod tip's spread is ~3 cm (sd) at the
# start and 8-14 cm (largest particle distance from the mean) after the approach; in the
# 0.16 m opening of the first version every guarded move into it ended with particles on
# different faces or edges, so no conformant plan existed without localizing on the front
# faces first (services/motion_planner/bench/RESULTS.md).
obstacles:
  - {name: floor,       type: plane, position: [0, 0, -0.15], extent: [4.0, 4.0]}
  - {name: wall_back,   type: box, position: [0.91, 0, 0.8],     size: [0.08, 2.0, 1.6]}
  - {name: wall_left,   type: box, position: [0.81, -0.6, 0.8],  size: [0.12, 0.8, 1.6]}
  - {name: wall_right,  type: box, position: [0.81, 0.6, 0.8],   size: [0.12, 0.8, 1.6]}
  - {name: wall_bottom, type: box, position: [0.81, 0, 0.25],    size: [0.12, 0.4, 0.5]}
  - {name: wall_top,    type: box, position: [0.81, 0, 1.25],    size: [0.12, 0.4, 0.7]}
