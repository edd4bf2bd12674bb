# placeholder: replaced by the component's owner
add_library(evrace_events INTERFACE)
target_include_directories(evrace_events INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
