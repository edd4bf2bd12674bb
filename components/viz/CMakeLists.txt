# evrace_viz: pictures people would rather look at than read (event histograms with boxes, line
# plots, PR curves) written as PNG / video with OpenCV. Kept out of the engine and the simulator so
# they stay OpenCV-free.
file(GLOB EVRACE_VIZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(EVRACE_VIZ_SOURCES)
  add_library(evrace_viz STATIC ${EVRACE_VIZ_SOURCES})
  target_include_directories(evrace_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(evrace_viz SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(evrace_viz PUBLIC evrace_events fmt::fmt PRIVATE ${OpenCV_LIBS})
  evrace_warnings(evrace_viz)
endif()
