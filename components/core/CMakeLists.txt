# placeholder: replaced by the component's owner
add_library(evrace_core INTERFACE)
target_include_directories(evrace_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
