/// \file neighbour_list.hpp
/// Per-step neighbour lists: the pairs within the kernel support found by one
/// cell-list pass, replayed by later passes that see the same positions (the
/// continuity pass of symplectic Euler). A replay visits the pairs in exactly
/// the order of the cell-list loop and evaluates the kernel at the same r, so
/// its sums are bitwise equal to that loop's. Only the neighbour's index is
/// stored (4 bytes a pair): caching F = (dW/dr)/r as well took 8 bytes more
/// a pair, 400 bytes per particle at h = 2 dp, for a few percent of speed.
///
/// Storage holds the pairs there are, not a fixed row per particle: each
/// thread fills pages of a pool (a bump counter hands them out) with whole
/// rows, and each particle keeps where its row starts. Where the rows lie
/// depends on the threads; what a row holds, and in which order, does not.
/// The pool is sized from the last recording (no allocation during a pass);
/// a step that needs more pairs than it holds marks the list invalid (that
/// step's replays fall back to the cell-list loop) and prepare() grows the
/// pool before the next one.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "core/particles/threading.hpp"
#include "core/physics/pair_loop.hpp"

namespace reefsph {

template <int D>
class NeighbourList {
 public:
  /// first_guess: pairs per particle assumed before the first recording has
  /// counted them (about 21 within 2h = 3 dp, 45 within 4 dp).
  explicit NeighbourList(int first_guess = 28) : first_guess_(first_guess) {}

  /// Called before a recording pass over n owned particles: resizes the
  /// per-particle arrays (allocation only when n grows), grows the pool if
  /// the last recording overflowed it or came within 5% of its end, and
  /// resets the threads' pages.
  void prepare(std::size_t n) {
    if (n > start_.size()) {
      start_.resize(n);
      count_.resize(n);
    }
    n_used_ = n;
    const int threads = max_threads();
    if (static_cast<int>(cursor_.size()) < threads) cursor_.resize(static_cast<std::size_t>(threads));
    // A row never straddles pages, so a page holds at least two of the
    // longest rows seen; pages are small enough that every thread's last,
    // part-filled page wastes little of the pool.
    const std::size_t expect = pairs_ ? pairs_ : n * static_cast<std::size_t>(first_guess_);
    const std::size_t want_page = std::max<std::size_t>(
        std::size_t{2} * static_cast<std::size_t>(max_count_),
        std::clamp<std::size_t>(std::bit_ceil(expect / (16 * static_cast<std::size_t>(threads)) + 1), 256, 4096));
    const std::size_t need = expect + expect / 10 + static_cast<std::size_t>(threads + 1) * want_page;
    if (overflow_ || page_ < std::size_t{2} * static_cast<std::size_t>(max_count_) || need > capacity() ||
        pairs_ + pairs_ / 20 > capacity()) {
      page_ = want_page;
      allocate(std::max(need, capacity()));
    }
    next_page_.store(0, std::memory_order_relaxed);
    for (auto& c : cursor_) c = Cursor{};
    overflow_ = false;
    valid_ = false;
  }
  /// The recording pass calls this before the first block of particle a.
  void begin_particle(std::size_t a) {
    const Cursor& c = cursor();
    start_[a] = c.at == kNone ? 0 : c.at;
    count_[a] = 0;
  }
  /// The recording pass calls this for each block of pairs within the
  /// support, in summation order. Pairs that find no room are counted, not
  /// stored: the list is then invalid (finish()).
  void record_block(std::size_t a, const std::uint32_t* b, int n) {
    Cursor& c = cursor();
    const int have = count_[a];
    count_[a] = have + n;
    if (c.at == kNone && have > 0) return;  // this row already ran out of room
    if (c.at + static_cast<std::size_t>(n) > c.end) {
      // The row moves, whole, to a fresh page.
      const std::size_t p = next_page_.fetch_add(1, std::memory_order_relaxed);
      if (p >= pages_ || static_cast<std::size_t>(have + n) > page_) {
        c = Cursor{};
        overflow_flag_.store(true, std::memory_order_relaxed);
        return;
      }
      const std::size_t at = p * page_;
      std::copy_n(index_.get() + start_[a], have, index_.get() + at);
      start_[a] = at;
      c.at = at + static_cast<std::size_t>(have);
      c.end = at + page_;
    }
    std::copy(b, b + n, index_.get() + c.at);
    c.at += static_cast<std::size_t>(n);
  }
  /// After the recording pass: valid if every pair found room.
  void finish() {
    std::size_t total = 0;
    int m = 0;
    for (std::size_t a = 0; a < n_used_; ++a) {
      total += static_cast<std::size_t>(count_[a]);
      m = std::max(m, count_[a]);
    }
    pairs_ = total;
    max_count_ = m;
    overflow_ = overflow_flag_.exchange(false, std::memory_order_relaxed);
    valid_ = !overflow_;
  }
  bool valid() const { return valid_; }
  /// Pairs of the last recording (all of them, also when it overflowed).
  std::size_t pairs() const { return pairs_; }
  /// Pairs the pool holds.
  std::size_t capacity() const { return pages_ * page_; }
  int max_count() const { return max_count_; }
  int count(std::size_t a) const { return count_[a]; }
  const std::uint32_t* index(std::size_t a) const { return index_.get() + start_[a]; }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max() / 2;
  /// A thread's place in its current page; a cache line each, so that the
  /// threads' cursors never share one.
  struct alignas(64) Cursor {
    std::size_t at = kNone, end = kNone;
  };
  Cursor& cursor() {
#ifdef _OPENMP
    return cursor_[static_cast<std::size_t>(omp_get_thread_num())];
#else
    return cursor_[0];
#endif
  }
  void allocate(std::size_t pairs) {
    if (page_ == 0) page_ = 4096;
    pages_ = (pairs + page_ - 1) / page_;
    // Free before allocating (the peak would hold both), and leave the pool
    // uninitialised: pages no recording reaches never become resident.
    index_.reset();
    index_.reset(new std::uint32_t[pages_ * page_]);
  }

