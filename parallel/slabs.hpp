/// \file slabs.hpp
/// Splitting a row of cell columns into contiguous slabs of nearly equal
/// cost. Pure functions (no MPI), so that every rank computes the same
/// boundaries from the same costs and the tests can check them directly.
#pragma once

#include <algorithm>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace reefsph {

/// Slab starts s[0..parts] (s[0] = 0, s[parts] = n): slab k is the columns
/// [s[k], s[k+1]). Built from the left, each slab taking as many columns as
/// fit under `bound` while leaving one column for each later slab; the
/// remainder goes to the last slab. Returns an empty vector when the last
/// slab would exceed `bound`. Requires n >= parts >= 1.
inline std::vector<int> fill_slabs(std::span<const long> cost, int parts, long bound) {
  const int n = static_cast<int>(cost.size());
  std::vector<int> s(static_cast<std::size_t>(parts) + 1, 0);
  int c = 0;
  for (int k = 0; k + 1 < parts; ++k) {
    s[static_cast<std::size_t>(k)] = c;
    long load = cost[static_cast<std::size_t>(c++)];  // every slab has at least one column
    while (c < n - (parts - 1 - k) && load + cost[static_cast<std::size_t>(c)] <= bound)
      load += cost[static_cast<std::size_t>(c++)];
  }
  s[static_cast<std::size_t>(parts) - 1] = c;
  s[static_cast<std::size_t>(parts)] = n;
  long last = 0;
  for (int q = c; q < n; ++q) last += cost[static_cast<std::size_t>(q)];
  if (last > bound) return {};
  return s;
}

/// The split of `cost` (one entry per cell column, e.g. its particle count)
/// into `parts` non-empty contiguous slabs whose largest total is the
/// smallest possible (binary search on the bound; fill_slabs decides
/// whether a bound can be met). Columns of zero cost are shared out like
/// any other; when every cost is zero the columns are split evenly.
inline std::vector<int> balanced_slabs(std::span<const long> cost, int parts) {
  const int n = static_cast<int>(cost.size());
  if (parts < 1 || n < parts)
    throw std::invalid_argument("balanced_slabs: " + std::to_string(n) + " columns cannot make " +
                                std::to_string(parts) + " non-empty slabs");
  const long total = std::accumulate(cost.begin(), cost.end(), 0L);
  if (total == 0) {
    std::vector<int> s(static_cast<std::size_t>(parts) + 1);
    for (int k = 0; k <= parts; ++k)
      s[static_cast<std::size_t>(k)] = static_cast<int>(static_cast<long>(n) * k / parts);
    return s;
  }
  long lo = std::max(*std::max_element(cost.begin(), cost.end()), (total + parts - 1) / parts);
  long hi = total;  // one slab may take everything but one column per other slab: always feasible
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (fill_slabs(cost, parts, mid).empty())
      lo = mid + 1;
    else
      hi = mid;
  }
  return fill_slabs(cost, parts, lo);
}

/// Total cost of each slab.
inline std::vector<long> slab_loads(std::span<const long> cost, std::span<const int> starts) {
  std::vector<long> load(starts.size() - 1, 0);
  for (std::size_t k = 0; k + 1 < starts.size(); ++k)
    for (int c = starts[k]; c < starts[k + 1]; ++c) load[k] += cost[static_cast<std::size_t>(c)];
  return load;
}

}  // namespace reefsph
