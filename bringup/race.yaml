# The simulated race, the paper's section IV-B as separate Fast DDS participants, started by
# `evrace launch bringup/race.yaml` (the quick start's main job):
#   flightsim (PX4 + the room + the DAVIS240 event camera) -> /event_camera/events
#   -> detector (shipped model, one core) -> /detector/detections
#   -> planner -> /planner/target -> controller -> /fmu/in/* (PX4 offboard) -> flightsim,
# with the recorder capturing every topic but the event stream into a rosbag2 MCAP folder and the
# monitor printing one status line per second (the others print their summaries at the end). The
# flight simulator is the referee: when the race ends (finished, crashed, time limit) it writes
# ${out}/trajectory.png, ${out}/race.avi (event frames, boxes, target) and ${out}/flightsim.json
# and exits (0 whatever the outcome: the summary
# says it), and the launcher stops the rest.
# `--host drone` starts what would fly (flightsim stands in for PX4 and the camera), `--host
# ground` the monitor and the recorder.
launch:
  description: "simulated race: flightsim -> detector -> planner -> controller over Fast DDS, recorded"
  args:
    track: paper                 # paper | random:SEED[:GATES]
    gate_map: params/gate_maps/paper.yaml  # the track's gate map (`evrace track TRACK --map FILE`):
                                 # the map-aided planner; "" = the paper's reactive planner
    laps: 1
    speed: 1.0                   # the controller's v_long [m/s]
    model: models/gate_detector.evnn
    out: race_out                # trajectory.png, flightsim.json and the bag go here
  processes:
    - name: flightsim            # the vehicle and the world; its end is the race's end
      host: drone
      command: [evrace, flightsim, --params, params/flightsim.yaml, --track, "${track}",
                --laps, "${laps}", --out, "${out}", --video, --any-end-ok, --quiet]
      required: true
      delay_s: 1.0               # the detector loads its model meanwhile
    - name: detector             # EventPacket in, vision_msgs/Detection2DArray out, one core
      host: drone
      command: [evrace, detect, --params, params/detector.yaml, --model, "${model}", --threads, "1",
                --quiet]
    - name: planner              # detections -> target gate (largest box, association, hold, laps;
                                 # with the gate map and PX4's odometry: which box, passage, detours)
      host: drone
      command: [evrace, plan, --params, params/planner.yaml, --laps, "${laps}", --gate-map, "${gate_map}",
                --quiet]
    - name: controller           # target -> PX4 offboard (arm, take off, velocity setpoints, land)
      host: drone
      command: [evrace, control, --params, params/controller.yaml, --speed, "${speed}", --quiet]
    - name: monitor              # the one status line: referee state, gate k/N, speed, detections/s,
      host: ground               # the planner's target, event -> setpoint latency
      command: [evrace, monitor]
    - name: recorder             # every topic of the loop, without the event stream (MB/s)
      host: ground
      command: [evrace, record, -o, "${out}/bag", --quiet,
                /detector/detections, /planner/target, /planner/race_status, /controller/cmd_vel,
                /fmu/in/offboard_control_mode, /fmu/in/trajectory_setpoint, /fmu/in/vehicle_command,
                /fmu/out/vehicle_odometry, /fmu/out/vehicle_status, /fmu/out/vehicle_command_ack,
                /flightsim/odometry, /flightsim/race_status, /diagnostics]
