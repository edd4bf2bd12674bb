#include "evrace/recorder/recorder.hpp"

#include <fmt/core.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "evrace/bag/qos_yaml.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/recorder/qos_mapping.hpp"
#include "evrace/recorder/raw_type.hpp"
#include "evrace/recorder/ros_names.hpp"

namespace evrace::recorder {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

struct Recorder::Discovered {
  std::string ros_topic;
  std::string ros_type;
  std::string dds_type;
  bag::OfferedQos offered;
};

namespace {

class RawReaderListener : public dds::DataReaderListener {
 public:
  RawReaderListener(Recorder& recorder, int topic) : recorder_(recorder), topic_(topic) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto publish_ns = static_cast<uint64_t>(info.source_timestamp.to_ns());
      recorder_.on_sample(topic_, publish_ns, std::move(sample_.data));
      sample_.data = {};
    }
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    lost.store(static_cast<uint64_t>(status.total_count), std::memory_order_relaxed);
  }
  std::atomic<uint64_t> lost{0};

 private:
  Recorder& recorder_;
  int topic_;
  RawSample sample_;
};

bool has_reader_profile(const std::string& name) {
  eprosima::fastrtps::SubscriberAttributes unused;
  return eprosima::fastrtps::xmlparser::XMLProfileManager::fillSubscriberAttributes(name, unused, false) ==
         eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK;
}

}  // namespace

struct Recorder::Subscription {
  RecordedTopic info;
  std::unique_ptr<RawReaderListener> listener;
  dds::DataReader* reader = nullptr;
  int bag_topic = 0;
  uint64_t lost_reported = 0;
};

// Discovery callbacks arrive on Fast DDS's builtin threads: only hand the writer over.
class RecorderDiscoveryListener : public dds::DomainParticipantListener {
 public:
  RecorderDiscoveryListener(Recorder& recorder, std::vector<rtps::GuidPrefix_t> own)
      : recorder_(recorder), own_(std::move(own)) {}
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    for (const auto& prefix : own_) {
      if (info.info.guid().guidPrefix == prefix) return;  // our own diagnostics writer
    }
    const std::string dds_topic = info.info.topicName().to_string();
    const std::string dds_type = info.info.typeName().to_string();
    auto topic = ros_topic_from_dds(dds_topic);
    auto type = ros_type_from_dds(dds_type);
    if (!topic || !type) return;  // not a ROS topic (services, plain DDS)
    recorder_.on_discovered({*topic, *type, dds_type,
                             offered_from_discovery(info.info.m_qos.m_reliability,
                                                    info.info.m_qos.m_durability)});
  }

 private:
  Recorder& recorder_;
  std::vector<rtps::GuidPrefix_t> own_;
};

Recorder::Recorder(const RecorderParams& params, core::ParticipantOptions participant)
    : params_(params), folder_(params.output.empty() ? default_bag_name() : params.output) {
  RosbagWriterOptions wo;
  wo.folder = folder_;
  wo.compression = parse_compression(params_.compression);
  wo.chunk_size_bytes = params_.chunk_size_bytes;
  wo.sync_chunks = params_.sync_chunks;
  wo.max_file_bytes = params_.max_bag_size_bytes;
  wo.max_file_duration_ns = static_cast<uint64_t>(params_.max_bag_duration_s * 1e9);
  if (participant.node_name.empty()) participant.node_name = "recorder";
  bag_ = std::make_unique<RosbagWriter>(wo);
  std::vector<rtps::GuidPrefix_t> own;
  if (params_.diagnostics_period_s > 0) {
    // Its own participant: the recorder's participant registers raw types under every name it
    // records, including diagnostic_msgs::msg::dds_::DiagnosticArray_ when another node publishes
    // /diagnostics.
    core::ParticipantOptions dp = participant;
    dp.node_name = participant.node_name + "_diagnostics";
    diagnostics_participant_ = std::make_unique<core::Participant>(dp);
    own.push_back(diagnostics_participant_->dds()->guid().guidPrefix);
  }
  // The discovery listener goes to create_participant itself, after everything it calls into
  // exists: set afterwards, writers discovered in between were never recorded (issue
  // "Robustness": /planner/target missed by the main job's recorder). The recorder's own
  // participant has readers only, so only the diagnostics participant's writers are ours.
  // Discovery callbacks need a non-empty mask; data_on_readers must stay off or it would take
  // precedence over the readers' own on_data_available.
  discovery_ = std::make_unique<RecorderDiscoveryListener>(*this, own);
  participant.listener = discovery_.get();
  participant.listener_mask = dds::StatusMask::all();
  participant.listener_mask >> dds::StatusMask::data_on_readers();
  participant_ = std::make_unique<core::Participant>(participant);
  if (diagnostics_participant_) {
    diagnostics_ = std::make_unique<core::DiagnosticsPublisher>(
        *diagnostics_participant_, participant.node_name,
        std::chrono::milliseconds(static_cast<int64_t>(params_.diagnostics_period_s * 1e3)));
    diagnostics_->add("recorded", stats_, {});
  }
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (...) {  // stop() explicitly to see a write failure
  }
  if (participant_) participant_->dds()->set_listener(nullptr);
}

