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
