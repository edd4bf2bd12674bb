#pragma once
// Typed DataReader whose listener hands every sample to a callback, on Fast DDS's listener thread:
// keep the callback tiny (copy or move the data out, e.g. into a LatestSlot, and return). The
// callback gets the listener's reusable sample by reference and may move or swap from it.
// QoS comes from the XML like Publisher's: the data_reader profile named after the topic, else
// `fallback_profile`. A callback taking (Msg&, const SampleMeta&) also gets the sample's DDS
// source and reception timestamps (transport-only latency).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "evrace/core/participant.hpp"
#include "evrace/core/sample_meta.hpp"

namespace evrace::core {

// Called on the middleware's listener thread when a reader's status changes (keep them short;
// no DDS call on the same reader from them).
struct ReaderHooks {
  // The requested deadline (the XML profile's <deadline>) passed without a sample; total count.
  std::function<void(std::uint64_t total)> deadline_missed;
};

namespace detail {
// Counts the reader's status events; the typed listener derives from it.
class CountingReaderListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;

  std::atomic<std::uint64_t> lost{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::string ros_name;  // for the warning logged on incompatible QoS
  ReaderHooks hooks;     // set before the reader exists
};

// The stamps of a taken sample; a reception time the middleware left unset (0) is read from the
// system clock now, in the listener, which is as close as we can get.
SampleMeta sample_meta(const eprosima::fastdds::dds::SampleInfo& info);

// Non-template half of Subscriber: creates/deletes the DataReader (subscriber.cpp).
struct ReaderEndpoint {
  ReaderEndpoint(Participant& participant, std::string_view topic,
                 const eprosima::fastdds::dds::TypeSupport& type, std::string_view fallback_profile,
                 QosLookup lookup, CountingReaderListener* listener);
  ~ReaderEndpoint();
  ReaderEndpoint(const ReaderEndpoint&) = delete;
  ReaderEndpoint& operator=(const ReaderEndpoint&) = delete;

  int matched() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;

  Participant& participant;
  std::string ros_name;
  std::string profile;
  eprosima::fastdds::dds::DataReader* reader = nullptr;
};
}  // namespace detail

template <typename PubSubT>
class Subscriber {
 public:
  using Msg = typename PubSubT::type;
  using Callback = std::function<void(Msg&)>;
  using MetaCallback = std::function<void(Msg&, const SampleMeta&)>;

  Subscriber(Participant& participant, std::string_view topic, Callback callback,
             std::string_view fallback_profile = profiles::default_reader,
             QosLookup lookup = QosLookup::topic_then_fallback, ReaderHooks hooks = {})
      : Subscriber(participant, topic,
                   MetaCallback([cb = std::move(callback)](Msg& m, const SampleMeta&) { cb(m); }),
                   fallback_profile, lookup, std::move(hooks)) {}

  Subscriber(Participant& participant, std::string_view topic, MetaCallback callback,
             std::string_view fallback_profile = profiles::default_reader,
             QosLookup lookup = QosLookup::topic_then_fallback, ReaderHooks hooks = {})
      : listener_(std::make_unique<Listener>(std::move(callback), std::move(hooks))),
        endpoint_(participant, topic, eprosima::fastdds::dds::TypeSupport(new PubSubT()),
                  fallback_profile, lookup, listener_.get()) {}

  int matched() const { return endpoint_.matched(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return endpoint_.wait_for_matched(count, timeout);
  }
  std::uint64_t received() const { return listener_->received.load(); }
  // Samples the middleware knows it lost (gaps in best-effort sequence numbers) or rejected.
  std::uint64_t lost() const { return listener_->lost.load(); }
  std::uint64_t rejected() const { return listener_->rejected.load(); }
  // Writers found on the topic whose QoS cannot match this reader (e.g. best effort vs reliable).
  std::uint64_t incompatible_qos() const { return listener_->incompatible_qos.load(); }
  // Deadline periods (the profile's <deadline>) that passed without a sample.
  std::uint64_t deadline_missed() const { return listener_->deadline_missed.load(); }
  const std::string& topic() const { return endpoint_.ros_name; }
  const std::string& profile() const { return endpoint_.profile; }
  eprosima::fastdds::dds::DataReader* dds() const { return endpoint_.reader; }

 private:
  class Listener : public detail::CountingReaderListener {
   public:
    Listener(MetaCallback cb, ReaderHooks h) : callback_(std::move(cb)) { hooks = std::move(h); }
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      // One sample object reused: its buffers (e.g. EventPacket.events) keep their capacity.
      while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        received.fetch_add(1, std::memory_order_relaxed);
        callback_(sample_, detail::sample_meta(info));
      }
    }
    std::atomic<std::uint64_t> received{0};

   private:
    MetaCallback callback_;
    Msg sample_;
  };

  // Declared before endpoint_: the reader is deleted (endpoint_ first) before its listener.
  std::unique_ptr<Listener> listener_;
  detail::ReaderEndpoint endpoint_;
};

}  // namespace evrace::core
