# The grasp planner's arm in the simulated cell (services/simulator/config/simulator.yaml's
# robot: section, which the contingency executor's config repeats): grasp_planner --set
# arm=deploy/cell/grasp_arm.yaml. Keys: services/grasp_planner/README.md, "The arm".
arm:
  robot: {urdf: ../../../shared/data/robots/panda/panda_arm_hand.urdf, base_xyz: [0, -0.45, 0],
          base_rpy: [0, 0, 1.5707963267948966], tcp_link: panda_hand, tcp_xyz: [0, 0, 0.1034],
          tcp_rpy: [0, -1.5707963267948966, 0]}
  seed_rad: [0, -0.3, 0, -2.2, 0, 1.9, 0.785, 0.04, 0.04]   # the simulator's initial_positions, fingers open
  position_tolerance_m: 0.005
  orientation_tolerance_rad: 0.05
  clearance_m: 0.003
  path_step_m: 0.02
  ik_attempts: 16

# What this arm needs of the strategies (keys of the hardware file's strategy: section).
# Sec. 6.2.3 raised theta from 15 to 30 deg for the thesis' arm "due to kinematic and
# environmental limitations"; the Panda palm up, fingers pointing away from its base, reaches
# the bin floor 0.4-0.65 m in front of it only from 45 deg (IK over the cell's workspace). At
# 45 deg its wrist, 0.2 m behind the fingertips, met the near wall on every descent behind a
# pile by the far wall once perception saw that wall; 60 deg lifts it.
strategy:
  finger_slope_bin_deg: 60
  # The wall grasp's wrist roll (Sec. 7.3.3) turns the hand about the fingertips while they
  # press on wall and floor; the RBO Hand 2 gives way, the Panda's rigid fingers press the
  # floor instead (15 deg tripped the 35 N safety limit in simulated orders).
  wrist_pitch_deg: 5
  # The motion planner plans the arm's way into the bin (grasp.check_motion with a
  # motion_planner on the bus), so the hand need not first go to a pose above the rim, which
  # the Panda cannot reach over the far half of the bin.
  approach_above_m: 0.0
