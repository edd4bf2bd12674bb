# evrace play (components/recorder Player). Defaults live in PlayerOptions; values here document
# unit and range. Flags of `evrace play` override these (and -p key:=value).
player:
  ros__parameters:
    rate: 1.0                 # [-] 0.001..1000, speed factor (--rate)
    afap: false               # as fast as possible (--afap)
    loop: false               # start again at the end (--loop)
    start_offset_s: 0.0       # [s] >= 0, skip this much bag time (--start-offset-s)
    duration_s: 0.0           # [s] >= 0, play this much bag time; 0 = all (--duration-s)
    topics: []                # only these recorded topics; [] = all (--topics)
    as_event_packet: true     # publish event_array_msgs/msg/EventArray as EventPacket (same layout)
    wait_for_matched_s: 0.0   # [s] 0..3600, wait for a subscriber on every topic first
