# grasping-large-maze-thesis (thesis Fig. 3.7 right, with Sec. 3.3.1's proportions): "we
# increased the volume of less relevant regions from 0% to 13% and 81% ... and the total number
# of surfaces from 0/5 to 3/21 and 32/51"; CERRT "spent too much time exploring the two large
# openings at the top". The maze of grasping-maze (x in [0, 24], z in [0, 16], no pocket) under
# a roof with two large openings (x in [0, 4.4] and [19.2, 23.6]) into the hall above
# (x in [0, 52], z in [0, 36]), which a divider splits into two rooms: A above the left
# opening, B above the right one and down beside the maze. Each room is entered through its
# opening only, so both are dead ends (an opening 3.4 m wide in C-space, a room >= 11 m), and
# the route stays in the maze. Room A has two shelves on its walls, B six pillars and a lamp
# hanging from the ceiling (3 faces each, 2 for the lamp and the shelves); the left wall is
# split at z = 22 so that room A's part is a face of its own.
# Measured, services/motion_planner/bench/scene_stats (definitions in its header), H = 0.05:
#   free_area_m2 1529.9, less_relevant_fraction 0.813, surfaces 51, less_relevant_surfaces 32
#   (H = 0.025 / 0.1: 0.813 / 0.813, 51/32; neck ratio 0.4-0.6: the same).
# The 19 relevant surfaces: floor, left wall, maze wall, the shelves' tops and free ends (the
# top shelf in two boxes, two tops), the roof's opening edges, a step in the middle corridor's
# corner and two hanging blocks (as in grasping-maze-thesis, for the route's surface count; no
# bumps on corridor floors, which cut the slides), the object's side and top.
obstacles:
  - {name: floor,       type: box, position: [26, 0, -1],     size: [56, 2, 2]}
  - {name: ceiling,     type: box, position: [26, 0, 37],     size: [56, 2, 2]}
  - {name: left_wall,   type: box, position: [-1, 0, 10],     size: [2, 2, 24]}
  - {name: left_wall_upper, type: box, position: [-1, 0, 29], size: [2, 2, 14]}
  - {name: right_wall,  type: box, position: [53, 0, 18],     size: [2, 2, 40]}
  - {name: roof_mid,    type: box, position: [11.8, 0, 16.4], size: [14.8, 2, 0.8]}
  - {name: roof_right,  type: box, position: [24.2, 0, 16.4], size: [1.2, 2, 0.8]}
  - {name: maze_wall,   type: box, position: [24.4, 0, 8],    size: [0.8, 2, 16]}
  - {name: shelf_top_left, type: box, position: [4, 0, 10.4], size: [8, 2, 0.8]}
  - {name: shelf_top,   type: box, position: [12, 0, 10.4],   size: [8, 2, 0.8]}
  - {name: shelf_mid,   type: box, position: [16, 0, 5.6],    size: [16, 2, 0.8]}
  - {name: step_mid,    type: box, position: [23.4, 0, 6.25], size: [1.2, 2, 0.5]}
  - {name: stalactite,  type: box, position: [6.3, 0, 9.5],    size: [0.6, 2, 1.0]}
  - {name: stalactite_low, type: box, position: [12, 0, 4.7], size: [0.6, 2, 1.0]}
  - {name: object,      type: box, position: [22, 0, 1.2],    size: [4, 2, 2.4]}
  - {name: divider,     type: box, position: [12.4, 0, 26.4], size: [0.8, 2, 19.2]}
  - {name: shelf_a1,    type: box, position: [1.5, 0, 30.3],  size: [3, 2, 0.6]}
  - {name: shelf_a2,    type: box, position: [10.5, 0, 33.3], size: [3, 2, 0.6]}
  - {name: pillar_b1,   type: box, position: [20, 0, 24],     size: [3, 2, 2]}
  - {name: pillar_b2,   type: box, position: [30, 0, 30],     size: [2, 2, 3]}
  - {name: pillar_b3,   type: box, position: [40, 0, 22],     size: [4, 2, 2]}
  - {name: pillar_b4,   type: box, position: [34, 0, 8],      size: [3, 2, 4]}
  - {name: pillar_b5,   type: box, position: [45, 0, 3],      size: [2, 2, 6]}
  - {name: pillar_b6,   type: box, position: [46, 0, 12],     size: [3, 2, 2]}
  - {name: lamp,        type: box, position: [22, 0, 34.5],   size: [1, 2, 3]}