void Recorder::start() {
  if (started_) return;
  started_ = true;
  worker_ = std::thread([this] { run(); });
  if (diagnostics_) diagnostics_->start();
}

void Recorder::stop() {
  if (!stopped_) {
    stopped_ = true;
    stop_.store(true);
    work_cv_.notify_all();
    if (worker_.joinable()) {
      worker_.join();
    } else {
      delete_readers();
      try {
        bag_->close();
      } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
        failed_ = true;
      }
    }
    if (diagnostics_) diagnostics_->stop();
    std::exception_ptr e;
    {
      std::lock_guard lock(mutex_);
      e = error_;
    }
    if (e) std::rethrow_exception(e);
  }
}

std::exception_ptr Recorder::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void Recorder::on_discovered(Discovered d) {
  if (!topic_selected(d.ros_topic, params_.topics, params_.namespaces)) return;
  std::lock_guard lock(mutex_);
  if (topic_index_.count(d.ros_topic) != 0) return;
  for (const Discovered& p : pending_) {
    if (p.ros_topic == d.ros_topic) return;
  }
  pending_.push_back(std::move(d));
  work_cv_.notify_all();
}

void Recorder::on_sample(int topic, uint64_t publish_ns, std::vector<uint8_t>&& data) {
  const uint64_t log_ns = static_cast<uint64_t>(core::now_ns());
  std::unique_lock lock(mutex_);
  const uint64_t size = data.size();
  if (!closing_ && !failed_ && !queue_.empty() && queue_bytes_ + size > params_.max_queue_bytes) {
    ++counters_.queue_waits;
    space_cv_.wait(lock, [&] {
      return closing_ || failed_ || queue_.empty() || queue_bytes_ + size <= params_.max_queue_bytes;
    });
  }
  if (closing_ || failed_) {
    ++counters_.dropped;
    return;
  }
  queue_.push_back({topic, log_ns, publish_ns, std::move(data)});
  queue_bytes_ += size;
  work_cv_.notify_one();
}

