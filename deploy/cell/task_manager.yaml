# The task manager in the simulated cell: ece_task_manager_<vendor> --config
# deploy/cell/task_manager.yaml. Keys: services/task_manager/README.md, "Configuration";
# the rest are the defaults.
grasp:
  check_motion: true       # the motion planner plans the arm's approach in joint space
