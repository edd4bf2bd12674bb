# Event-camera simulator (components/sim, evrace datagen, evrace drive --source sim).
# ROS 2 params-file layout, node "sim". Every value here equals the built-in default (the structs
# in components/sim/include/evrace/sim/*.hpp); change what you need or override with
# -p key:=value. Unknown keys are errors. [unit] and allowed range beside each value.
sim:
  ros__parameters:
    seed: 1                        # 0..2^64-1; same seed, same scene, path, noise and events
    camera:
      width: 240                   # [px] 16..4096 (DAVIS240: 240 x 180)
      height: 180                  # [px] 16..4096
      hfov_deg: 90.0               # [deg] 1..179; 90 = the paper's simulator, 60 = its DAVIS lens
      vfov_deg: 73.7               # [deg] 1..179; 73.7 = square pixels at 90 deg, 50 for the lens
      uptilt_deg: 0.0              # [deg] -60..60, optical axis above the body's forward axis
      near_m: 0.05                 # [m] 0.001..1, geometry closer than this is clipped
    render:
      aa_grid: 3                   # sub-samples per side at geometric edges, 1..8 (1 = off)
    events:
      threshold_on: 0.25           # [log units] 0.01..2, ON contrast threshold
      threshold_off: 0.25          # [log units] 0.01..2, OFF contrast threshold
      threshold_sigma: 0.03        # [log units] 0..0.5, fixed per-pixel threshold mismatch
      threshold_min: 0.01          # [log units] 0.001..2, floor after mismatch
      refractory_s: 0.0005         # [s] 0..0.1
      lin_log_dn: 5.0              # [grey levels] 0.01..255, response is linear below this
      cutoff_hz: 300.0             # [Hz] 0..1e5, photoreceptor bandwidth in bright light; 0 = off
      cutoff_bright_dn: 100.0      # [grey levels] 0.01..1e5, full bandwidth from this intensity
      cutoff_min_ratio: 0.02       # 0.001..1, smallest bandwidth share in the dark
      leak_rate_hz: 0.05           # [Hz/pixel] 0..10, leak ON events
      leak_rate_sigma: 0.1         # 0..1, relative per-pixel spread of the leak rate
      shot_noise_rate_hz: 0.05     # [Hz/pixel] 0..100, shot noise in bright light
      shot_bright_dn: 100.0        # [grey levels] 0.01..1e5, nominal shot rate above this
      shot_dim_gain_max: 20.0      # 1..1000, largest dim-light gain of the shot rate
      hot_pixel_fraction: 0.0001   # 0..0.1, share of hot pixels
      hot_pixel_rate_hz: 50.0      # [Hz] 0..1e5, per hot pixel
      max_event_rate_eps: 12000000.0  # [events/s] 0..1e10, bus limit (DAVIS240 ~12 Mev/s); 0 = none
      rate_bucket_s: 0.001         # [s] 1e-6..1, burst the bus absorbs at the limit rate
    labels:
      min_box_px: 4.0              # [px] 0..4096, smaller boxes are dropped
      min_visible_fraction: 0.3    # 0..1, share of the frame not hidden by nearer surfaces
    sampling:
      flow_px_per_sample: 1.0      # [px] 0..16, largest image motion between samples (optic-flow
                                   # bound, ESIM); 0 = the log-change bound below instead
      change_fraction: 0.5         # 0.01..4, largest log change per sample / threshold (flow 0)
      min_rate_hz: 100.0           # [Hz] 1..1e6, slowest sampling
      max_rate_hz: 2000.0          # [Hz] 1..1e6 and >= min_rate_hz, fastest sampling
      label_rate_hz: 100.0         # [Hz] 1..1e4, boxes per second
    scene:
      room:
        length_m: 16.0             # [m] 2..1000, along world x
        width_m: 10.0              # [m] 2..1000, along world y
        height_m: 4.0              # [m] 2..100
      lights:
        level: 1.0                 # 0..100; 1 = "100light", 0.5 = "50light"
        flicker_hz: 0.0            # [Hz] 0..1e4; 0 = steady (mains lamps: 100 or 120)
        flicker_depth: 0.0         # 0..1, relative modulation depth
      white_dn: 200.0              # [grey levels] 0.01..1e5, albedo 1 at light level 1
      gates:
        count: 4                   # 0..32
        centre_height_min_m: 1.3   # [m] 0.95..100, opening centre height range
        centre_height_max_m: 2.2   # [m] 0.95..100
        wall_margin_m: 1.5         # [m] 0.95..100, gate centres this far from the walls
        min_spacing_m: 2.5         # [m] 0..100, between gate centres
        yaw_jitter_rad: 0.6        # [rad] 0..3.2, around the course direction
      gates_moved: false           # shift the layout ("gatemoved" recordings)
      move_shift_m: 1.0            # [m] 0..100, largest horizontal shift per gate
      move_yaw_rad: 0.5            # [rad] 0..3.2, largest turn per gate
    trajectory:
      kind: random                 # random | spin | race_line
      random:
        duration_s: 60.0           # [s] 0.1..1e5, path length in time (then it holds still)
        speed_min_mps: 0.5         # [m/s] 0.01..50
        speed_max_mps: 4.0         # [m/s] 0.01..50
        yaw_rate_max_radps: 2.0    # [rad/s] 0..20
        tilt_max_rad: 0.25         # [rad] 0..1.5, roll and pitch range
        height_min_m: 0.6          # [m] 0.1..100
        height_max_m: 3.0          # [m] 0.1..100
        wall_margin_m: 0.8         # [m] 0.1..100
      spin_rate_radps: 1.0         # [rad/s] -20..20, spin in place (paper: 0.5..3)
      spin_height_m: 1.5           # [m] 0.1..100, at the room centre
      race_speed_mps: 3.0          # [m/s] 0.1..50, race line through the gates
