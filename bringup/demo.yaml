# Today's DDS stack as separate participants, started by `evrace launch bringup/demo.yaml`:
# the simulated event camera (driver, source sim) -> the gate detector (shipped model), and the
# echo monitor of the event stream (rate, loss, latency; `evrace echo` reads EventPacket only). `--host drone` starts the driver and the detector, `--host ground` the
# monitor (same ROS_DOMAIN_ID and params/qos/evrace_qos.xml on both hosts). The closed-loop race
# (flight simulator, planner, controller over DDS) will be added here as its participants land;
# today it runs in one process, lockstep: `evrace race`.
launch:
  description: "simulated event camera -> detector, and an event-stream monitor, over Fast DDS"
  args:
    duration_s: 10
    model: models/gate_detector.evnn
  processes:
    - name: driver              # the camera stand-in: the simulator, real time
      host: drone
      command: [evrace, drive, --source, sim, --duration-s, "${duration_s}", --wait-for-subscribers-s, "5", --quiet]
      required: true            # the stream ends: stop everything
    - name: detector            # EventPacket in, vision_msgs/Detection2DArray out (sensor pixels)
      host: drone
      command: [evrace, detect, --params, params/detector.yaml, --model, "${model}", --threads, "1"]
    - name: echo                # rate, loss and latency of the event stream, once a second
      host: ground
      command: [evrace, echo, --topic, /event_camera/events, --duration-s, "${duration_s}"]
