# evrace record (components/recorder). Defaults live in RecorderParams; values here document
# unit and range. CLI flags of `evrace record` override these (and -p key:=value).
recorder:
  ros__parameters:
    output: ""                  # bag folder; "" = rosbag2_YYYY_MM_DD-HH_MM_SS in the working dir
    topics: []                  # exact ROS names, e.g. ['/event_camera/events']
    namespaces: []              # record everything under these; topics and namespaces empty = all
    compression: zstd           # MCAP chunk compression: zstd | lz4 | none
    chunk_size_bytes: 4194304   # [B] 1024..1 GiB, uncompressed chunk size (rosbag2's default 4 MiB)
    sync_chunks: true           # fdatasync each chunk: a crash loses at most the open chunk
    max_bag_size_bytes: 0       # [B] split into <bag>_1.mcap ... at this size; 0 = never
    max_bag_duration_s: 0.0     # [s] split after this much recording time per file; 0 = never
    max_queue_bytes: 268435456  # [B] 1 MiB..64 GB, received but not yet written; full = back-pressure
    diagnostics_period_s: 1.0   # [s] 0..3600, /diagnostics (messages/s, bytes/s, drops); 0 = off
