rosbag2_bagfile_information:
  version: 5
  storage_identifier: mcap
  duration:
    nanoseconds: 1600256
  starting_time:
    nanoseconds_since_epoch: 1797150388637258662
  message_count: 50
  topics_with_message_count:
    - topic_metadata:
        name: /event_camera/events
        type: event_camera_msgs/msg/EventPacket
        serialization_format: cdr
        offered_qos_profiles: "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n"
      message_count: 50
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - driver_synthetic_evt3_0.mcap
  files:
    - path: driver_synthetic_evt3_0.mcap
      starting_time:
        nanoseconds_since_epoch: 1797150388637258662
      duration:
        nanoseconds: 1600256
      message_count: 50
