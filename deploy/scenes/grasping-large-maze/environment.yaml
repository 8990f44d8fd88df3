# grasping-large-maze (thesis Fig. 3.7 right): the grasping-maze (x in [0, 24], z in [0, 16])
# inside a large hall (x in [0, 52], z in [0, 36]). The maze roof has two large openings
# into the hall above; the hall and the area right of the maze are task irrelevant and
# cluttered with pillars. Measured by bench/scene_stats (H = 0.05): 82.4 % of the free area
# and 30 of 42 surfaces less relevant (thesis: 81 %, 32/51); grasping-large-maze-thesis has
# the thesis' numbers.
obstacles:
  - {name: floor,      type: box, position: [26, 0, -1], size: [56, 2, 2]}
  - {name: ceiling,    type: box, position: [26, 0, 37], size: [56, 2, 2]}
  - {name: left_wall,  type: box, position: [-1, 0, 18],  size: [2, 2, 40]}
  - {name: right_wall, type: box, position: [53, 0, 18],  size: [2, 2, 40]}
  # maze: roof with two openings (x in [0.4, 4.8] and [19.2, 23.6]), right wall
  - {name: roof_mid,   type: box, position: [12, 0, 16.4],   size: [14.4, 2, 0.8]}
  - {name: roof_right_end, type: box, position: [24, 0, 16.4], size: [0.8, 2, 0.8]}
  - {name: maze_wall,  type: box, position: [24.4, 0, 8],  size: [0.8, 2, 16]}
  - {name: shelf_top,  type: box, position: [8, 0, 10.4],   size: [16, 2, 0.8]}
  - {name: shelf_mid,  type: box, position: [16, 0, 5.6],   size: [16, 2, 0.8]}
  - {name: alcove,     type: box, position: [3.2, 0, 14],   size: [0.8, 2, 3.2]}
  - {name: object,     type: box, position: [22, 0, 1.2],  size: [4, 2, 2.4]}
  # clutter in the irrelevant hall
  - {name: pillar_1,   type: box, position: [8, 0, 24],  size: [2, 2, 6]}
  - {name: pillar_2,   type: box, position: [18, 0, 29],  size: [3, 2, 2]}
  - {name: pillar_3,   type: box, position: [28, 0, 22], size: [2, 2, 4]}
  - {name: pillar_4,   type: box, position: [38, 0, 28], size: [4, 2, 2]}
  - {name: pillar_5,   type: box, position: [44, 0, 18],  size: [2, 2, 4]}
  - {name: pillar_6,   type: box, position: [34, 0, 8],  size: [3, 2, 4]}
  - {name: pillar_7,   type: box, position: [45, 0, 4],  size: [2, 2, 8]}
