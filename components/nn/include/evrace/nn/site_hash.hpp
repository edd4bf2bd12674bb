#pragma once
// Open-addressing hash map from a packed site key to the site's index in its active set.
// Rulebooks look up every neighbour of every site, so this is on the hot path of rulebook
// construction; std::unordered_map allocates per node and is several times slower.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace evrace::nn {

// Packs (batch, row, col) so that integer order equals (batch, row, col) order.
// Limits: row, col < 2^21, batch < 2^21.
inline constexpr int32_t kMaxSiteCoordinate = (1 << 21) - 1;
inline uint64_t pack_site_key(int32_t batch, int32_t row, int32_t col) {
  return (static_cast<uint64_t>(batch) << 42) | (static_cast<uint64_t>(row) << 21) |
         static_cast<uint64_t>(col);
}

class SiteHashMap {
 public:
  // Capacity for at least `expected` keys at a load factor of at most 1/2.
  explicit SiteHashMap(size_t expected);

  // Inserts key -> value; returns false (and leaves the map unchanged) if key was present.
  bool insert(uint64_t key, int32_t value);
  // The value stored for key, or -1.
  int32_t find(uint64_t key) const;
  size_t size() const { return size_; }

 private:
  size_t slot_of(uint64_t key) const;

  static constexpr uint64_t kEmpty = ~uint64_t{0};
  std::vector<uint64_t> keys_;
  std::vector<int32_t> values_;
  size_t mask_ = 0;
  int shift_ = 60;
  size_t size_ = 0;
};

}  // namespace evrace::nn
