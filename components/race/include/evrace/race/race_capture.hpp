#pragma once
// A race's stack traffic as a capture, and its replay (the design card's test style: recorded
// inputs played into the planner and controller must give the recorded setpoints exactly).
//
// BagCapture writes a rosbag2 MCAP folder, log time = sim time, with the topics the DDS stack
// uses for the same data:
//   inputs   /detector/detections           vision_msgs/Detection2DArray (stamp = window's last event)
//            /fmu/out/vehicle_odometry      px4_msgs/VehicleOdometry   } what PX4 reported at
//            /fmu/out/vehicle_status        px4_msgs/VehicleStatus     } each control tick
//   outputs  /fmu/in/offboard_control_mode  px4_msgs/OffboardControlMode
//            /fmu/in/trajectory_setpoint    px4_msgs/TrajectorySetpoint
//            /fmu/in/vehicle_command        px4_msgs/VehicleCommand
// replay_capture feeds the inputs, in recorded order, to a RaceStack and compares each output
// with the recorded message byte for byte (CDR).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "evrace/controller/offboard_link.hpp"
#include "evrace/core/px4_interface.hpp"
#include "evrace/planner/race_planner.hpp"
#include "evrace/race/race_stack.hpp"

namespace evrace::recorder {
class RosbagWriter;
}

namespace evrace::race {

class RaceCapture {
 public:
  virtual ~RaceCapture() = default;
  // The detector's boxes for the window ending at window_ns, delivered at t_ns.
  virtual void on_detections(int64_t t_ns, int64_t window_ns, std::span<const planner::GateBox> boxes) = 0;
  // A control tick: its inputs and what the stack sent to PX4.
  virtual void on_tick(int64_t t_ns, const core::px4::VehicleOdometry& odometry,
                       const core::px4::VehicleStatus& status, const controller::OffboardOutputs& out) = 0;
};

class BagCapture : public RaceCapture {
 public:
  // Creates the bag folder (must not exist or be empty). Throws bag::BagError naming it.
  explicit BagCapture(const std::filesystem::path& folder);
  ~BagCapture() override;
  void on_detections(int64_t t_ns, int64_t window_ns, std::span<const planner::GateBox> boxes) override;
  void on_tick(int64_t t_ns, const core::px4::VehicleOdometry& odometry,
               const core::px4::VehicleStatus& status, const controller::OffboardOutputs& out) override;
  void close();  // finishes the bag (metadata.yaml); idempotent
  uint64_t messages() const;

 private:
  std::unique_ptr<recorder::RosbagWriter> writer_;
  int detections_ = 0, odometry_ = 0, status_ = 0, heartbeat_ = 0, setpoint_ = 0, command_ = 0;
};

struct ReplayResult {
  uint64_t detections = 0;  // windows played into the planner
  uint64_t ticks = 0;       // control ticks run
  uint64_t outputs_compared = 0;
  bool equal = true;
  std::string first_difference;  // topic, index and log time of the first output that differs
};

// Throws bag::BagError for an unreadable bag, std::runtime_error for an incomplete one (a topic
// without a message count, or fewer messages than counted: a truncated file would replay a prefix
// and look equal) and for a message that does not decode (naming the topic and its index).
ReplayResult replay_capture(const std::filesystem::path& bag, const StackConfig& config);

}  // namespace evrace::race
