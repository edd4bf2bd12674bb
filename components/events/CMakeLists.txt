# evrace_events: event value types, payload codecs, recording files, windows and histograms.
# Plain library: no DDS, no OpenCV.
file(GLOB EVRACE_EVENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(evrace_events STATIC ${EVRACE_EVENTS_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/include/evrace/events/event.hpp)
set_target_properties(evrace_events PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(evrace_events PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_events PUBLIC fmt::fmt)
evrace_warnings(evrace_events)
