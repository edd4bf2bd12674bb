# Launch description of what runs today: which component, which command, which params, which host.
# Plain data, read by people (and later by a launcher); every process is an `evrace` subcommand.
# Hosts: "drone" is the onboard computer with the camera, "ground" the station on the same LAN
# (same ROS_DOMAIN_ID; same-host peers use shared memory, other hosts UDP, see params/qos/README.md).
launch:
  - name: demo                      # driver + subscriber in one process, the README's main job
    host: any
    command: evrace demo --duration-s 10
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
    command: evrace detect --params params/detector.yaml   # add --model F until issue 6 ships one
    params: params/detector.yaml
    qos: params/qos/evrace_qos.xml  # detections: evrace_default_writer (reliable, keep last 10)
    subscribes: [/event_camera/events (event_camera_msgs/msg/EventPacket)]
    publishes: [/detector/detections (vision_msgs/msg/Detection2DArray), /diagnostics]

# Planned components (other issues) will be added here as they exist: planner,
# controller (PX4 offboard), recorder.
