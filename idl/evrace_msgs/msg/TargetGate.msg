# The gate the planner chose to fly through, decided once per event window.
# header.stamp: time of the window's last event; header.frame_id: the event camera's frame.
# The planner's state after this window:
#   SEARCHING: no gate chosen; TRACKING: the chosen gate was detected in this window;
#   HOLDING: the chosen gate was not detected, its last box is held (age_s old);
#   PASSED: the held gate was passed in this window (gate_id is the gate just passed).
uint8 STATE_SEARCHING=0
uint8 STATE_TRACKING=1
uint8 STATE_HOLDING=2
uint8 STATE_PASSED=3
std_msgs/Header header
# Time of the window's first event (header.stamp - window_start = window duration).
builtin_interfaces/Time window_start
# Events in the window the decision was made on.
uint32 window_events
# True when the chosen gate was detected in this window (state TRACKING).
bool gate_visible
# Chosen gate's box (state TRACKING or HOLDING; zero otherwise) in sensor pixels: centre (x right, y down from the top-left pixel) and size.
vision_msgs/BoundingBox2D bbox
# Detector confidence of the chosen gate's box, 0..1.
float32 score
# Gates detected in this window (valid boxes) before the choice.
uint32 detection_count
# Course index of the chosen gate when the planner can tell, -1 when unknown.
int32 gate_id
# One of the STATE_* values.
uint8 state
# Seconds since the chosen gate was last detected (0 while TRACKING).
float32 age_s
# With a gate map (beyond the paper): the next gate's bearing from the heading [rad], positive to
# the right, or of a waypoint around the gate just passed when its frame is in the way; NaN without a map.
float32 next_gate_bearing
# With a gate map: the horizontal distance to the next gate [m]; NaN without a map.
float32 next_gate_distance
