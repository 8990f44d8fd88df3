# wam-container-force (thesis Fig. 4.5 right): an open container in front of the WAM with a
# box (the thesis' yellow obstacle) standing in its far left corner. Decision (the thesis
# gives no dimensions): inner floor 0.36 x 0.40 m at z = 0.30, walls 0.02 m thick and 0.20 m
# high, the box 0.10 x 0.12 x 0.12 m against the far wall and the left wall; the goal is the
# corner the box's right face makes with the far wall and the floor, where three contact
# normals localize the rod's tip.
obstacles:
  - {name: floor,           type: plane, position: [0, 0, -0.15], extent: [4.0, 4.0]}
  - {name: container_floor, type: box, position: [0.48, 0, 0.28],    size: [0.40, 0.44, 0.04]}
  - {name: wall_far,        type: box, position: [0.67, 0, 0.40],    size: [0.02, 0.44, 0.20]}
  - {name: wall_near,       type: box, position: [0.29, 0, 0.40],    size: [0.02, 0.44, 0.20]}
  - {name: wall_left,       type: box, position: [0.48, -0.21, 0.40], size: [0.36, 0.02, 0.20]}
  - {name: wall_right,      type: box, position: [0.48, 0.21, 0.40],  size: [0.36, 0.02, 0.20]}
  - {name: box,             type: box, position: [0.61, -0.14, 0.36], size: [0.10, 0.12, 0.12]}
