<?xml version="1.0" encoding="UTF-8" ?>
<!--
  evrace QoS profiles for Fast DDS 2.9 (Debian 12). Read by evrace::core::Participant (or any Fast DDS
  program through FASTRTPS_DEFAULT_PROFILES_FILE). See README.md beside this file for the why.
  Endpoints look up a profile named after their ROS topic ("/event_camera/events"), the way
  rmw_fastrtps does, and fall back to one of the evrace_* profiles that the code names.
  Every policy that differs between Fast DDS and ROS 2 defaults is set explicitly.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Same-host traffic: a 32 MiB segment and messages up to 4 MiB, so a 1 ms event packet
           at 24 Mev/s (about 50 KB in evt3, 190 KB in mono) is one message, never fragmented.
           (The builtin SHM transport has 512 KiB and 65,500-byte messages.) -->
      <transport_descriptor>
        <transport_id>evrace_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
        <port_queue_capacity>1024</port_queue_capacity>
        <healthy_check_timeout_ms>1000</healthy_check_timeout_ms>
      </transport_descriptor>
      <!-- Discovery (multicast) and other hosts. Large samples are fragmented to 64 KB datagrams;
           the kernel caps the socket buffers at net.core.{w,r}mem_max. -->
      <transport_descriptor>
        <transport_id>evrace_udp</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>65500</maxMessageSize>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <non_blocking_send>false</non_blocking_send>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="evrace_participant" is_default_profile="true">
      <rtps>
        <name>evrace</name>
        <userTransports>
          <transport_id>evrace_shm</transport_id>
          <transport_id>evrace_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- ROS "sensor data": BEST_EFFORT, VOLATILE, KEEP_LAST 5. A late packet is worth less than
         the next one; a slow reader loses packets instead of slowing the driver. -->
    <data_writer profile_name="evrace_sensor_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>5</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>5</max_samples_per_instance>
          <allocated_samples>5</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <!-- fastddsgen sizes unbounded sequences at 100 elements: PREALLOCATED would fail. -->
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="evrace_sensor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>5</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>5</max_samples_per_instance>
          <allocated_samples>5</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Recording and transport benchmarks: nothing may be lost. KEEP_ALL bounded at 500 samples
         (0.5 s of 1 ms packets); a full history blocks write() up to max_blocking_time, so a slow
         reader slows the writer instead of losing data. Heartbeats every 50 ms let a lost
         message be repaired quickly (Fast DDS's default is 3 s). -->
    <data_writer profile_name="evrace_reliable_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>500</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
          <allocated_samples>50</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="evrace_reliable_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>500</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
          <allocated_samples>50</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ROS 2 default QoS: RELIABLE, VOLATILE, KEEP_LAST 10 (detections, commands, diagnostics). -->
    <data_writer profile_name="evrace_default_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="evrace_default_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Profiles named after topics (looked up first). Names are fully qualified ROS names. -->
    <data_writer profile_name="/event_camera/events">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="/event_camera/events">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The planner's target, one per event window: ROS default QoS plus a deadline. A window
         comes every ~10 ms at race speed; none for 250 ms means the detections are stale, and
         the controller hovers (its reader's deadline-missed status). The writer offers the same
         period (DDS matches a writer only if it offers a deadline at most the requested one;
         a ROS 2 writer with the default infinite deadline does not match this reader). -->
    <data_writer profile_name="/planner/target">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="/planner/target">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- PX4's uXRCE-DDS writers are BEST_EFFORT: a reliable reader would never match them. -->
    <data_reader profile_name="/fmu/out/vehicle_odometry">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
