# gripper-2d-tactile (thesis Fig. 4.5 left): an object (1.0 wide, 0.5 high) on a support
# surface that reaches far beyond the gripper's range on both sides -- no outer walls
# (Sec. 4.3.1: unlike Hsiao et al. 2007's problem, nothing bounds the workspace).
obstacles:
  - {name: surface, type: box, position: [5.0, 0, -0.5], size: [40.0, 2.0, 1.0]}
  - {name: object,  type: box, position: [5.0, 0, 0.25], size: [1.0, 2.0, 0.5]}
