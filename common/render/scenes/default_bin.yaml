# The Sec. 7.2.2 bin (0.595 x 0.395 m, walls 0.18 m) on the floor, a pile of seven
# tennis balls in its (-x, -y) corner, a Kinect-class camera 1.15 m above.
camera:
  width: 640
  height: 480
  fx: 525
  fy: 525
  cx: 319.5
  cy: 239.5
  look_at: {eye: [0.05, -0.08, 1.15], target: [0, 0, 0]}
noise: {sigma_m: 0.0008, sigma_quadratic: 0.0012, dropout: 0.01, seed: 7}
ground_z: 0.0
bins:
  - name: bin
    pose: {xyz: [0, 0, 0.01], yaw_deg: 0}
    inner_size: [0.595, 0.395]
    wall_height: 0.18
    wall_thickness: 0.01
    floor_thickness: 0.01
objects:
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.2105, -0.1180, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.1545, -0.1180, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.2665, -0.1180, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.1825, -0.0695, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.2385, -0.0695, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.1825, -0.1665, 0.0375]}}
  - {type: tennis_ball_60g, pile: pile, pose: {xyz: [-0.2385, -0.1665, 0.0375]}}