void Recorder::subscribe_pending() {
  std::vector<Discovered> pending;
  {
    std::lock_guard lock(mutex_);
    pending.swap(pending_);
  }
  core::Logger log("recorder");
  for (Discovered& d : pending) {
    auto sub = std::make_unique<Subscription>();
    sub->info.name = d.ros_topic;
    sub->info.type = d.ros_type;
    sub->info.offered_qos_yaml = bag::offered_qos_yaml({d.offered});
    sub->info.reliable = d.offered.reliability == bag::Reliability::Reliable;
    // A reliable writer is recorded with the reliable profile (KEEP_ALL): a topic's own profile
    // may keep only the last few samples (e.g. /planner/target's KEEP_LAST 10).
    const std::string profile = sub->info.reliable                ? core::profiles::reliable_reader
                                : has_reader_profile(d.ros_topic) ? d.ros_topic
                                                                  : core::profiles::sensor_reader;
    dds::DataReaderQos qos;
    if (participant_->dds_subscriber()->get_datareader_qos_from_profile(profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw core::DdsError(fmt::format("{}: no data_reader profile '{}' (recording {})",
                                       participant_->profiles_file(), profile, d.ros_topic));
    }
    match_reader_to(d.offered, qos);
    dds::Topic* topic = nullptr;
    try {
      topic = participant_->topic(d.ros_topic, dds::TypeSupport(new RawPubSubType(d.dds_type)));
    } catch (const core::DdsError& e) {
      log.warn("not recording {}: {}", d.ros_topic, e.what());
      continue;
    }
    int index = 0;
    {
      std::lock_guard lock(mutex_);
      if (failed_) return;
      index = static_cast<int>(subscriptions_.size());
    }
    sub->bag_topic = bag_->add_topic(d.ros_topic, d.ros_type, sub->info.offered_qos_yaml);
    if (!bag_->known_type(sub->bag_topic)) {
      log.warn("{}: type {} is not known to evrace; recorded with an empty schema", d.ros_topic,
               d.ros_type);
    }
    sub->listener = std::make_unique<RawReaderListener>(*this, index);
    // Samples may arrive at once; they are written by this thread, after the push below.
    sub->reader = participant_->dds_subscriber()->create_datareader(
        topic, qos, sub->listener.get(),
        dds::StatusMask::data_available() << dds::StatusMask::sample_lost());
    if (sub->reader == nullptr) {
      throw core::DdsError(fmt::format("cannot create DataReader on {} ({}, profile '{}')",
                                       d.ros_topic, d.ros_type, profile));
    }
    const bool reliable = sub->info.reliable;
    {
      std::lock_guard lock(mutex_);
      topic_index_[d.ros_topic] = index;
      subscriptions_.push_back(std::move(sub));
    }
    log.info("recording {} ({}, {})", d.ros_topic, d.ros_type, reliable ? "reliable" : "best effort");
  }
}

void Recorder::write_queued(std::deque<Queued>& batch) {
  uint64_t written = 0;
  uint64_t bytes = 0;
  std::vector<uint64_t> per_topic;
  {
    std::lock_guard lock(mutex_);
    per_topic.assign(subscriptions_.size(), 0);
  }
  std::vector<int> bag_topics;
  {
    std::lock_guard lock(mutex_);
    for (const auto& s : subscriptions_) bag_topics.push_back(s->bag_topic);
  }
  for (Queued& q : batch) {
    if (failed_.load()) break;
    try {
      bag_->write(bag_topics.at(static_cast<size_t>(q.topic)), q.log_ns, q.publish_ns, q.data);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      failed_ = true;
      space_cv_.notify_all();
      break;
    }
    ++written;
    bytes += q.data.size();
    ++per_topic[static_cast<size_t>(q.topic)];
    stats_.record(static_cast<int64_t>(q.log_ns) - static_cast<int64_t>(q.publish_ns), q.data.size());
  }
  std::lock_guard lock(mutex_);
  counters_.messages += written;
  counters_.bytes += bytes;
  counters_.dropped += batch.size() - written;
  for (size_t i = 0; i < per_topic.size(); ++i) subscriptions_[i]->info.messages += per_topic[i];
  for (auto& s : subscriptions_) {
    const uint64_t lost = s->listener->lost.load();
    if (lost > s->lost_reported) {
      stats_.add_drop("lost", lost - s->lost_reported);
      s->lost_reported = lost;
    }
  }
  counters_.bytes_on_disk = bag_->bytes_on_disk();
  counters_.files = bag_->file_count();
}

void Recorder::run() {
  core::Logger log("recorder");
  try {
    while (true) {
      std::deque<Queued> batch;
      bool pending = false;
      {
        std::unique_lock lock(mutex_);
        work_cv_.wait_for(lock, std::chrono::milliseconds(100),
                          [&] { return stop_.load() || !queue_.empty() || !pending_.empty(); });
        batch.swap(queue_);
        queue_bytes_ = 0;
        pending = !pending_.empty();
      }
      space_cv_.notify_all();
      if (pending && !stop_.load()) subscribe_pending();
      write_queued(batch);
      if (stop_.load() && batch.empty()) break;
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    failed_ = true;
  }
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  space_cv_.notify_all();
  delete_readers();
  std::deque<Queued> rest;
  {
    std::lock_guard lock(mutex_);
    rest.swap(queue_);
    queue_bytes_ = 0;
  }
  write_queued(rest);
  try {
    bag_->close();
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_ = true;
  }
  std::lock_guard lock(mutex_);
  counters_.bytes_on_disk = bag_->bytes_on_disk();
  counters_.files = bag_->file_count();
}

void Recorder::delete_readers() {
  participant_->dds()->set_listener(nullptr);
  std::vector<Subscription*> subs;
  {
    std::lock_guard lock(mutex_);
    for (auto& s : subscriptions_) subs.push_back(s.get());
  }
  for (Subscription* s : subs) {
    if (s->reader == nullptr) continue;
    s->reader->set_listener(nullptr);
    participant_->dds_subscriber()->delete_datareader(s->reader);
    s->reader = nullptr;
  }
}

std::vector<RecordedTopic> Recorder::topics() const {
  std::lock_guard lock(mutex_);
  std::vector<RecordedTopic> out;
  for (const auto& s : subscriptions_) {
    RecordedTopic t = s->info;
    t.lost = s->listener->lost.load();
    out.push_back(t);
  }
  return out;
}

RecorderCounters Recorder::counters() const {
  std::lock_guard lock(mutex_);
  RecorderCounters c = counters_;
  c.lost = 0;
  for (const auto& s : subscriptions_) c.lost += s->listener->lost.load();
  return c;
}

bool Recorder::wait_for_topics(size_t count, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    size_t matched = 0;
    {
      std::lock_guard lock(mutex_);
      for (const auto& s : subscriptions_) {
        if (s->reader == nullptr) continue;
        dds::SubscriptionMatchedStatus status;
        s->reader->get_subscription_matched_status(status);
        if (status.current_count > 0) ++matched;
      }
    }
    if (matched >= count) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace evrace::recorder
