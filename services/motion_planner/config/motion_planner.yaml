# motion_planner service configuration (services/motion_planner/README.md). Every key is
# optional; --set key=value overrides one, --scenes-dir overrides scenes_dir.

# Folder whose sub-folders (<name>/problem.yaml) are the scenes a PlanRequest may name.
# Relative paths are relative to this file. Default: the source tree's deploy/scenes.
# scenes_dir: ../../../deploy/scenes

# Requests asking for longer are planned for this long [s]: one request must not hold the
# (single-threaded) service for minutes.
max_time_limit_s: 60

# Requests with more particles per belief are rejected (memory and time grow with N;
# Table 3.1 uses 20).
max_particles: 1000
