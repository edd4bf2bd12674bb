# ROS 2-compatible message types: one .idl (wire layout, fed to fastddsgen) and one .msg
# (ROS 2 text, embedded for bag schemas) per type. Nothing generated is committed: it all
# goes to ${CMAKE_CURRENT_BINARY_DIR}/gen. See README.md.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# Every type, as pkg/Type (the file idl/<pkg>/msg/<Type>.idl and .msg).
set(EVRACE_MSG_TYPES
  builtin_interfaces/Time
  std_msgs/Header
  event_camera_msgs/EventPacket
  geometry_msgs/Point
  geometry_msgs/Quaternion
  geometry_msgs/Pose
  geometry_msgs/PoseWithCovariance
  geometry_msgs/Vector3
  geometry_msgs/Twist
  geometry_msgs/TwistStamped
  geometry_msgs/TwistWithCovariance
  nav_msgs/Odometry
  vision_msgs/Point2D
  vision_msgs/Pose2D
  vision_msgs/BoundingBox2D
  vision_msgs/ObjectHypothesis
  vision_msgs/ObjectHypothesisWithPose
  vision_msgs/Detection2D
  vision_msgs/Detection2DArray
  diagnostic_msgs/KeyValue
  diagnostic_msgs/DiagnosticStatus
  diagnostic_msgs/DiagnosticArray
  px4_msgs/TrajectorySetpoint
  px4_msgs/OffboardControlMode
  px4_msgs/VehicleOdometry
  px4_msgs/VehicleCommand
  px4_msgs/VehicleCommandAck
  px4_msgs/VehicleStatus
  evrace_msgs/TargetGate
  evrace_msgs/RaceStatus
)
set(EVRACE_MSG_TYPES ${EVRACE_MSG_TYPES} PARENT_SCOPE)

set(idl_root ${CMAKE_CURRENT_SOURCE_DIR})
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(work_root ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_work)
set(EVRACE_MSGS_GEN_DIR ${gen_root} PARENT_SCOPE)

# All IDL files an IDL includes, recursively (fastddsgen must rerun when any of them changes).
function(evrace_idl_includes idl_file out_var)
  set(pending ${idl_file})
  set(found "")
  while(pending)
    list(POP_FRONT pending current)
    file(STRINGS ${current} include_lines REGEX "^[ \t]*#include[ \t]+\"[^\"]+\"")
    foreach(line ${include_lines})
      string(REGEX REPLACE "^[ \t]*#include[ \t]+\"([^\"]+)\".*" "\\1" rel "${line}")
      set(dep ${idl_root}/${rel})
      if(NOT EXISTS ${dep})
        message(FATAL_ERROR "${current}: #include \"${rel}\" not found under ${idl_root}")
      endif()
      if(NOT dep IN_LIST found)
        list(APPEND found ${dep})
        list(APPEND pending ${dep})
      endif()
    endforeach()
  endwhile()
  set(${out_var} ${found} PARENT_SCOPE)
endfunction()

set(generated_sources "")
set(generated_headers "")
set(msg_files "")
foreach(type ${EVRACE_MSG_TYPES})
  string(REPLACE "/" ";" parts ${type})
  list(GET parts 0 pkg)
  list(GET parts 1 name)
  set(idl ${idl_root}/${pkg}/msg/${name}.idl)
  set(msg ${idl_root}/${pkg}/msg/${name}.msg)
  foreach(f ${idl} ${msg})
    if(NOT EXISTS ${f})
      message(FATAL_ERROR "message type ${type}: missing ${f}")
    endif()
  endforeach()
  list(APPEND msg_files ${msg})
  evrace_idl_includes(${idl} idl_deps)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl})

  # Trap 2 (INTEROP.md): fastddsgen re-emits every included IDL next to the requested one.
  # Each IDL is generated into its own scratch folder, so parallel runs never write the same
  # file, and only its own four files are copied to gen/<pkg>/msg: one true copy per type.
  set(work ${work_root}/${pkg}/${name})
  set(out_dir ${gen_root}/${pkg}/msg)
  set(own_files ${name}.h ${name}.cxx ${name}PubSubTypes.h ${name}PubSubTypes.cxx)
  set(outputs "")
  set(work_files "")
  foreach(f ${own_files})
    list(APPEND outputs ${out_dir}/${f})
    list(APPEND work_files ${work}/${f})
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    # Trap 1: the output directory must exist.
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${work}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${work} ${out_dir}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -typeros2 -replace -I ${idl_root} -d ${work} ${idl}
    COMMAND ${CMAKE_COMMAND} -E copy ${work_files} ${out_dir}
    DEPENDS ${idl} ${idl_deps}
    COMMENT "fastddsgen ${pkg}/msg/${name}.idl"
    VERBATIM)
  list(APPEND generated_sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
  list(APPEND generated_headers ${out_dir}/${name}.h ${out_dir}/${name}PubSubTypes.h)
endforeach()

# Generated code is not ours: no project warning flags, never -Werror.
add_library(evrace_msgs_generated STATIC ${generated_sources} ${generated_headers})
# SYSTEM: our -Wconversion/-Wshadow must not fire on generated headers in our own code.
target_include_directories(evrace_msgs_generated SYSTEM PUBLIC ${gen_root})
target_link_libraries(evrace_msgs_generated PUBLIC fastcdr fastrtps)
set_target_properties(evrace_msgs_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The .msg texts, embedded at build time from the committed files (the single source of the
# ROS 2 schema text; tests/msgs checks it against the IDL field by field).
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_msg_texts.cpp)
string(REPLACE ";" "," types_csv "${EVRACE_MSG_TYPES}")
add_custom_command(
  OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DIDL_ROOT=${idl_root} -DTYPES=${types_csv} -DOUTPUT=${embedded_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedMsgTexts.cmake
  DEPENDS ${msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedMsgTexts.cmake
  COMMENT "Embedding ROS 2 .msg texts"
  VERBATIM)

add_library(evrace_msgs STATIC
  src/schemas.cpp
  ${embedded_cpp})
target_include_directories(evrace_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(evrace_msgs PUBLIC evrace_msgs_generated fastcdr fastrtps)
set_target_properties(evrace_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
evrace_warnings(evrace_msgs)
