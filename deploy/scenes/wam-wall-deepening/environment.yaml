# wam-wall-deepening (thesis Fig. 3.8 left): a wall in front of the WAM (front face at
# x = 0.75 m) with a 0.16 x 0.16 m deepening, 0.12 m deep, centred at y = 0, z = 0.70 m.
obstacles:
  - {name: floor,       type: plane, position: [0, 0, -0.15], extent: [4.0, 4.0]}
  - {name: wall_back,   type: box, position: [0.91, 0, 0.8],     size: [0.08, 2.0, 1.6]}
  - {name: wall_left,   type: box, position: [0.81, -0.54, 0.8], size: [0.12, 0.92, 1.6]}
  - {name: wall_right,  type: box, position: [0.81, 0.54, 0.8],  size: [0.12, 0.92, 1.6]}
  - {name: wall_bottom, type: box, position: [0.81, 0, 0.31],    size: [0.12, 0.16, 0.62]}
  - {name: wall_top,    type: box, position: [0.81, 0, 1.19],    size: [0.12, 0.16, 0.82]}
