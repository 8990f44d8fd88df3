# motion_planner service configuration (services/motion_planner/README.md). Every key is
# optional; --set key=value overrides one, --scenes-dir overrides scenes_dir.

# Folder whose sub-folders (<name>/problem.yaml) are the scenes a PlanRequest may name.
# Relative paths are relative to this file. Default: the source tree's deploy/scenes.
# scenes_dir: ../../../deploy/scenes

# Requests asking for longer (any finite time limit, 1e308 too) are planned for this long
# [s]: one request must not hold the (single-threaded) service for minutes. NaN, inf and
# limits <= 0 are rejected.
max_time_limit_s: 60

# Requests with more particles per belief are rejected (memory and time grow with N;
# Table 3.1 uses 20).
max_particles: 1000

# Request size limits (README.md "Limits and memory"): each is checked before the work it
# bounds, and a request over one is answered with an error naming it. The defaults admit
# every shipped scene and robot (<= 22 links, 21 joints, 23 KB, 20 particles x 10 joints)
# with margin and keep one reply under 4 MiB.
max_urdf_bytes: 262144     # request URDF text, checked before parsing
max_joints: 64             # <joint> elements (fixed ones too), checked before the model is built
max_links: 64              # <link> elements
max_belief_values: 20000   # particles x dof of every belief, checked before planning
max_policy_nodes: 1000     # nodes of a returned policy, checked before serializing
max_reply_bytes: 4194304   # estimated reply size, checked before serializing
max_tree_values: 10000000  # search tree nodes x particles x dof (80 MB of particles), checked while planning
