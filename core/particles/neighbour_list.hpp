/// \file neighbour_list.hpp
/// Per-step neighbour lists: the pairs within the kernel support found by one
/// cell-list pass, with F = (dW/dr)/r cached, replayed by later passes that
/// see the same positions (the continuity pass of symplectic Euler). A replay
/// visits the pairs in exactly the order of the cell-list loop, so its sums
/// are bitwise equal to that loop's.
///
/// Storage is a fixed number of slots per particle (no allocation during a
/// pass). A particle with more neighbours than slots marks the list as
/// overflowed: that step falls back to the cell-list loop, and grow() gives
/// the list more slots before the next step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/physics/pair_loop.hpp"

namespace reefsph {

template <int D>
class NeighbourList {
 public:
  /// Room for n owned particles with `slots` neighbours each.
  void reserve(std::size_t n, int slots) {
    slots_ = slots;
    n_ = n;
    // Free the old rows before allocating the new: growing in place would
    // hold both for a moment, and the peak resident memory with them.
    std::vector<std::uint32_t>().swap(index_);
    std::vector<double>().swap(F_);
    count_.assign(n, 0);
    index_.assign(n * static_cast<std::size_t>(slots), 0);
    F_.assign(n * static_cast<std::size_t>(slots), 0.0);
  }
  /// Called before a recording pass: resize for n owned particles (no
  /// allocation when n fits) and give more slots if the last pass overflowed.
  void prepare(std::size_t n) {
    int want = slots_;
    if (max_count_ > slots_) want = max_count_ + max_count_ / 4 + 1;
    if (n > n_ || want != slots_) reserve(std::max(n, n_), want);
    n_used_ = n;
    max_count_ = 0;
    valid_ = false;
  }
  /// The recording pass calls this for each block of pairs within the
  /// support, in summation order. Pairs past the slots are counted, not
  /// stored: the list is then invalid (finish()).
  void record_block(std::size_t a, const std::uint32_t* b, const double* F, int n) {
    const int c = count_[a];
    count_[a] = c + n;
    const int fit = std::min(slots_ - c, n);
    if (fit <= 0) return;
    const std::size_t at = a * static_cast<std::size_t>(slots_) + static_cast<std::size_t>(c);
    std::copy(b, b + fit, index_.data() + at);
    std::copy(F, F + fit, F_.data() + at);
  }
  void begin_particle(std::size_t a) { count_[a] = 0; }
  /// After the recording pass: valid if no particle overflowed.
  void finish() {
    int m = 0;
    for (std::size_t a = 0; a < n_used_; ++a) m = std::max(m, count_[a]);
    max_count_ = m;
    valid_ = m <= slots_;
  }
  bool valid() const { return valid_; }
  int slots() const { return slots_; }
  int max_count() const { return max_count_; }
  int count(std::size_t a) const { return count_[a]; }
  const std::uint32_t* index(std::size_t a) const { return index_.data() + a * static_cast<std::size_t>(slots_); }
  const double* F(std::size_t a) const { return F_.data() + a * static_cast<std::size_t>(slots_); }

 private:
  int slots_ = 0;
  std::size_t n_ = 0, n_used_ = 0;
  int max_count_ = 0;
  bool valid_ = false;
  std::vector<int> count_;
  std::vector<std::uint32_t> index_;
  std::vector<double> F_;
};

namespace detail {
/// Observer of a pair loop that records every pair into a neighbour list.
template <int D>
struct Recorder {
  NeighbourList<D>& list;
  void begin(std::size_t a) const { list.begin_particle(a); }
  void block(std::size_t a, const PairBlock& blk) const { list.record_block(a, blk.b, blk.F, blk.n); }
};
}  // namespace detail

/// pair_loop that also records every pair within the support into `list`.
template <int D, class Kernel, class Terms, class Store>
void pair_loop_recording(const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel, const Terms& terms,
                         Store&& store, Threading threading, NeighbourList<D>& list) {
  detail::Recorder<D> rec{list};
  pair_loop<D>(cells, f, kernel, terms, store, threading, rec);
  list.finish();
}

namespace detail {
/// No kernel: a replay of terms that need only dx, r^2 and F.
struct NoKernel {};
}  // namespace detail

/// Replay a valid list in the recording loop's order and blocks, so the sums
/// are bitwise that loop's. The list caches F; terms that need W get it from
/// `kernel`, evaluated at the same r as the cell-list loop would.
template <int D, class Kernel, class Terms, class Store>
void list_pair_loop(const NeighbourList<D>& list, std::size_t n_owned, const FieldView<D>& f, const Kernel& kernel,
                    const Terms& terms, Store&& store, Threading threading) {
  static_assert(!Terms::needs_W || !std::is_same_v<Kernel, detail::NoKernel>,
                "terms that need W are replayed with a kernel");
  const long n = static_cast<long>(n_owned);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
  for (long ai = 0; ai < n; ++ai) {
    const auto a = static_cast<std::size_t>(ai);
    detail::Summer<D, Terms> sum;
    const int c = list.count(a);
    const std::uint32_t* idx = list.index(a);
    const double* F = list.F(a);
    alignas(64) double W[detail::kBlock];
    for (int k = 0; k < c; k += detail::kBlock) {
      const int m = std::min(detail::kBlock, c - k);
      if constexpr (Terms::needs_W) {
        for (int j = 0; j < m; ++j) {
          const std::size_t b = idx[k + j];
          double r2 = 0.0;
          for (int d = 0; d < D; ++d) {
            const double dx = f.x[d][a] - f.x[d][b];
            r2 += dx * dx;
          }
          W[j] = kernel.W(std::sqrt(r2));
        }
      }
      sum.add(f, a, idx + k, F + k, W, m, terms);
    }
    store(a, sum.total());
  }
}

/// Replay of terms that need only dx, r^2 and F.
template <int D, class Terms, class Store>
void list_pair_loop(const NeighbourList<D>& list, std::size_t n_owned, const FieldView<D>& f, const Terms& terms,
                    Store&& store, Threading threading) {
  list_pair_loop<D>(list, n_owned, f, detail::NoKernel{}, terms, store, threading);
}

}  // namespace reefsph
