# A table (0.8 x 0.6 m, top at 0.72 m) against a wall along its +y side, one cylinder
# standing in the open and a pile of five cubes against the wall.
camera:
  look_at: {eye: [0.05, -0.1, 2.1], target: [0, 0, 0.72]}
noise: {sigma_m: 0.001, sigma_quadratic: 0.001, dropout: 0.02, seed: 3}
ground_z: 0.0
tables:
  - name: table
    pose: {xyz: [0, 0, 0.72]}
    size: [0.8, 0.6]
    thickness: 0.03
walls:
  - name: back_wall
    pose: {xyz: [0, 0.31, 0]}
    size: [1.2, 1.1]
    thickness: 0.02
objects:
  - {type: cylinder, pose: {xyz: [-0.15, -0.1, 0.7455]}}
  - {type: cube, pile: cubes, pose: {xyz: [0.10, 0.2725, 0.743]}}
  - {type: cube, pile: cubes, pose: {xyz: [0.147, 0.2725, 0.743]}}
  - {type: cube, pile: cubes, pose: {xyz: [0.194, 0.2725, 0.743]}}
  - {type: cube, pile: cubes, pose: {xyz: [0.10, 0.2255, 0.743]}}
  - {type: cube, pile: cubes, pose: {xyz: [0.147, 0.2255, 0.743]}}
