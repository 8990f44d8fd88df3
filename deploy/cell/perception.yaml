# Perception in the simulated cell: ece_perception_<vendor> --config deploy/cell/perception.yaml
# (deploy/demo.sh, tests/e2e/order_test, e2e_bench). Keys: services/perception/README.md; the
# rest are the defaults.
frames:   # the simulator's camera (services/simulator/config/simulator.yaml, scene.camera)
  camera_depth_optical_frame: {xyz: [0.05, 0.0, 1.15], look_at: [0.0, 0.02, 0.0]}
objects:  # the bin's good (one type per bin, Sec. 6.2.3); deploy/demo.sh sets it per bin
  object_type: tennis_ball_60g
