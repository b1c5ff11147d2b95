// The slab split of the load balancer (parallel/slabs.hpp), against an
// exhaustive search over every split of small rows of columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "parallel/slabs.hpp"

namespace {

using reefsph::balanced_slabs;
using reefsph::slab_loads;

/// Smallest possible maximum slab load over every split into `parts`
/// non-empty contiguous slabs (recursion over the first slab's end).
long best_max(const std::vector<long>& cost, std::size_t from, int parts) {
  const std::size_t n = cost.size();
  if (parts == 1) {
    long s = 0;
    for (std::size_t i = from; i < n; ++i) s += cost[i];
    return s;
  }
  long best = -1, load = 0;
  for (std::size_t end = from + 1; end + static_cast<std::size_t>(parts - 1) <= n; ++end) {
    load += cost[end - 1];
    const long m = std::max(load, best_max(cost, end, parts - 1));
    if (best < 0 || m < best) best = m;
  }
  return best;
}

TEST(Slabs, SplitHasTheSmallestPossibleMaximum) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 12);
    const int parts = 1 + static_cast<int>(rng() % static_cast<unsigned>(n));
    std::vector<long> cost(static_cast<std::size_t>(n));
    // Zero-cost columns (dry parts of a tank) are common: a third of them.
    for (auto& c : cost) c = rng() % 3 == 0 ? 0 : static_cast<long>(rng() % 100);
    const auto s = balanced_slabs(cost, parts);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(parts) + 1);
    EXPECT_EQ(s.front(), 0);
    EXPECT_EQ(s.back(), n);
    for (int k = 0; k < parts; ++k) EXPECT_LT(s[k], s[k + 1]) << "slab " << k << " is empty";
    const auto loads = slab_loads(cost, s);
    const long total = std::accumulate(cost.begin(), cost.end(), 0L);
    if (total > 0) {
      EXPECT_EQ(*std::max_element(loads.begin(), loads.end()), best_max(cost, 0, parts));
    }
  }
}

TEST(Slabs, UniformColumnsSplitEvenly) {
  const std::vector<long> cost(100, 60);
  const auto s = balanced_slabs(cost, 4);
  EXPECT_EQ(s, (std::vector<int>{0, 25, 50, 75, 100}));
}

TEST(Slabs, EmptyRowSplitsByColumns) {
  const std::vector<long> cost(10, 0);
  EXPECT_EQ(balanced_slabs(cost, 3), (std::vector<int>{0, 3, 6, 10}));
}

TEST(Slabs, TooFewColumnsIsAnError) {
  const std::vector<long> cost(3, 1);
  EXPECT_THROW(balanced_slabs(cost, 4), std::invalid_argument);
}

}  // namespace
