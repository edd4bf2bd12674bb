#pragma once
// Recycling the head's dormant hidden units (after ReDo, Sokar et al. 2023, "The dormant neuron
// phenomenon in deep reinforcement learning"). The ReLU after head.fc1 loses most of its 1,024
// units during training: on the shipped model 623 never fire on 3,600 test windows (docs/MODEL.md).
// A unit that is negative for every input gets no gradient and never comes back by itself.
//
// The trainer shows the recycler the ReLU's output of every recorded step; every `every` updates
// the units that fired on none of the windows seen since the last recycle get fresh incoming
// weights (their head.fc1 column, He's normal(0, sqrt(2 / fan-in)), bias 0) and zero outgoing
// weights (their head.fc2 row), so the network's output does not change at the recycle itself;
// the Adam moments of those entries restart from zero.

#include <cstdint>
#include <vector>

#include "evrace/nn/adam.hpp"
#include "evrace/nn/elementwise_activation.hpp"
#include "evrace/nn/tensor.hpp"
#include "evrace/train/lane_model.hpp"

namespace evrace::train {

class DormantUnitRecycler {
 public:
  // The model's head must be to_dense (optional), fc1, ReLU, fc2 (std::invalid_argument otherwise).
  explicit DormantUnitRecycler(LaneModel& model);

  // After a recorded forward: counts, per unit, the windows (rows) of the ReLU's latest saved
  // output where it is positive.
  void observe_last_step();
  // Re-initialises the units that fired on no observed window and clears the counts. `seed`
  // decides the new weights (the trainer passes a function of its seed and the update), so a run
  // is deterministic. Units of fc1 and fc2 that `adam` does not optimise are left alone (0 is
  // returned). Returns how many units were recycled.
  int64_t recycle(nn::Adam& adam, uint64_t seed);

  int64_t units() const { return static_cast<int64_t>(fired_.size()); }
  int64_t windows_observed() const { return windows_; }
  // Per unit, the windows it fired on since the last recycle (a checkpoint keeps them).
  const std::vector<int64_t>& fired() const { return fired_; }
  // Throws std::invalid_argument if `fired` has another size or a negative count.
  void restore(const std::vector<int64_t>& fired, int64_t windows);

 private:
  const nn::ElementwiseActivation* relu_ = nullptr;
  nn::Parameter fc1_weight_, fc1_bias_, fc2_weight_;
  std::vector<int64_t> fired_;
  int64_t windows_ = 0;
};

}  // namespace evrace::train
