# Event camera driver (evrace drive, components/driver). ROS 2 params-file layout.
# Every value here equals the built-in default; change what you need, or override on the command
# line (evrace drive --file F --afap, or -p key:=value). Unknown keys are errors.
driver:
  ros__parameters:
    source: synthetic          # synthetic (embedded gate stream) | file | bag | sim (bag and sim:
                               # evrace drive only, registered by the tool that links them)
    file: ""                   # source file: recording (.dat, .raw EVT 2.0/3.0, .txt); source bag:
                               # rosbag2 folder, .mcap or .db3; source sim: the simulator's params
                               # (params/sim.yaml layout), "" = its built-in defaults
    bag_topic: /event_camera/events  # source bag: EventPacket/EventArray topic played (ROS name,
                               # leading /); "" = the bag's first event topic
    mode: real_time            # real_time | rate (speed factor below) | afap (as fast as possible)
    rate: 1.0                  # [x] playback speed factor for mode: rate, 0.001..1000
    loop: false                # restart at the end of the source, time continuing forward
    period_us: 1000            # [us] packet length in sensor time, 10..1e7; 0 = cut by count
    events_per_packet: 0       # [events] cut by count when > 0 (then period_us: 0), 0..1e7
    encoding: evt3             # payload encoding: evt3 | mono
    topic: /event_camera/events  # ROS topic name (DDS topic rt/event_camera/events)
    frame_id: event_camera     # header.frame_id
    sensor_width: 0            # [px] for files without a declared size (.txt), 0..2048; 0 = from file
    sensor_height: 0           # [px] same, 0..2048
    read_chunk_events: 16384   # [events] read from the source at a time, 1..1e7
    diagnostics_period_s: 1.0  # [s] diagnostics and status period, 0.01..3600
    synthetic:                 # the embedded gate recording (source: synthetic)
      rate_eps: 1500000.0      # [events/s] 1e3..1e8 (a DAVIS240 gives about 1-2 Mev/s)
      duration_s: 0.0          # [s] 0..1e6; 0 = endless
      seed: 1                  # 0..4294967295; same seed, same stream
      noise_fraction: 0.05     # share of uniform background-noise events, 0..1
      width: 240               # [px] 32..2048
      height: 180              # [px] 32..2048
    sim:                       # the event-camera simulator streamed live (source: sim)
      duration_s: 60.0         # [s] 0.001..1e5, simulated time per pass; loop restarts the same seed
      seed: -1                 # -1..9.2e18; -1 = the seed of the sim params file
