#pragma once
// The recorder as a DDS node: discovers writers through the participant's builtin publication
// listener (topic name, type name, offered reliability/durability), subscribes to the selected
// ROS topics with a raw type under the writer's type name and a reader QoS that matches the writer
// (reliable where it is reliable), and writes every sample's serialized bytes unchanged into a
// rosbag2 folder (RosbagWriter). Log time = receive time (system clock), publish time = the
// writer's source timestamp, as `ros2 bag record` does.
//
// Threads: Fast DDS's listener threads only take samples into a queue (bounded by
// max_queue_bytes: when it is full the listener waits, so a reliable writer is slowed, never
// dropped); one worker creates readers for new topics and writes the queue to the bag.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/recorder/recorder_params.hpp"
#include "evrace/recorder/rosbag_writer.hpp"

namespace evrace::recorder {

struct RecordedTopic {
  std::string name;  // ROS name
  std::string type;  // ROS type
  std::string offered_qos_yaml;
  bool reliable = false;
  uint64_t messages = 0;
  uint64_t lost = 0;  // samples the middleware reported lost (best effort gaps)
};

struct RecorderCounters {
  uint64_t messages = 0;      // written to the bag
  uint64_t bytes = 0;         // payload bytes written
  uint64_t lost = 0;          // reported lost by the readers (all topics)
  uint64_t dropped = 0;       // taken but not written (after a write failure or at shutdown)
  uint64_t queue_waits = 0;   // times a listener waited for queue space (back-pressure)
  uint64_t bytes_on_disk = 0;
  size_t files = 0;
};

class Recorder {
 public:
  // Creates the participant (with the discovery listener) and the bag folder (partial
  // metadata.yaml). Throws core::DdsError / bag::BagError / core::ParamError.
  Recorder(const RecorderParams& params, core::ParticipantOptions participant);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start();
  // Stops subscribing, writes what was received, closes the bag (final metadata.yaml).
  // Idempotent. Rethrows a write failure (e.g. disk full) once, naming the file.
  void stop();

  // True once writing failed (disk full, ...); error() has the reason. Nothing recorded before
  // the fault is lost (the file keeps every finished chunk; `evrace bag recover` indexes it).
  bool failed() const { return failed_.load(); }
  std::exception_ptr error() const;

  std::vector<RecordedTopic> topics() const;
  RecorderCounters counters() const;
  // Waits until `count` topics are subscribed and each has a matched writer.
  bool wait_for_topics(size_t count, std::chrono::milliseconds timeout) const;
  const std::filesystem::path& folder() const { return folder_; }
  core::Participant& participant() { return *participant_; }

  struct Discovered;  // a writer seen by discovery (recorder.cpp)
  struct Subscription;
  struct Queued {
    int topic = 0;
    uint64_t log_ns = 0;
    uint64_t publish_ns = 0;
    std::vector<uint8_t> data;
  };
  // Called from the listeners (recorder.cpp).
  void on_discovered(Discovered d);
  void on_sample(int topic, uint64_t publish_ns, std::vector<uint8_t>&& data);

 private:
  void run();
  void subscribe_pending();
  void write_queued(std::deque<Queued>& batch);
  void delete_readers();

  RecorderParams params_;
  std::filesystem::path folder_;
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Participant> diagnostics_participant_;
  std::unique_ptr<class RecorderDiscoveryListener> discovery_;
  std::unique_ptr<RosbagWriter> bag_;
  core::RateLatencyStats stats_;
  std::unique_ptr<core::DiagnosticsPublisher> diagnostics_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable work_cv_;   // worker: new samples or discoveries
  std::condition_variable space_cv_;  // listeners: queue space
  std::vector<Discovered> pending_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::map<std::string, int> topic_index_;  // ROS name -> subscriptions_ index
  std::deque<Queued> queue_;
  uint64_t queue_bytes_ = 0;
  RecorderCounters counters_;
  bool closing_ = false;  // listeners drop instead of waiting
  std::exception_ptr error_;

  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  bool started_ = false;
  bool stopped_ = false;
  std::thread worker_;
};

}  // namespace evrace::recorder
