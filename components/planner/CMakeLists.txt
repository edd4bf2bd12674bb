# evrace_planner: the race planner without DDS (the paper's largest box, plus association, hold,
# passage and laps; race_planner.hpp).
# evrace_planner_node: its parameters (params/planner.yaml), messages and the DDS node
# (/detector/detections -> /planner/target, /planner/race_status).
add_library(evrace_planner STATIC src/race_planner.cpp src/gate_map.cpp)
target_include_directories(evrace_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_planner PUBLIC fmt::fmt PRIVATE yaml-cpp)
evrace_warnings(evrace_planner)

add_library(evrace_planner_node STATIC src/planner_params.cpp src/target_message.cpp src/planner_node.cpp)
target_include_directories(evrace_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_planner_node PUBLIC evrace_planner evrace_core evrace_msgs fmt::fmt)
evrace_warnings(evrace_planner_node)
