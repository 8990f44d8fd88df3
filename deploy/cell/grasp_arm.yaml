# The grasp planner's arm in the simulated cell (services/simulator/config/simulator.yaml's
# robot: section, which the contingency executor's config repeats): grasp_planner --set
# arm=deploy/cell/grasp_arm.yaml. Keys: services/grasp_planner/README.md, "The arm".
arm:
  robot: {urdf: ../../../shared/data/robots/panda/panda_arm_hand.urdf, base_xyz: [0, -0.4, 0],
          base_rpy: [0, 0, 1.5707963267948966], tcp_link: panda_hand, tcp_xyz: [0, 0, 0.1034],
          tcp_rpy: [0, -1.5707963267948966, 0]}
  seed_rad: [0, -0.3, 0, -2.2, 0, 1.9, 0.785, 0.04, 0.04]   # the simulator's initial_positions, fingers open
  position_tolerance_m: 0.005
  orientation_tolerance_rad: 0.05
  clearance_m: 0.003
  path_step_m: 0.02
  ik_attempts: 16
