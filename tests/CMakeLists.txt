# One test executable per component; each folder mirrors the source tree.
set(EVRACE_TEST_DIRS msgs core events driver tools nn bag sim recorder playback viz detector train controller planner flightsim race launch)
foreach(dir ${EVRACE_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
