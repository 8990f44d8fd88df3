# grasping-maze-thesis (thesis Fig. 3.7 middle, with Sec. 3.3.1's proportions): "we increased
# the volume of less relevant regions from 0% to 13% ... increasing the number of less
# relevant surfaces and the total number of surfaces from 0/5 to 3/21". grasping-maze's S-maze
# (x in [0, 24], z in [0, 16], three corridors, goal in the bottom one) with:
# - a pocket at the top corridor's left end behind a partition hanging from the ceiling; its
#   mouth (2 m between partition and shelf, 1.1 m of C-space for the 0.9 m tall hand) is a
#   neck a quarter as wide as the pocket, so the pocket is a dead-end room. Its own faces --
#   pocket_wall/+x, pocket_floor/+z, partition/-x -- are the 3 less-relevant surfaces (the left
#   wall and the top shelf are split for that: the fingers touch each box face as one surface);
# - a block hanging into each corridor from its ceiling (two in the bottom one), so that the
#   route has 18 surfaces. (Low bumps on the corridor floors instead cut the slides along
#   them: CERRT and CET then solved 0 of 3 in 30 s.)
# Measured, services/motion_planner/bench/scene_stats (definitions in its header), H = 0.05:
#   free_area_m2 266.8, less_relevant_fraction 0.131, surfaces 21, less_relevant_surfaces 3
#   (H = 0.025 / 0.1: 0.130 / 0.131, 21/3; neck ratio 0.4-0.6: the same).
# The mouth is not for the planners: the route never enters the pocket. Corridors are as in
# grasping-maze (4-5.2 m tall, >= 3 m under a hanging block) for the 1 m hand and Table 3.1's
# noise.
obstacles:
  - {name: floor,       type: box, position: [12, 0, -1],    size: [28, 2, 2]}
  - {name: ceiling,     type: box, position: [12, 0, 17],    size: [28, 2, 2]}
  - {name: left_wall,   type: box, position: [-1, 0, 4.4],   size: [2, 2, 12.8]}
  - {name: pocket_wall, type: box, position: [-1, 0, 14.4],  size: [2, 2, 7.2]}
  - {name: right_wall,  type: box, position: [25, 0, 8],     size: [2, 2, 20]}
  - {name: shelf_top,   type: box, position: [12.35, 0, 10.4], size: [7.3, 2, 0.8]}
  - {name: pocket_floor, type: box, position: [4.35, 0, 10.4], size: [8.7, 2, 0.8]}
  - {name: partition,   type: box, position: [9.7, 0, 14.4], size: [2, 2, 3.2]}
  - {name: shelf_mid,   type: box, position: [16, 0, 5.6],   size: [16, 2, 0.8]}
  - {name: stalactite,  type: box, position: [17.8, 0, 15.3], size: [0.6, 2, 1.4]}
  - {name: stalactite_mid, type: box, position: [12, 0, 9.5], size: [0.6, 2, 1.0]}
  - {name: stalactite_low, type: box, position: [14, 0, 4.7], size: [0.6, 2, 1.0]}
  - {name: stalactite_low2, type: box, position: [10, 0, 4.7], size: [0.6, 2, 1.0]}
  - {name: object,      type: box, position: [22, 0, 1.2],   size: [4, 2, 2.4]}
