# evrace_nn: the sparse CNN engine (Eigen only: no DDS, no OpenCV).
file(GLOB EVRACE_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(evrace_nn STATIC ${EVRACE_NN_SOURCES})
target_include_directories(evrace_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_nn PUBLIC Eigen3::Eigen Threads::Threads)
evrace_warnings(evrace_nn)
