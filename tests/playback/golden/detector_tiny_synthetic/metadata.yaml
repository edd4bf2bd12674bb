rosbag2_bagfile_information:
  version: 5
  storage_identifier: mcap
  duration:
    nanoseconds: 9075097
  starting_time:
    nanoseconds_since_epoch: 1797157578247354923
  message_count: 10
  topics_with_message_count:
    - topic_metadata:
        name: /detector/detections
        type: vision_msgs/msg/Detection2DArray
        serialization_format: cdr
        offered_qos_profiles: "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n"
      message_count: 10
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - detector_tiny_synthetic_0.mcap
  files:
    - path: detector_tiny_synthetic_0.mcap
      starting_time:
        nanoseconds_since_epoch: 1797157578247354923
      duration:
        nanoseconds: 9075097
      message_count: 10
