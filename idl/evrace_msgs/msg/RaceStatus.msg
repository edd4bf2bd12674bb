# Progress of a race, published by the race supervisor on every state change and at a steady rate.
uint8 STATE_IDLE=0
uint8 STATE_ARMING=1
uint8 STATE_TAKEOFF=2
uint8 STATE_RACING=3
uint8 STATE_FINISHED=4
uint8 STATE_LANDING=5
uint8 STATE_ABORTED=6
# header.stamp: when this status was decided.
std_msgs/Header header
# One of the STATE_* values.
uint8 state
# Index of the next gate to pass, 0-based; equals gate_count once a lap's last gate is passed.
uint32 gate_index
# Gates in the course.
uint32 gate_count
# Current lap, 0-based, and laps to fly.
uint32 lap
uint32 lap_count
# Seconds since the race started (0 before STATE_RACING).
float64 elapsed_s
# Human-readable reason for the state (e.g. why the race was aborted); empty when none.
string message
