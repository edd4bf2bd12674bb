// Active-set validation, lookup and the cached rulebooks.

#include "evrace/nn/active_set.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace evrace::nn {

namespace {

bool site_less(const Site& a, const Site& b) {
  if (a.batch != b.batch) return a.batch < b.batch;
  if (a.row != b.row) return a.row < b.row;
  return a.col < b.col;
}

std::string describe(const Site& s) {
  return "(batch " + std::to_string(s.batch) + ", row " + std::to_string(s.row) + ", col " +
         std::to_string(s.col) + ")";
}

// Every stride-2 window [2o, 2o+2] that contains position p, clipped to the output size.
void windows_containing(int32_t p, int32_t out_size, int32_t& first, int32_t& last) {
  first = std::max(0, (p - 1) / 2);  // smallest o with 2o+2 >= p (p >= 0)
  last = std::min(out_size - 1, p / 2);
}

// Planes up to this many positions (batch x rows x cols) build their rulebooks with a dense
// position -> site index table (one array read per lookup) instead of the hash map: 16 MiB of
// int32 at most; the paper's 191 x 255 plane at 15 lanes is 0.73 M positions.
constexpr int64_t kDenseIndexLimit = int64_t{4} << 20;

class DenseIndex {
 public:
  DenseIndex(const std::vector<Site>& sites, int32_t rows, int32_t cols, int32_t batch)
      : rows_(rows), cols_(cols), index_(static_cast<size_t>(int64_t{batch} * rows * cols), -1) {
    for (size_t i = 0; i < sites.size(); ++i) index_[offset(sites[i].batch, sites[i].row, sites[i].col)] = static_cast<int32_t>(i);
  }
  int32_t find(int32_t batch, int32_t row, int32_t col) const {
    if (row < 0 || row >= rows_ || col < 0 || col >= cols_) return -1;
    return index_[offset(batch, row, col)];
  }

 private:
  size_t offset(int32_t batch, int32_t row, int32_t col) const {
    return static_cast<size_t>((int64_t{batch} * rows_ + row) * cols_ + col);
  }
  int32_t rows_, cols_;
  std::vector<int32_t> index_;
};

bool small_plane(int32_t rows, int32_t cols, int32_t batch) {
  return int64_t{rows} * cols * batch <= kDenseIndexLimit;
}

// Appends, for every output site and offset, the active input `at(output, k)` (or nothing).
template <class Find, class InputOf>
void fill_rules(Rulebook& rb, const std::vector<Site>& outputs, const Find& find, const InputOf& input_of) {
  for (auto& v : rb.in_idx) v.reserve(outputs.size());
  for (auto& v : rb.out_idx) v.reserve(outputs.size());
  for (int32_t o = 0; o < static_cast<int32_t>(outputs.size()); ++o) {
    for (int k = 0; k < kKernelOffsets; ++k) {
      const Site in = input_of(outputs[static_cast<size_t>(o)], k);
      const int32_t i = find(in.batch, in.row, in.col);
      if (i >= 0) {
        rb.in_idx[k].push_back(i);
        rb.out_idx[k].push_back(o);
      }
    }
  }
}

}  // namespace

size_t Rulebook::pair_count() const {
  size_t n = 0;
  for (const auto& v : in_idx) n += v.size();
  return n;
}

ActiveSet::ActiveSet(int32_t rows, int32_t cols, int32_t batch_size, std::vector<Site> sites)
    : rows_(rows), cols_(cols), batch_size_(batch_size), sites_(std::move(sites)) {}

ActiveSetPtr ActiveSet::create(int32_t rows, int32_t cols, int32_t batch_size,
                               std::vector<Site> sites) {
  if (rows <= 0 || cols <= 0 || rows > kMaxSiteCoordinate || cols > kMaxSiteCoordinate) {
    throw std::invalid_argument("active set: plane " + std::to_string(rows) + " x " +
                                std::to_string(cols) + " is empty or too large");
  }
  if (batch_size < 0 || batch_size > kMaxSiteCoordinate) {
    throw std::invalid_argument("active set: bad batch size " + std::to_string(batch_size));
  }
  if (sites.size() > static_cast<size_t>(INT32_MAX)) {
    throw std::invalid_argument("active set: too many sites");
  }
  for (size_t i = 0; i < sites.size(); ++i) {
    const Site& s = sites[i];
    if (s.batch < 0 || s.batch >= batch_size || s.row < 0 || s.row >= rows || s.col < 0 ||
        s.col >= cols) {
      throw std::invalid_argument("active set: site " + std::to_string(i) + " " + describe(s) +
                                  " is outside the " + std::to_string(batch_size) + " x " +
                                  std::to_string(rows) + " x " + std::to_string(cols) +
                                  " batch x plane");
    }
    if (i > 0 && !site_less(sites[i - 1], s)) {
      throw std::invalid_argument("active set: site " + std::to_string(i) + " " + describe(s) +
                                  " does not come after site " + std::to_string(i - 1) + " " +
                                  describe(sites[i - 1]) +
                                  " (sites must be unique and sorted by batch, row, col)");
    }
  }
  return ActiveSetPtr(new ActiveSet(rows, cols, batch_size, std::move(sites)));
}

const SiteHashMap& ActiveSet::hash() const {
  std::call_once(hash_once_, [this] {
    auto map = std::make_unique<SiteHashMap>(sites_.size());
    for (size_t i = 0; i < sites_.size(); ++i) {
      const Site& s = sites_[i];
      map->insert(pack_site_key(s.batch, s.row, s.col), static_cast<int32_t>(i));
    }
    hash_ = std::move(map);
  });
  return *hash_;
}

