// LayerProfile: per-name wall-time totals in first-seen order.

#include "evrace/nn/layer_profile.hpp"

namespace evrace::nn {

void LayerProfile::add(const std::string& name, double ms) {
  // A network has a few dozen layers: a linear search keeps the first-seen order for free.
  for (Entry& e : entries_) {
    if (e.name == name) {
      e.ms += ms;
      ++e.calls;
      return;
    }
  }
  entries_.push_back({name, ms, 1});
}

double LayerProfile::total_ms() const {
  double total = 0;
  for (const Entry& e : entries_) total += e.ms;
  return total;
}

}  // namespace evrace::nn
