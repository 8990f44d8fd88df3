# grasping-maze (thesis Fig. 3.7 middle): the grasping POMDP problem inside an S-shaped maze
# (x in [0, 24], z in [0, 16]; the thesis geometry scaled so that the 1 m wide hand and Table 3.1 noise fit the corridors). Two shelves make three corridors; a dead-end alcove at the
# top left (behind the start, x < 3.2) and the block hanging from the ceiling are task
# irrelevant. Surfaces reachable by the gripper: 19 (floor, 2 walls x 3 corridor sections,
# ceiling, 2 x 3 shelf faces, object left/top, alcove block 3); 3 of them (alcove block)
# irrelevant; irrelevant volume ~13 % (alcove and the region right of the object above it).
obstacles:
  - {name: floor,      type: box, position: [12, 0, -1], size: [28, 2, 2]}
  - {name: ceiling,    type: box, position: [12, 0, 17],  size: [28, 2, 2]}
  - {name: left_wall,  type: box, position: [-1, 0, 8], size: [2, 2, 20]}
  - {name: right_wall, type: box, position: [25, 0, 8], size: [2, 2, 20]}
  - {name: shelf_top,  type: box, position: [8, 0, 10.4],  size: [16, 2, 0.8]}   # gap on the right (x > 16)
  - {name: shelf_mid,  type: box, position: [16, 0, 5.6],  size: [16, 2, 0.8]}   # gap on the left (x < 8)
  - {name: alcove,     type: box, position: [3.2, 0, 14.4],  size: [0.8, 2, 3.2]}   # dead end behind the start
  - {name: object,     type: box, position: [22, 0, 1.2], size: [4, 2, 2.4]}
