# evrace_controller_law: the paper's image-based controller with saturation, acceleration limits
# and the failsafe, without DDS (SPEC.md section 9). evrace_controller: its parameters (params/
# controller.yaml, core::ParamTable); the DDS node follows with issue "Closed-loop racing".
add_library(evrace_controller_law STATIC src/control_law.cpp)
target_include_directories(evrace_controller_law PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_controller_law PUBLIC fmt::fmt)
evrace_warnings(evrace_controller_law)

add_library(evrace_controller STATIC src/controller_params.cpp)
target_include_directories(evrace_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_controller PUBLIC evrace_controller_law evrace_core fmt::fmt)
evrace_warnings(evrace_controller)
