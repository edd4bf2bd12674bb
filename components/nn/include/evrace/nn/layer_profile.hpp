#pragma once
// Where a forward (or backward) spends its time, layer by layer: set RunOptions::profile and every
// Sequential layer and the GRU step add their wall time under their name. Used by
// `evrace bench detector` to show which layers carry the per-window latency; a null profile (the
// default) costs one pointer test per layer.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace evrace::nn {

class LayerProfile {
 public:
  struct Entry {
    std::string name;  // layer name, " (backward)" appended for backward passes
    double ms = 0;     // total wall time over all calls
    int64_t calls = 0;
  };
  // Adds one call's time; entries keep the order in which names were first seen.
  void add(const std::string& name, double ms);
  const std::vector<Entry>& entries() const { return entries_; }
  double total_ms() const;
  void clear() { entries_.clear(); }

 private:
  std::vector<Entry> entries_;
};

// Times a scope into a profile (nothing when the profile is null; callers then pass an empty
// name, so that an unprofiled run builds no strings).
class ProfileScope {
 public:
  ProfileScope(LayerProfile* profile, std::string name)
      : profile_(profile), name_(std::move(name)),
        start_(profile != nullptr ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point()) {}
  ~ProfileScope() {
    if (profile_ == nullptr) return;
    profile_->add(name_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count());
  }
  ProfileScope(const ProfileScope&) = delete;
  ProfileScope& operator=(const ProfileScope&) = delete;

 private:
  LayerProfile* profile_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace evrace::nn
