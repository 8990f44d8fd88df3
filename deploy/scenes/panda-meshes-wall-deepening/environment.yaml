# Panda arm with the manufacturer's collision meshes (panda_arm_meshes.urdf, base at the origin).
# Laid out like wam-wall-deepening (thesis Fig. 3.8 left): a wall with a 0.40 x 0.40 m
# deepening, 0.12 m deep (front face x = 0.50 m, back face x = 0.62 m, centred at y = 0,
# z = 0.50 m), and a floor. Decision: the wall stands where this robot reaches into the
# deepening with its hand pointing at the wall, as the WAM's rod does in its scene.
obstacles:
  - {name: floor,       type: plane, position: [0, 0, -0.15], extent: [4.0, 4.0]}
  - {name: wall_back,   type: box, position: [0.66, 0, 0.8],     size: [0.08, 2.0, 1.6]}
  - {name: wall_left,   type: box, position: [0.56, -0.6, 0.8],  size: [0.12, 0.8, 1.6]}
  - {name: wall_right,  type: box, position: [0.56, 0.6, 0.8],   size: [0.12, 0.8, 1.6]}
  - {name: wall_bottom, type: box, position: [0.56, 0, 0.15],    size: [0.12, 0.4, 0.30]}
  - {name: wall_top,    type: box, position: [0.56, 0, 1.15],    size: [0.12, 0.4, 0.90]}
