#include "evrace/recorder/qos_mapping.hpp"

namespace evrace::recorder {

namespace dds = eprosima::fastdds::dds;

bag::OfferedQos offered_from_discovery(const dds::ReliabilityQosPolicy& reliability,
                                       const dds::DurabilityQosPolicy& durability) {
  bag::OfferedQos q;
  q.history = bag::History::Unknown;
  q.depth = 0;
  q.reliability = reliability.kind == dds::RELIABLE_RELIABILITY_QOS ? bag::Reliability::Reliable
                                                                     : bag::Reliability::BestEffort;
  q.durability = durability.kind == dds::VOLATILE_DURABILITY_QOS ? bag::Durability::Volatile
                                                                  : bag::Durability::TransientLocal;
  return q;
}

void match_reader_to(const bag::OfferedQos& offered, dds::DataReaderQos& qos) {
  qos.reliability().kind = offered.reliability == bag::Reliability::Reliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = offered.durability == bag::Durability::TransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
  // A recorder observes: it requests no deadline (a topic profile may, e.g. /planner/target's),
  // so that every writer matches it whatever it offers.
  qos.deadline().period = eprosima::fastrtps::c_TimeInfinite;
}

void apply_offered(const bag::OfferedQos& offered, dds::DataWriterQos& qos) {
  if (offered.reliability == bag::Reliability::Reliable) {
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  } else if (offered.reliability == bag::Reliability::BestEffort) {
    qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  }
  if (offered.durability == bag::Durability::TransientLocal) {
    qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  } else if (offered.durability == bag::Durability::Volatile) {
    qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  }
  if (offered.history == bag::History::KeepLast && offered.depth > 0) {
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = static_cast<int32_t>(offered.depth);
    if (qos.resource_limits().max_samples_per_instance > 0 &&
        qos.resource_limits().max_samples_per_instance < qos.history().depth) {
      qos.resource_limits().max_samples_per_instance = qos.history().depth;
      if (qos.resource_limits().max_samples < qos.history().depth) {
        qos.resource_limits().max_samples = qos.history().depth;
      }
    }
  } else if (offered.history == bag::History::KeepAll) {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  }
}

}  // namespace evrace::recorder
