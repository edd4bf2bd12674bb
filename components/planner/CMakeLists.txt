# evrace_planner: the race planner without DDS (the paper's largest box, plus association, hold,
# passage and laps; race_planner.hpp). The DDS node subscribes /detector/detections.
add_library(evrace_planner STATIC src/race_planner.cpp)
target_include_directories(evrace_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_planner PUBLIC fmt::fmt)
evrace_warnings(evrace_planner)
