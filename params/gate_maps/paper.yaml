# `evrace track paper --map params/gate_maps/paper.yaml`
# Gate map (components/planner/include/evrace/planner/gate_map.hpp): PX4 local NED [m],
# yaw of each gate's normal (the direction of passage) [deg from north, clockwise].
gates:
  - {north: 2.000, east: 6.000, down: -1.400, yaw_deg: 139.40, inner_m: 1.500}
  - {north: 4.500, east: 13.000, down: -1.900, yaw_deg: 70.35, inner_m: 1.500}
  - {north: 8.000, east: 9.500, down: -1.600, yaw_deg: -45.00, inner_m: 1.500}
  - {north: 5.500, east: 3.000, down: -2.000, yaw_deg: -111.04, inner_m: 1.500}
