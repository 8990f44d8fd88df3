# grasping-maze (thesis Fig. 3.7 middle): the grasping POMDP task inside an S-shaped maze,
# x in [0, 24], z in [0, 16] (the thesis layout scaled so that the 1 m wide hand and the
# Table 3.1 noise fit the corridors). Two shelves make three corridors; the goal is in the
# bottom one. Faces the gripper can reach: 15 (floor, ceiling, 2 walls, 3 per shelf, 3 of
# the alcove block, object left/top); the 3 alcove faces are task irrelevant (thesis: 3/21).
# Irrelevant volume: the dead-end alcove behind the start, ~5 % of the free area (thesis:
# 13 %) -- the numbers are approximate, not measured from the thesis' figure.
obstacles:
  - {name: floor,      type: box, position: [12, 0, -1], size: [28, 2, 2]}
  - {name: ceiling,    type: box, position: [12, 0, 17],  size: [28, 2, 2]}
  - {name: left_wall,  type: box, position: [-1, 0, 8], size: [2, 2, 20]}
  - {name: right_wall, type: box, position: [25, 0, 8], size: [2, 2, 20]}
  - {name: shelf_top,  type: box, position: [8, 0, 10.4],  size: [16, 2, 0.8]}   # gap on the right (x > 16)
  - {name: shelf_mid,  type: box, position: [16, 0, 5.6],  size: [16, 2, 0.8]}   # gap on the left (x < 8)
  - {name: alcove,     type: box, position: [3.2, 0, 14.4],  size: [0.8, 2, 3.2]}   # dead end behind the start
  - {name: object,     type: box, position: [22, 0, 1.2], size: [4, 2, 2.4]}
