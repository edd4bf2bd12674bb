# placeholder: replaced by the component's owner
add_library(evrace_driver INTERFACE)
target_include_directories(evrace_driver INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
