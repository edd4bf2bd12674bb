#pragma once
// DDS QoS <-> the offered_qos_profiles entries rosbag2 stores per topic (bag/qos_yaml.hpp).

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/attributes/WriterAttributes.h>
#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include "evrace/bag/qos_yaml.hpp"

namespace evrace::recorder {

// What discovery tells about a remote writer: reliability and durability. History is not sent
// over discovery, so it is recorded as ROS 2 does (history 3 "unknown", depth 0).
bag::OfferedQos offered_from_discovery(const eprosima::fastdds::dds::ReliabilityQosPolicy& reliability,
                                       const eprosima::fastdds::dds::DurabilityQosPolicy& durability);

// A reader that matches such a writer: reliable only when it is, transient local only when it is
// (so latched samples are recorded too); everything else stays as the XML profile set it.
void match_reader_to(const bag::OfferedQos& offered, eprosima::fastdds::dds::DataReaderQos& qos);

// A player's writer with the recorded profile: reliability, durability, and history/depth when
// the bag knows them (history unknown or system default keeps the XML profile's).
void apply_offered(const bag::OfferedQos& offered, eprosima::fastdds::dds::DataWriterQos& qos);

}  // namespace evrace::recorder
