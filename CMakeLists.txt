cmake_minimum_required(VERSION 3.25)
project(evrace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(EVRACE_BUILD_TESTS "Build the test suite" ON)
option(EVRACE_BUILD_BENCHMARKS "Build Google Benchmark executables" ON)
option(EVRACE_WERROR "Treat warnings as errors" OFF)
# AVX2/FMA roughly halves the detector's per-window time (docs/PERFORMANCE.md). It must apply to
# every target (Eigen's alignment differs between SSE2 and AVX objects), and it ties the binary to
# x86-64 CPUs from about 2015 on, so it is opt-in.
option(EVRACE_ARCH_X86_64_V3 "Build everything with -march=x86-64-v3 (AVX2, FMA)" OFF)
if(EVRACE_ARCH_X86_64_V3)
  add_compile_options(-march=x86-64-v3)
endif()

# Real recordings used by conformance tests (never copied into the repository).
set(EVRACE_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared real recordings (shared/data)")

include(cmake/EvraceWarnings.cmake)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# Images (histogram previews, plots, detection overlays): PNG and video writing only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(tools)
if(EVRACE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(EVRACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
