// Linear probing with a multiplicative (Fibonacci) hash of the packed key.

#include "evrace/nn/site_hash.hpp"

namespace evrace::nn {

SiteHashMap::SiteHashMap(size_t expected) {
  size_t capacity = 16;
  int bits = 4;
  while (capacity < 2 * expected) {
    capacity *= 2;
    ++bits;
  }
  shift_ = 64 - bits;
  keys_.assign(capacity, kEmpty);
  values_.assign(capacity, -1);
  mask_ = capacity - 1;
}

size_t SiteHashMap::slot_of(uint64_t key) const {
  // The high bits of the product mix all key bits.
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
}

bool SiteHashMap::insert(uint64_t key, int32_t value) {
  if (2 * (size_ + 1) > keys_.size()) {
    // Grow so the load factor stays at most 1/2 (keeps probe chains short).
    SiteHashMap bigger(2 * (size_ + 1));
    for (size_t i = 0; i < keys_.size(); ++i) {
      if (keys_[i] != kEmpty) {
        bigger.insert(keys_[i], values_[i]);
      }
    }
    *this = std::move(bigger);
  }
  size_t slot = slot_of(key);
  while (keys_[slot] != kEmpty) {
    if (keys_[slot] == key) {
      return false;
    }
    slot = (slot + 1) & mask_;
  }
  keys_[slot] = key;
  values_[slot] = value;
  ++size_;
  return true;
}

int32_t SiteHashMap::find(uint64_t key) const {
  size_t slot = slot_of(key);
  while (keys_[slot] != kEmpty) {
    if (keys_[slot] == key) {
      return values_[slot];
    }
    slot = (slot + 1) & mask_;
  }
  return -1;
}

}  // namespace evrace::nn
