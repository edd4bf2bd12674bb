# Gate detector (evrace detect, components/detector). ROS 2 params-file layout.
# Every value here equals the built-in default; change what you need, or override on the command
# line (evrace detect --model F --threads 2, or -p key:=value). Unknown keys are errors.
detector:
  ros__parameters:
    model: models/gate_detector.evnn  # model file (.evnn: recurrent_detector or sparse_vgg); a
                               # relative path is tried under the working directory, then the
                               # source tree (the shipped model, docs/MODEL.md).
    window_events: 10000       # [events] per window, windows do not overlap, 1..1000000
    plane_mode: pad            # sensor -> network plane: pad (centred, no resampling) | resize
                               # (the reference's nearest-neighbour stretch); boxes map back either way
    confidence_threshold: 0.6  # [-] live: keep a box iff score > this, 0..1 (the paper's robot)
    offline_confidence_threshold: 0.3  # [-] evrace detect RECORDING, 0..1 (the paper's evaluation)
    nms_iou: 0.1               # [-] a box is suppressed by a better one with IoU > this, 0..1
    threads: 1                 # inference threads, 1..256 (outputs bit-identical for any count)
    max_gap_ms: 100.0          # [ms] a pause between events longer than this (or time going back)
                               # resets the recurrent state (live; offline with --reset-on-gap), 0.001..3.6e6
    reset_on_drop: false       # live: true = a window skipped because inference fell behind (latest
                               # wins) resets the state like lost packets do; false (default) carries
                               # it across: a reset every drop costs the recurrent model most of its
                               # recall (docs/PERFORMANCE.md, evrace demo)
    window_queue: latest       # live: latest (skip windows while inference is busy) | lossless
                               # (the subscription waits; for bag replays and playback tests)
    input_topic: /event_camera/events    # EventPacket (evt3, mono, libcaer)
    output_topic: /detector/detections   # vision_msgs/msg/Detection2DArray, sensor pixels
    diagnostics_period_s: 1.0  # [s] /diagnostics and status line period, 0.01..3600
