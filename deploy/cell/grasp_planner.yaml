# The grasp planner in the simulated cell: ece_grasp_planner_<vendor> --config
# deploy/cell/grasp_planner.yaml (deploy/demo.sh, tests/e2e/order_test, e2e_bench --arm).
# Keys: services/grasp_planner/README.md, "Configuration"; the rest are the defaults.
arm: grasp_arm.yaml        # the Panda beside the bin (the simulator's robot: section)
search_time_limit_s: 5     # the arm check follows each candidate's hand path with IK (about 1 s a plan here)
