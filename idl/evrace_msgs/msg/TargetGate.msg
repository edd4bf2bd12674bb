# The gate the planner chose to fly through, decided once per event window.
# header.stamp: time of the window's last event; header.frame_id: the event camera's frame.
std_msgs/Header header
# Time of the window's first event (header.stamp - window_start = window duration).
builtin_interfaces/Time window_start
# Events in the window the decision was made on.
uint32 window_events
# False when no gate was chosen in this window; bbox, score and gate_id are then unset (zero).
bool gate_visible
# Chosen gate's box in sensor pixels: centre (x right, y down from the top-left pixel) and size.
vision_msgs/BoundingBox2D bbox
# Detector confidence of the chosen gate, 0..1.
float32 score
# Gates detected in this window before the choice (0 when gate_visible is false).
uint32 detection_count
# Course index of the chosen gate when the planner can tell, -1 when unknown.
int32 gate_id
