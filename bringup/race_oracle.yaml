# The simulated race with the oracle detector over DDS: the planner reads the flight simulator's
# truth boxes (/flightsim/gate_truth, remapped onto /detector/detections) instead of the
# network's, so control and planning are measured apart from perception. Used by the closed-loop
# DDS test (tests/race, one gate); `evrace launch bringup/race_oracle.yaml --arg track=random:3:1`.
launch:
  description: "simulated race, oracle boxes: flightsim -> planner -> controller over Fast DDS"
  args:
    track: paper                 # paper | random:SEED[:GATES]
    gate_map: params/gate_maps/paper.yaml  # the track's gate map (`evrace track TRACK --map FILE`):
                                 # the map-aided planner; "" = the paper's reactive planner
    laps: 1
    speed: 1.0                   # the controller's v_long [m/s]
    out: race_out                # trajectory.png and flightsim.json go here
    time_limit_s: 120            # [s] of sim time
  processes:
    - name: flightsim            # the vehicle, the world and the referee; its end is the race's end
      command: [evrace, flightsim, --params, params/flightsim.yaml, --track, "${track}",
                --laps, "${laps}", --out, "${out}", -p, "time_limit_s:=${time_limit_s}", --quiet]
      required: true
      delay_s: 0.5
    - name: planner              # truth boxes -> target gate
      command: [evrace, plan, --params, params/planner.yaml, --laps, "${laps}", --gate-map, "${gate_map}",
                --remap, "/detector/detections:=/flightsim/gate_truth", --quiet]
    - name: controller           # target -> PX4 offboard
      command: [evrace, control, --params, params/controller.yaml, --speed, "${speed}", --quiet]
