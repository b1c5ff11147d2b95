/// \file neighbour_list.hpp
/// Per-step neighbour lists: the pairs within the kernel support found by one
/// cell-list pass, replayed by later passes that see the same positions (the
/// continuity pass of symplectic Euler). A replay visits the pairs in exactly
/// the order of the cell-list loop and evaluates the kernel at the same r, so
/// its sums are bitwise equal to that loop's. A pair takes 2 bytes, the
/// neighbour's index less the particle's (b - a, signed): particles sorted
/// by cell lie near their neighbours in memory. A row with a neighbour
/// farther than 32,767 indices (where the Morton order jumps between large
/// blocks of cells) holds whole 4-byte indices instead, two slots a pair.
/// (Whole indices for every row were 190 bytes per particle at h = 2 dp;
/// caching F = (dW/dr)/r as well took 8 bytes more a pair, 400 bytes per
/// particle, for a few percent of speed.)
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
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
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
      wide_.resize(n);
    }
    n_used_ = n;
    const int threads = max_threads();
    if (static_cast<int>(cursor_.size()) < threads) cursor_.resize(static_cast<std::size_t>(threads));
    // A row never straddles pages, so a page holds at least two of the
    // longest rows seen, wide (two slots a pair); pages are small enough
    // that every thread's last, part-filled page wastes little of the pool.
    const std::size_t expect = pairs_ ? slots_ : n * static_cast<std::size_t>(first_guess_);
    const std::size_t want_page = std::max<std::size_t>(
        std::size_t{4} * static_cast<std::size_t>(max_count_),
        std::clamp<std::size_t>(std::bit_ceil(expect / (16 * static_cast<std::size_t>(threads)) + 1), 256, 4096));
    const std::size_t need = expect + expect / 10 + static_cast<std::size_t>(threads + 1) * want_page;
    if (overflow_ || page_ < std::size_t{4} * static_cast<std::size_t>(max_count_) || need > capacity() ||
        slots_ + slots_ / 20 > capacity()) {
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
    wide_[a] = 0;
  }
  /// The recording pass calls this for each block of pairs within the
  /// support, in summation order. Pairs that find no room are counted, not
  /// stored: the list is then invalid (finish()). A row is the last of its
  /// thread's page while it is recorded, so it can grow (and widen) in place.
  void record_block(std::size_t a, const std::uint32_t* b, int n) {
    if (n <= 0) return;  // a particle's last block may be empty
    Cursor& c = cursor();
    const int have = count_[a];
    count_[a] = have + n;
    if (c.at == kNone && have > 0) return;  // this row already ran out of room
    const bool was_wide = wide_[a] != 0;
    const auto ia = static_cast<std::int64_t>(a);
    std::uint32_t lo = b[0], hi = b[0];
    for (int j = 1; j < n; ++j) {
      lo = std::min(lo, b[j]);
      hi = std::max(hi, b[j]);
    }
    const bool wide = was_wide || static_cast<std::int64_t>(lo) - ia < std::numeric_limits<std::int16_t>::min() ||
                      static_cast<std::int64_t>(hi) - ia > std::numeric_limits<std::int16_t>::max();
    const std::size_t h = static_cast<std::size_t>(have);
    const std::size_t now = was_wide ? 2 * h : h;  // slots the row holds
    const std::size_t need = (wide ? 2 : 1) * (h + static_cast<std::size_t>(n));
    if (c.at == kNone || start_[a] + need > c.end) {
      // The row moves, whole, to a fresh page.
      const std::size_t p = next_page_.fetch_add(1, std::memory_order_relaxed);
      if (p >= pages_ || need > page_) {
        c = Cursor{};
        overflow_flag_.store(true, std::memory_order_relaxed);
        return;
      }
      const std::size_t at = p * page_;
      std::copy_n(slot_.get() + start_[a], now, slot_.get() + at);
      start_[a] = at;
      c.end = at + page_;
    }
    Slot* row = slot_.get() + start_[a];
    if (wide && !was_wide) {
      // Widen the pairs stored so far, from the last, in place.
      for (std::size_t i = h; i-- > 0;) {
        const auto v = static_cast<std::uint32_t>(ia + static_cast<std::int16_t>(row[i]));
        row[2 * i] = static_cast<Slot>(v & 0xffffu);
        row[2 * i + 1] = static_cast<Slot>(v >> 16);
      }
      wide_[a] = 1;
    }
    if (wide) {
      Slot* out = row + 2 * h;
      for (int j = 0; j < n; ++j) {
        out[2 * j] = static_cast<Slot>(b[j] & 0xffffu);
        out[2 * j + 1] = static_cast<Slot>(b[j] >> 16);
      }
    } else {
      // b - a, within 16 bits here, is its low 16 bits.
      Slot* __restrict out = row + h;
      const auto a32 = static_cast<std::uint32_t>(a);
      for (int j = 0; j < n; ++j) out[j] = static_cast<Slot>(b[j] - a32);
    }
    c.at = start_[a] + need;
  }
  /// After the recording pass: valid if every pair found room.
  void finish() {
    std::size_t total = 0, slots = 0, wide = 0;
    int m = 0;
    for (std::size_t a = 0; a < n_used_; ++a) {
      const auto c = static_cast<std::size_t>(count_[a]);
      total += c;
      slots += wide_[a] ? 2 * c : c;
      wide += wide_[a];
      m = std::max(m, count_[a]);
    }
    pairs_ = total;
    slots_ = slots;
    wide_rows_ = wide;
    max_count_ = m;
    overflow_ = overflow_flag_.exchange(false, std::memory_order_relaxed);
    valid_ = !overflow_;
  }
  bool valid() const { return valid_; }
  /// Pairs of the last recording (all of them, also when it overflowed).
  std::size_t pairs() const { return pairs_; }
  /// Slots the pool holds (a pair takes one, two in a wide row).
  std::size_t capacity() const { return pages_ * page_; }
  int max_count() const { return max_count_; }
  int count(std::size_t a) const { return count_[a]; }
  /// Rows of the last recording that hold whole indices.
  std::size_t wide_rows() const { return wide_rows_; }
  /// The neighbours of particle a from its k-th pair on, m of them, into
  /// b (m <= count(a) - k), and up to kDecodeGroup - 1 values past them (b
  /// has room for m rounded up to a whole group): whole groups decode with
  /// no scalar remainder (the pool is padded for the last row's).
  static constexpr int kDecodeGroup = 16;
  void neighbours(std::size_t a, int k, int m, std::uint32_t* b) const {
    m = (m + kDecodeGroup - 1) / kDecodeGroup * kDecodeGroup;
    const Slot* __restrict row = slot_.get() + start_[a];
    std::uint32_t* __restrict out = b;
    if (wide_[a]) {
      row += 2 * static_cast<std::size_t>(k);
      for (int j = 0; j < m; ++j)
        out[j] = static_cast<std::uint32_t>(row[2 * j]) | (static_cast<std::uint32_t>(row[2 * j + 1]) << 16);
    } else {
      row += static_cast<std::size_t>(k);
      const auto ia = static_cast<std::int32_t>(a);
      for (int j = 0; j < m; ++j) out[j] = static_cast<std::uint32_t>(ia + static_cast<std::int16_t>(row[j]));
    }
  }
  /// Particle a's j-th neighbour.
  std::uint32_t neighbour(std::size_t a, int j) const {
    std::uint32_t b[kDecodeGroup];
    neighbours(a, j, 1, b);
    return b[0];
  }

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
    // Free before allocating (the peak would hold both). Zeroed by calloc,
    // which maps fresh zero pages for a pool this size: pages no recording
    // reaches never become resident, and a decode's whole groups past a
    // row's end read zeros, never indeterminate values.
    slot_.reset();
    slot_.reset(static_cast<Slot*>(std::calloc(pages_ * page_ + 2 * kDecodeGroup, sizeof(Slot))));
    if (!slot_) throw std::bad_alloc();
  }

  int first_guess_;
  std::size_t page_ = 0, pages_ = 0;
  using Slot = std::uint16_t;
  std::size_t n_used_ = 0, pairs_ = 0, slots_ = 0, wide_rows_ = 0;
  int max_count_ = 0;
  bool valid_ = false, overflow_ = false;
  std::atomic<bool> overflow_flag_{false};
  std::atomic<std::size_t> next_page_{0};
  std::vector<Cursor> cursor_;
  std::vector<std::size_t> start_;
  std::vector<int> count_;
  std::vector<std::uint8_t> wide_;
  struct Free {
    void operator()(Slot* p) const { std::free(p); }
  };
  std::unique_ptr<Slot[], Free> slot_;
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
/// `kernel` at the same r^2 as the cell-list loop, in the loop over the pairs
/// that takes their terms (Summer::add_evaluating).
template <int D, class Kernel, class Terms, class Store>
void list_pair_loop(const NeighbourList<D>& list, std::size_t n_owned, const FieldView<D>& f, const Kernel& kernel,
                    const Terms& terms, Store&& store, Threading threading) {
  const long n = static_cast<long>(n_owned);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
  for (long ai = 0; ai < n; ++ai) {
    const auto a = static_cast<std::size_t>(ai);
    detail::Summer<D, Terms> sum;
    const int c = list.count(a);
    static_assert(detail::kBlock % NeighbourList<D>::kDecodeGroup == 0, "a block decodes in whole groups");
    alignas(64) std::uint32_t idx[detail::kBlock];
    for (int k = 0; k < c; k += detail::kBlock) {
      const int m = std::min(detail::kBlock, c - k);
      list.neighbours(a, k, m, idx);
      sum.add_evaluating(f, a, idx, kernel, m, terms);
    }
    store(a, sum.total());
  }
}

}  // namespace reefsph
