# Perception service configuration (services/perception/detector.hpp, DetectorConfig).
# Every key is optional; the values below are the defaults. Units: metres, degrees.
# Frames: the world frame W has z up (against gravity).

world_frame: world
# X_W<frame> for every frame_id a cloud may arrive in (pose: xyz + rpy_deg | quat_wxyz |
# look_at: a target point for an optical frame). A cloud in an unlisted frame is rejected
# with error "unknown_frame". The embedded demo camera: 1.15 m above the Sec. 7.2.2 bin.
frames:
  camera_depth_optical_frame: {xyz: [0.05, -0.08, 1.15], look_at: [0.0, 0.0, 0.0]}
# frame: use the frame's pose (above). scene: estimate "up" from the scene, for recorded
# scans without extrinsics: the largest plane (image up breaks ties), or with up_hint
# (sensor frame; [0, -1, 0] = image up for optical frames) the largest within 60 deg of it.
gravity: frame
up_hint: []

input:
  organized_stride: 3       # organized clouds: every n-th pixel in u and v (640x480 -> 214x160)
  voxel_leaf_m: 0.01        # unorganized clouds: PCL voxel grid leaf (0 = off)
  max_range_m: 4.0          # from the sensor
  crop_min: [-1000, -1000, -1000]   # world-frame crop box
  crop_max: [1000, 1000, 1000]

planes:
  ransac_points: 3000       # RANSAC hypotheses are scored on this many points, inliers on all
  ransac_iterations: 400
  distance_m: 0.006         # inlier band (refits use half of it)
  horizontal_tolerance_deg: 10
  vertical_tolerance_deg: 6  # walls: face within this of vertical (raise it for sloped bin sides; the angle is measured)
  max_horizontal_planes: 5
  min_support_fraction: 0.04   # of the filtered points
  min_platform_m: 0.35      # a plane on the support replaces it if this large (short side) or walled
  max_walls: 6
  min_wall_points: 60
  min_wall_height_m: 0.08   # above the support surface; lower vertical faces are objects
  min_wall_length_m: 0.12
  max_wall_gap_m: 0.05      # wall foot to support surface (height and horizontal)
  max_wall_thickness_m: 0.03  # a vertical face whose top reaches farther back is an object's side
  connect_cell_m: 0.03      # grid of the connected-component test on plane inliers (> 2x point spacing)
  corner_max_gap_m: 0.08    # two wall feet meet within this -> corner
  side_tolerance_m: 0.05    # a wall this close to a support side closes it (no edge)
  edge_drop_m: 0.05         # convex edge: points beyond it at least this far below
  edge_min_points: 10

objects:
  min_height_m: 0.012       # above the support plane
  max_height_m: 0.5
  wall_clearance_m: 0.008   # points closer to a wall belong to the wall
  cluster_tolerance_m: 0.02 # Euclidean clustering
  min_cluster_points: 12
  heightmap_cell_m: 0.006   # cardinality: height-map volume / one object's (Table 6.1)
  object_type: ""           # the bin's good: tennis_ball_60g | tennis_ball_180g | cylinder | cube | apple | lime_net_bag; "" = unknown (one object per cluster, measured box)
  pile_cardinality: 0       # > 0: given by the order instead of estimated

graph:                      # end effector and EC regions (Eq. 6.2 connectivity)
  hand_width_m: 0.10
  finger_length_m: 0.10
  orientation_step_deg: 15
  wall_yaw_tolerance_deg: 30
  corner_yaw_tolerance_deg: 60
  edge_yaw_tolerance_deg: 30
  wall_region_depth_m: 0.05
  corner_region_size_m: 0.10

known_bin:                  # Sec. 7.2.2 task-tailored detector
  enabled: false
  inner_size: [0.595, 0.395]
  wall_height_m: 0.18
  floor_height_m: 0.01
  stride: 8                 # wall search on every 8th pixel
  pile_stride: 4