int32_t ActiveSet::find(int32_t batch, int32_t row, int32_t col) const {
  if (batch < 0 || batch >= batch_size_ || row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    return -1;
  }
  return hash().find(pack_site_key(batch, row, col));
}

const Rulebook& ActiveSet::submanifold_rules() const {
  std::call_once(submanifold_once_, [this] {
    auto rb = std::make_unique<Rulebook>();
    rb->n_in = size();
    rb->n_out = size();
    // Outputs visited in order, so each offset's pairs come out sorted by output index.
    const auto input_of = [](const Site& o, int k) { return Site{o.batch, o.row + k / 3 - 1, o.col + k % 3 - 1}; };
    if (small_plane(rows_, cols_, batch_size_)) {
      const DenseIndex index(sites_, rows_, cols_, batch_size_);
      fill_rules(*rb, sites_, [&](int32_t b, int32_t r, int32_t c) { return index.find(b, r, c); }, input_of);
    } else {
      fill_rules(*rb, sites_, [&](int32_t b, int32_t r, int32_t c) { return find(b, r, c); }, input_of);
    }
    submanifold_ = std::move(rb);
  });
  return *submanifold_;
}

const Downsample& ActiveSet::downsample() const {
  std::call_once(downsample_once_, [this] {
    if (rows_ < 3 || cols_ < 3) {
      throw std::invalid_argument("3x3 stride-2 rule: plane " + std::to_string(rows_) + " x " +
                                  std::to_string(cols_) + " is smaller than the 3 x 3 kernel");
    }
    const int32_t out_rows = (rows_ - 3) / 2 + 1;
    const int32_t out_cols = (cols_ - 3) / 2 + 1;
    std::vector<Site> out_sites;
    if (small_plane(out_rows, out_cols, batch_size_)) {
      // Mark every window that contains an active input, then scan the marks in order.
      std::vector<uint8_t> marked(static_cast<size_t>(int64_t{batch_size_} * out_rows * out_cols), 0);
      for (const Site& s : sites_) {
        int32_t r0 = 0, r1 = 0, c0 = 0, c1 = 0;
        windows_containing(s.row, out_rows, r0, r1);
        windows_containing(s.col, out_cols, c0, c1);
        for (int32_t r = r0; r <= r1; ++r)
          for (int32_t c = c0; c <= c1; ++c)
            marked[static_cast<size_t>((int64_t{s.batch} * out_rows + r) * out_cols + c)] = 1;
      }
      for (int32_t b = 0; b < batch_size_; ++b)
        for (int32_t r = 0; r < out_rows; ++r)
          for (int32_t c = 0; c < out_cols; ++c)
            if (marked[static_cast<size_t>((int64_t{b} * out_rows + r) * out_cols + c)] != 0) out_sites.push_back({b, r, c});
    } else {
      // Candidate outputs: every window that contains an active input. Sorting the packed keys
      // gives (batch, row, col) order; duplicates are removed.
      std::vector<uint64_t> keys;
      keys.reserve(sites_.size() * 2);
      for (const Site& s : sites_) {
        int32_t r0 = 0, r1 = 0, c0 = 0, c1 = 0;
        windows_containing(s.row, out_rows, r0, r1);
        windows_containing(s.col, out_cols, c0, c1);
        for (int32_t r = r0; r <= r1; ++r) {
          for (int32_t c = c0; c <= c1; ++c) {
            keys.push_back(pack_site_key(s.batch, r, c));
          }
        }
      }
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
      out_sites.resize(keys.size());
      constexpr uint64_t kMask = (uint64_t{1} << 21) - 1;
      for (size_t i = 0; i < keys.size(); ++i) {
        out_sites[i] = Site{static_cast<int32_t>(keys[i] >> 42),
                            static_cast<int32_t>((keys[i] >> 21) & kMask),
                            static_cast<int32_t>(keys[i] & kMask)};
      }
    }
    auto result = std::make_unique<Downsample>();
    result->rules.n_in = size();
    result->rules.n_out = static_cast<int32_t>(out_sites.size());
    const auto input_of = [](const Site& o, int k) { return Site{o.batch, 2 * o.row + k / 3, 2 * o.col + k % 3}; };
    if (small_plane(rows_, cols_, batch_size_)) {
      const DenseIndex index(sites_, rows_, cols_, batch_size_);
      fill_rules(result->rules, out_sites, [&](int32_t b, int32_t r, int32_t c) { return index.find(b, r, c); }, input_of);
    } else {
      fill_rules(result->rules, out_sites, [&](int32_t b, int32_t r, int32_t c) { return find(b, r, c); }, input_of);
    }
    result->output = ActiveSet::create(out_rows, out_cols, batch_size_, std::move(out_sites));
    downsample_ = std::move(result);
  });
  return *downsample_;
}

ActiveSetPtr union_of(const ActiveSetPtr& a, const ActiveSetPtr& b) {
  if (a->rows() != b->rows() || a->cols() != b->cols() || a->batch_size() != b->batch_size()) {
    throw std::invalid_argument("active set union: planes differ (" + std::to_string(a->rows()) +
                                " x " + std::to_string(a->cols()) + " x batch " +
                                std::to_string(a->batch_size()) + " vs " +
                                std::to_string(b->rows()) + " x " + std::to_string(b->cols()) +
                                " x batch " + std::to_string(b->batch_size()) + ")");
  }
  if (a == b || a->sites() == b->sites()) {
    return a;
  }
  std::vector<Site> merged;
  merged.reserve(a->sites().size() + b->sites().size());
  std::set_union(a->sites().begin(), a->sites().end(), b->sites().begin(), b->sites().end(),
                 std::back_inserter(merged), site_less);
  return ActiveSet::create(a->rows(), a->cols(), a->batch_size(), std::move(merged));
}

}  // namespace evrace::nn
