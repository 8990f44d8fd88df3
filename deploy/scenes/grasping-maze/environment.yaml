# grasping-maze (thesis Fig. 3.7 middle): the grasping POMDP task inside an S-shaped maze,
# x in [0, 24], z in [0, 16] (the thesis layout scaled so that the 1 m wide hand and the
# Table 3.1 noise fit the corridors). Two shelves make three corridors; the goal is in the
# bottom one; a dead-end alcove behind the start. Measured by bench/scene_stats (H = 0.05):
# 3.2 % of the free area and 1 of 11 surfaces less relevant (thesis: 13 %, 3/21);
# grasping-maze-thesis has the thesis' numbers.
obstacles:
  - {name: floor,      type: box, position: [12, 0, -1], size: [28, 2, 2]}
  - {name: ceiling,    type: box, position: [12, 0, 17],  size: [28, 2, 2]}
  - {name: left_wall,  type: box, position: [-1, 0, 8], size: [2, 2, 20]}
  - {name: right_wall, type: box, position: [25, 0, 8], size: [2, 2, 20]}
  - {name: shelf_top,  type: box, position: [8, 0, 10.4],  size: [16, 2, 0.8]}   # gap on the right (x > 16)
  - {name: shelf_mid,  type: box, position: [16, 0, 5.6],  size: [16, 2, 0.8]}   # gap on the left (x < 8)
  - {name: alcove,     type: box, position: [3.2, 0, 14.4],  size: [0.8, 2, 3.2]}   # dead end behind the start
  - {name: object,     type: box, position: [22, 0, 1.2], size: [4, 2, 2.4]}
