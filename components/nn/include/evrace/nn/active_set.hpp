#pragma once
// The active sites of a sparse tensor: (batch, row, col), sorted by (batch, row, col), in a
// rows x cols plane, for batch_size samples. Immutable once built and shared by every tensor
// (activations and gradients) with the same active set; it also caches the rulebooks derived
// from it, so all layers that see the same active set share one rulebook (the cache key is the
// identity of this object).

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "evrace/nn/rulebook.hpp"
#include "evrace/nn/site_hash.hpp"

namespace evrace::nn {

struct Site {
  int32_t batch = 0;
  int32_t row = 0;
  int32_t col = 0;

  bool operator==(const Site&) const = default;
};

class ActiveSet;
using ActiveSetPtr = std::shared_ptr<const ActiveSet>;

// The result of a 3x3 stride-2 rule (strided convolution and max pooling share it).
struct Downsample {
  ActiveSetPtr output;
  Rulebook rules;
};

class ActiveSet : public std::enable_shared_from_this<ActiveSet> {
 public:
  // Throws std::invalid_argument naming the first bad site (index and value): out of the plane,
  // batch outside [0, batch_size), or not strictly increasing in (batch, row, col) order.
  static ActiveSetPtr create(int32_t rows, int32_t cols, int32_t batch_size,
                             std::vector<Site> sites);

  int32_t rows() const { return rows_; }
  int32_t cols() const { return cols_; }
  int32_t batch_size() const { return batch_size_; }
  int32_t size() const { return static_cast<int32_t>(sites_.size()); }
  const std::vector<Site>& sites() const { return sites_; }

  // Index of the site, or -1 if it is not active (including outside the plane).
  int32_t find(int32_t batch, int32_t row, int32_t col) const;

  // Built on first use, then cached; safe to call from several threads.
  const Rulebook& submanifold_rules() const;
  // Output plane (rows-3)/2+1 x (cols-3)/2+1; throws std::invalid_argument if rows or cols < 3.
  const Downsample& downsample() const;

  ActiveSet(const ActiveSet&) = delete;
  ActiveSet& operator=(const ActiveSet&) = delete;

 private:
  ActiveSet(int32_t rows, int32_t cols, int32_t batch_size, std::vector<Site> sites);
  const SiteHashMap& hash() const;

  int32_t rows_;
  int32_t cols_;
  int32_t batch_size_;
  std::vector<Site> sites_;

  mutable std::once_flag hash_once_;
  mutable std::unique_ptr<SiteHashMap> hash_;
  mutable std::once_flag submanifold_once_;
  mutable std::unique_ptr<Rulebook> submanifold_;
  mutable std::once_flag downsample_once_;
  mutable std::unique_ptr<Downsample> downsample_;
};

// The union of two active sets over the same plane and batch (used by the ConvGRU, whose
// input and hidden state may have different active sets). Returns a itself when both are equal.
ActiveSetPtr union_of(const ActiveSetPtr& a, const ActiveSetPtr& b);

}  // namespace evrace::nn
