# The logger: every topic into one MCAP file per run (README.md "Configuration"). Every key
# is optional; these are the defaults.

output_dir: "."          # where the files go (relative: to the current directory); made at start
prefix: ece              # file names: <output_dir>/<prefix>_<UTC yyyymmdd-hhmmss>[_<n>].mcap
compression: zstd        # zstd | lz4 | none (per chunk)
chunk_mb: 1              # MiB of uncompressed records at which a chunk is closed
flush_interval_s: 1      # close the chunk and fsync this often: what a kill -9 can lose
rotate_mb: 0             # a new file once the current one reaches this size; 0 = off
rotate_s: 0              # a new file after this many seconds; 0 = off
topics: []               # topics to record; empty = all (the registry's and discovered ones)
discover_s: 1            # how often discovery is polled for topics outside the registry; 0 = off
stop_drain_s: 5          # at SIGTERM, go on recording at most this long while behind the writers

# Foxglove views: the foxglove/* channels (SceneUpdate of the ECE graph, clouds, robot frames,
# joint states, belief and policy particles), written beside the raw topics and served live.
views: true
# The robot whose frames and tool point the views draw (common/robot/robot_setup.hpp; the
# simulator's and executor's section). Without it: no foxglove/tf, belief or policy views.
robot:
  urdf: ../../../../shared/data/robots/panda/panda_arm_hand.urdf
  base_xyz: [0.0, -0.45, 0.0]
  base_rpy: [0, 0, 1.5707963267948966]
  tcp_link: panda_hand
  tcp_xyz: [0, 0, 0.1034]
  tcp_rpy: [0, -1.5707963267948966, 0]
# X_W<frame> of sensor frames, published on foxglove/tf so that clouds show in the world
# ({xyz, rpy_deg} | {xyz, quat_wxyz} | {xyz, look_at}); the demo camera as perception has it.
frames:
  camera_depth_optical_frame: {xyz: [0.05, -0.08, 1.15], look_at: [0.0, 0.0, 0.0]}
# Live view: a Foxglove WebSocket server (foxglove.websocket.v1); connect Foxglove to
# ws://<host>:8765. 0 = off. Loopback only unless live_host is set (0.0.0.0: every interface;
# it serves every topic without authentication).
live_port: 8765
live_host: 127.0.0.1
live_queue_mb: 64        # per client; a slower client loses messages past this, the others do not
