# Launch description of what runs today: which component, which command, which params, which host.
# Plain data, read by people (and later by a launcher); every process is an `evrace` subcommand.
# Hosts: "drone" is the onboard computer with the camera, "ground" the station on the same LAN
# (same ROS_DOMAIN_ID; same-host peers use shared memory, other hosts UDP, see params/qos/README.md).
launch:
  - name: demo                      # the README's main job: driver (simulator) + detector + viewer
    host: any                       # in one process, three participants over shared memory
    command: evrace demo --duration-s 10   # the shipped model, models/gate_detector.evnn
    params: params/detector.yaml    # the detector's; the simulator: real-like preset, recording 0
    qos: params/qos/evrace_qos.xml
    publishes: [/event_camera/events (event_camera_msgs/msg/EventPacket),
                /detector/detections (vision_msgs/msg/Detection2DArray), /diagnostics]
    writes: [evrace_demo/detections.png, evrace_demo/detections.avi]

  - name: demo-events-only          # the transport demo: synthetic stream, driver -> echo
    host: any
    command: evrace demo --events-only --duration-s 10
    params: params/driver.yaml      # (built-in defaults; the synthetic source)
    publishes: [/event_camera/events, /diagnostics]

  - name: driver                    # the camera stand-in: a recording or the synthetic stream
    host: drone
    command: evrace drive --params params/driver.yaml
    params: params/driver.yaml
    qos: params/qos/evrace_qos.xml  # /event_camera/events: best effort, keep last 5
    publishes: [/event_camera/events (event_camera_msgs/msg/EventPacket), /diagnostics]

  - name: echo                      # monitor: rate, loss, latency of the event stream
    host: ground                    # or drone; latency needs synchronised clocks across hosts
    command: evrace echo --topic /event_camera/events
    subscribes: [/event_camera/events]

  - name: detector                  # gate detector: EventPacket in, boxes in sensor pixels out
    host: drone                     # or ground (the paper ran it offboard on a laptop GPU)
    command: evrace detect --params params/detector.yaml   # model: models/gate_detector.evnn (docs/MODEL.md)
    params: params/detector.yaml
    qos: params/qos/evrace_qos.xml  # detections: evrace_default_writer (reliable, keep last 10)
    subscribes: [/event_camera/events (event_camera_msgs/msg/EventPacket)]
    publishes: [/detector/detections (vision_msgs/msg/Detection2DArray), /diagnostics]

# Planned components (other issues) will be added here as they exist: planner,
# controller (PX4 offboard), recorder.
