# evrace_controller_law: the paper's image-based controller with saturation, acceleration limits
# and the failsafe, and the PX4 offboard link (offboard_link.hpp), without DDS (SPEC.md section 9).
# evrace_controller: its parameters (params/controller.yaml, core::ParamTable) and the DDS node
# (/planner/target + /fmu/out/* -> /fmu/in/*, /controller/cmd_vel).
add_library(evrace_controller_law STATIC src/control_law.cpp src/offboard_link.cpp)
target_include_directories(evrace_controller_law PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_controller_law PUBLIC evrace_interfaces fmt::fmt)
evrace_warnings(evrace_controller_law)

add_library(evrace_controller STATIC src/controller_params.cpp src/controller_node.cpp)
target_include_directories(evrace_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_controller PUBLIC evrace_controller_law evrace_core fmt::fmt)
evrace_warnings(evrace_controller)
