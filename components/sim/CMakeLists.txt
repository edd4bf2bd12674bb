# evrace_sim: event-camera simulator (scene, CPU renderer, labels, trajectories, event model).
# Plain library: Eigen + evrace_events; no DDS. The YAML loader (evrace_sim_params) is a separate
# target because it needs evrace_core's ParamFile, which pulls in the DDS message types.
add_library(evrace_sim STATIC
  src/pose.cpp
  src/camera.cpp
  src/texture.cpp
  src/scene.cpp
  src/renderer.cpp
  src/labels.cpp
  src/trajectory.cpp
  src/event_model.cpp
  src/simulator.cpp
  src/dataset.cpp
  src/simd.cpp
  src/render_kernels.cpp
  src/event_kernels.cpp)
target_include_directories(evrace_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_sim PUBLIC evrace_events Eigen3::Eigen fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
evrace_warnings(evrace_sim)
# The per-pixel loops (renderer, event model) are written to vectorise; -O2 of RelWithDebInfo
# does not vectorise them with GCC 12. No FMA contraction, so that an x86-64-v3 build (whose ISA
# has FMA) rounds like the baseline one and every loop width gives the same frames and events.
target_compile_options(evrace_sim PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -ffp-contract=off)

add_library(evrace_sim_params STATIC src/sim_params.cpp)
target_link_libraries(evrace_sim_params PUBLIC evrace_sim evrace_core)
evrace_warnings(evrace_sim_params)

# evrace_sim_source: the simulator as the driver's source "sim" (evrace drive --source sim).
add_library(evrace_sim_source STATIC source/src/sim_source.cpp)
target_include_directories(evrace_sim_source PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/source/include)
target_link_libraries(evrace_sim_source PUBLIC evrace_sim evrace_sim_params evrace_driver)
evrace_warnings(evrace_sim_source)
