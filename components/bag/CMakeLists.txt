# evrace_bag: MCAP writer/reader, rosbag2 metadata.yaml, rosbag2 SQLite (.db3) reader.
# Plain library: no DDS participants (the recorder/player wrap it). Links evrace_msgs only for the
# ros2msg schema texts.
find_package(zstd REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(SQLite3 REQUIRED)

add_library(evrace_bag STATIC
  src/bag_reader.cpp
  src/compression.cpp
  src/crc32.cpp
  src/input_file.cpp
  src/mcap_chunk.cpp
  src/mcap_indexed_reader.cpp
  src/mcap_metadata.cpp
  src/mcap_records.cpp
  src/mcap_recover.cpp
  src/mcap_stream_reader.cpp
  src/mcap_writer.cpp
  src/output_file.cpp
  src/qos_yaml.cpp
  src/rosbag2_metadata.cpp
  src/sqlite_reader.cpp)
target_include_directories(evrace_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(evrace_bag
  PUBLIC evrace_msgs
  PRIVATE zstd::libzstd_shared PkgConfig::LZ4 SQLite::SQLite3 yaml-cpp fmt::fmt)
evrace_warnings(evrace_bag)