  int first_guess_;
  std::size_t page_ = 0, pages_ = 0;
  std::size_t n_used_ = 0, pairs_ = 0;
  int max_count_ = 0;
  bool valid_ = false, overflow_ = false;
  std::atomic<bool> overflow_flag_{false};
  std::atomic<std::size_t> next_page_{0};
  std::vector<Cursor> cursor_;
  std::vector<std::size_t> start_;
  std::vector<int> count_;
  std::unique_ptr<std::uint32_t[]> index_;
};

namespace detail {
/// Observer of a pair loop that records every pair into a neighbour list.
template <int D>
struct Recorder {
  NeighbourList<D>& list;
  void begin(std::size_t a) const { list.begin_particle(a); }
  void block(std::size_t a, const PairBlock& blk) const { list.record_block(a, blk.b, blk.n); }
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

/// Replay a valid list in the recording loop's order and blocks, so the sums
/// are bitwise that loop's: r, F and (for terms that need it) W evaluated from
/// `kernel` at the same r^2 as the cell-list loop.
template <int D, class Kernel, class Terms, class Store>
void list_pair_loop(const NeighbourList<D>& list, std::size_t n_owned, const FieldView<D>& f, const Kernel& kernel,
                    const Terms& terms, Store&& store, Threading threading) {
  const long n = static_cast<long>(n_owned);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
  for (long ai = 0; ai < n; ++ai) {
    const auto a = static_cast<std::size_t>(ai);
    detail::Summer<D, Terms> sum;
    const int c = list.count(a);
    const std::uint32_t* idx = list.index(a);
    alignas(64) double F[detail::kBlock];
    alignas(64) double W[detail::kBlock];
    for (int k = 0; k < c; k += detail::kBlock) {
      const int m = std::min(detail::kBlock, c - k);
      for (int j = 0; j < m; ++j) {
        const std::size_t b = idx[k + j];
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const double dx = f.x[d][a] - f.x[d][b];
          r2 += dx * dx;
        }
        const double r = std::sqrt(r2);
        F[j] = kernel.F(r);
        if constexpr (Terms::needs_W) W[j] = kernel.W(r);
      }
      sum.add(f, a, idx + k, F, W, m, terms);
    }
    store(a, sum.total());
  }
}

}  // namespace reefsph
