# grasping-pomdp (Hsiao et al. 2007 as used in thesis Fig. 3.7 left): a room with an object
# (box) resting on the floor against the right wall. Surfaces the gripper can reach: floor,
# left wall, right wall above the object, object left side, object top = 5, all task
# relevant (0/5 irrelevant, ~0 % irrelevant volume).
obstacles:
  - {name: floor,      type: box, position: [5.0, 0, -0.5], size: [12.0, 2.0, 1.0]}
  - {name: left_wall,  type: box, position: [-0.5, 0, 3.0], size: [1.0, 2.0, 8.0]}
  - {name: right_wall, type: box, position: [10.5, 0, 3.0], size: [1.0, 2.0, 8.0]}
  - {name: object,     type: box, position: [8.5, 0, 0.75], size: [3.0, 2.0, 1.5]}
