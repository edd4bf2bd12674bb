// Active sets (validation, lookup, union), the site hash map and rulebook construction against
// brute-force enumeration.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "evrace/nn/active_set.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/nn/site_hash.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SiteHashMap, GivenManyKeys_WhenInsertedAndLookedUp_ThenEveryValueIsFoundAndOthersAreNot) {
  SiteHashMap map(4);  // grows past its first capacity
  for (int32_t i = 0; i < 5000; ++i) {
    ASSERT_TRUE(map.insert(pack_site_key(i % 3, i / 7, i % 101), i));
  }
  EXPECT_EQ(map.size(), 5000U);
  for (int32_t i = 0; i < 5000; ++i) {
    ASSERT_EQ(map.find(pack_site_key(i % 3, i / 7, i % 101)), i);
  }
  EXPECT_EQ(map.find(pack_site_key(3, 0, 0)), -1);
  EXPECT_FALSE(map.insert(pack_site_key(0, 0, 0), 7));
  EXPECT_EQ(map.find(pack_site_key(0, 0, 0)), 0);
}

TEST(SiteKey, GivenSites_WhenPacked_ThenKeyOrderIsBatchRowColOrder) {
  EXPECT_LT(pack_site_key(0, 5, 200), pack_site_key(0, 6, 0));
  EXPECT_LT(pack_site_key(0, 2000, 2000), pack_site_key(1, 0, 0));
  EXPECT_LT(pack_site_key(1, 3, 4), pack_site_key(1, 3, 5));
}

TEST(ActiveSet, GivenBadSites_WhenCreated_ThenErrorNamesTheSiteAndValue) {
  EXPECT_NE(error_of([] { ActiveSet::create(4, 4, 1, {{0, 1, 1}, {0, 1, 0}}); })
                .find("site 1 (batch 0, row 1, col 0) does not come after site 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { ActiveSet::create(4, 4, 1, {{0, 1, 1}, {0, 1, 1}}); }).find("site 1"),
            std::string::npos);
  EXPECT_NE(error_of([] { ActiveSet::create(4, 4, 1, {{0, 4, 0}}); })
                .find("site 0 (batch 0, row 4, col 0) is outside"),
            std::string::npos);
  EXPECT_NE(error_of([] { ActiveSet::create(4, 4, 1, {{1, 0, 0}}); }).find("batch 1"),
            std::string::npos);
  EXPECT_NE(error_of([] { ActiveSet::create(0, 4, 1, {}); }).find("plane 0 x 4"),
            std::string::npos);
}

TEST(ActiveSet, GivenSites_WhenFind_ThenIndexOrMinusOneOutsideAndInactive) {
  const ActiveSetPtr s = ActiveSet::create(5, 6, 2, {{0, 0, 0}, {0, 4, 5}, {1, 2, 3}});
  EXPECT_EQ(s->find(0, 0, 0), 0);
  EXPECT_EQ(s->find(0, 4, 5), 1);
  EXPECT_EQ(s->find(1, 2, 3), 2);
  EXPECT_EQ(s->find(1, 0, 0), -1);
  EXPECT_EQ(s->find(0, -1, 0), -1);
  EXPECT_EQ(s->find(0, 0, 6), -1);
  EXPECT_EQ(s->find(2, 0, 0), -1);
}

TEST(ActiveSet, GivenTwoSets_WhenUnion_ThenSortedMergeAndSameObjectForEqualSets) {
  const ActiveSetPtr a = ActiveSet::create(3, 3, 1, {{0, 0, 0}, {0, 2, 2}});
  const ActiveSetPtr b = ActiveSet::create(3, 3, 1, {{0, 1, 1}, {0, 2, 2}});
  const ActiveSetPtr u = union_of(a, b);
  EXPECT_EQ(u->sites(), (std::vector<Site>{{0, 0, 0}, {0, 1, 1}, {0, 2, 2}}));
  EXPECT_EQ(union_of(a, ActiveSet::create(3, 3, 1, a->sites())), a);
  EXPECT_THROW(union_of(a, ActiveSet::create(3, 4, 1, {})), std::invalid_argument);
}

// Brute force: every (output, offset) whose input is active, in output order.
void expect_rules(const Rulebook& rb, const ActiveSet& in, const ActiveSet& out, bool stride2) {
  for (int k = 0; k < kKernelOffsets; ++k) {
    std::vector<int32_t> want_in, want_out;
    for (int32_t o = 0; o < out.size(); ++o) {
      const Site& s = out.sites()[o];
      const int32_t i = stride2 ? in.find(s.batch, 2 * s.row + k / 3, 2 * s.col + k % 3)
                                : in.find(s.batch, s.row + k / 3 - 1, s.col + k % 3 - 1);
      if (i >= 0) {
        want_in.push_back(i);
        want_out.push_back(o);
      }
    }
    EXPECT_EQ(rb.in_idx[k], want_in) << "offset " << k;
    EXPECT_EQ(rb.out_idx[k], want_out) << "offset " << k;
    EXPECT_TRUE(std::is_sorted(rb.in_idx[k].begin(), rb.in_idx[k].end())) << "offset " << k;
  }
}

TEST(Rulebook, GivenRandomSet_WhenSubmanifoldRules_ThenEqualBruteForceAndAreCached) {
  Random rng(61);
  const ActiveSetPtr s = testing::random_active_set(rng, 3, 13, 17, 0.3);
  const Rulebook& rb = s->submanifold_rules();
  expect_rules(rb, *s, *s, false);
  EXPECT_EQ(rb.in_idx[4].size(), static_cast<size_t>(s->size()));  // the centre offset
  EXPECT_EQ(&s->submanifold_rules(), &rb);  // one rulebook per active set
}

TEST(Rulebook, GivenRandomSet_WhenDownsample_ThenOutputSetAndRulesEqualBruteForce) {
  Random rng(62);
  for (int rows : {3, 4, 12, 13}) {
    const ActiveSetPtr s = testing::random_active_set(rng, 2, rows, 14, 0.15);
    const Downsample& d = s->downsample();
    ASSERT_EQ(d.output->rows(), (rows - 3) / 2 + 1);
    ASSERT_EQ(d.output->cols(), (14 - 3) / 2 + 1);
    std::vector<Site> want;
    for (int b = 0; b < 2; ++b)
      for (int r = 0; r < d.output->rows(); ++r)
        for (int c = 0; c < d.output->cols(); ++c) {
          bool any = false;
          for (int k = 0; k < 9; ++k) any = any || s->find(b, 2 * r + k / 3, 2 * c + k % 3) >= 0;
          if (any) want.push_back({b, r, c});
        }
    EXPECT_EQ(d.output->sites(), want) << "rows " << rows;
    expect_rules(d.rules, *s, *d.output, true);
    EXPECT_EQ(&s->downsample(), &d);
  }
}

TEST(Rulebook, GivenEmptySet_WhenRules_ThenEmptyRulebooks) {
  const ActiveSetPtr s = ActiveSet::create(5, 5, 1, {});
  EXPECT_EQ(s->submanifold_rules().pair_count(), 0U);
  EXPECT_EQ(s->downsample().output->size(), 0);
}

}  // namespace
}  // namespace evrace::nn
