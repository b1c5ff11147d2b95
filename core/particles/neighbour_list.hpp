/// \file neighbour_list.hpp
/// Per-step neighbour lists: the pairs within the kernel support found by one
/// cell-list pass, replayed by later passes that see the same positions (the
/// continuity pass of symplectic Euler). A replay visits the pairs in exactly
/// the order of the cell-list loop and evaluates the kernel at the same r, so
/// its sums are bitwise equal to that loop's.
///
/// What is stored is a bit per candidate: every particle of a cell tests the
/// same candidates in the same order (its stencil's cells, owned before halo,
/// by index), so a row of bits, one per candidate, says which of them lie
/// within the support. A cell's candidates number 9 (2h/dp)^2 against the
/// pairs' pi (2h/dp)^2 and take a bit each against an index's 32: 3 words, 24
/// bytes, per particle at h = 2 dp where the pairs' indices took about 200.
/// The rows sit in cell order at places fixed by the cell ranges alone
/// (prepare()), so they do not depend on the threads, and a recording cannot
/// run out of room.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "core/particles/threading.hpp"
#include "core/physics/pair_loop.hpp"

namespace reefsph {

template <int D>
class NeighbourList {
 public:
  /// Lay out the rows for the cell ranges of `cells` (sorted for this step),
  /// before a recording pass: cell r's owned particles get ceil(L_r / 64)
  /// words each, L_r the particles of its stencil's cells. Allocates only
  /// when the rows outgrow what is held (10% more then, so that a growing
  /// cloud does not reallocate every step).
  void prepare(const CellList<D>& cells, Threading threading) {
    const std::size_t nc = cells.cells();
    if (words_.size() < nc) words_.resize(nc);
    if (start_.size() < nc + 1) start_.resize(nc + 1);
    const long lnc = static_cast<long>(nc);
#pragma omp parallel for schedule(static, 256) if (threading == Threading::openmp)
    for (long lr = 0; lr < lnc; ++lr) {
      const auto r = static_cast<std::size_t>(lr);
      std::size_t candidates = 0;
      if (cells.end(r) > cells.begin(r))
        for (const auto nb : cells.stencil(r)) {
          if (nb < 0) continue;
          const auto c = static_cast<std::size_t>(nb);
          candidates += (cells.end(c) - cells.begin(c)) + (cells.halo_end(c) - cells.halo_begin(c));
        }
      words_[r] = static_cast<std::uint32_t>((candidates + 63) / 64);
    }
    std::size_t at = 0;
    for (std::size_t r = 0; r < nc; ++r) {
      start_[r] = at;
      at += static_cast<std::size_t>(cells.end(r) - cells.begin(r)) * words_[r];
    }
    start_[nc] = at;
    if (at > capacity_) {
      // Free before allocating (the peak would hold both); left
      // uninitialised: the recorder zeroes each row it fills.
      capacity_ = at + at / 10;
      bits_.reset();
      bits_.reset(new std::uint64_t[capacity_]);
    }
    cells_ = nc;
    valid_ = false;
  }
  /// The row of the k-th owned particle of cell r.
  std::uint64_t* row(std::size_t r, std::size_t k) { return bits_.get() + start_[r] + k * words_[r]; }
  const std::uint64_t* row(std::size_t r, std::size_t k) const { return bits_.get() + start_[r] + k * words_[r]; }
  /// Words per particle of cell r.
  std::uint32_t words(std::size_t r) const { return words_[r]; }
  /// After the recording pass: the rows hold this step's pairs.
  void finish() { valid_ = true; }
  bool valid() const { return valid_; }
  /// Pairs of the last recording (the bits set).
  std::size_t pairs() const {
    std::size_t n = 0;
    for (std::size_t w = 0; w < start_[cells_]; ++w) n += static_cast<std::size_t>(std::popcount(bits_[w]));
    return n;
  }
  /// Words the pool holds (8 bytes each).
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_ = 0, cells_ = 0;
  bool valid_ = false;
  std::vector<std::uint32_t> words_;  // per cell
  std::vector<std::size_t> start_;    // per cell, and the end
  std::unique_ptr<std::uint64_t[]> bits_;
};

namespace detail {
/// Observer of a pair loop that marks each particle's pairs in a neighbour
/// list's rows.
template <int D>
struct Recorder {
  static constexpr bool kRecords = true;
  NeighbourList<D>& list;
  const CellList<D>& cells;
  std::uint64_t* begin(std::size_t r, std::size_t a) const {
    std::uint64_t* row = list.row(r, a - cells.begin(r));
    std::fill_n(row, list.words(r), std::uint64_t{0});
    return row;
  }
  void block(std::size_t, const PairBlock&) const {}
};
}  // namespace detail

/// pair_loop that also records every pair within the support into `list`.
template <int D, class Kernel, class Terms, class Store>
void pair_loop_recording(const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel, const Terms& terms,
                         Store&& store, Threading threading, NeighbourList<D>& list) {
  list.prepare(cells, threading);
  detail::Recorder<D> rec{list, cells};
  pair_loop<D>(cells, f, kernel, terms, store, threading, rec);
  list.finish();
}

/// Replay a valid list in the recording loop's order and blocks, so the sums
/// are bitwise that loop's: r, F and (for terms that need it) W evaluated from
/// `kernel` at the same r^2 as the cell-list loop. `cells` are the ones the
/// list was recorded with.
template <int D, class Kernel, class Terms, class Store>
void list_pair_loop(const NeighbourList<D>& list, const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel,
                    const Terms& terms, Store&& store, Threading threading) {
  const long nc = static_cast<long>(cells.cells());
#pragma omp parallel for schedule(dynamic, 64) if (threading == Threading::openmp)
  for (long lr = 0; lr < nc; ++lr) {
    const auto r = static_cast<std::size_t>(lr);
    const std::uint32_t b0 = cells.begin(r), e0 = cells.end(r);
    if (b0 == e0) continue;
    // The cell's candidate ranges in the recording's order (empty ones
    // take no bits and are left out).
    std::uint32_t first[2 * CellList<D>::kStencil], len[2 * CellList<D>::kStencil];
    int ranges = 0;
    auto range = [&](std::uint32_t b, std::uint32_t e) {
      if (e == b) return;
      first[ranges] = b;
      len[ranges++] = e - b;
    };
    for (const auto nb : cells.stencil(r)) {
      if (nb < 0) continue;
      const auto c = static_cast<std::size_t>(nb);
      range(cells.begin(c), cells.end(c));
      range(cells.halo_begin(c), cells.halo_end(c));
    }
    for (std::uint32_t a = b0; a < e0; ++a) {
      const std::uint64_t* row = list.row(r, a - b0);
      detail::Summer<D, Terms> sum;
      alignas(64) std::uint32_t idx[detail::kBlock];
      alignas(64) double F[detail::kBlock];
      alignas(64) double W[detail::kBlock];
      int n = 0;
      auto flush = [&] {
        for (int j = 0; j < n; ++j) {
          const std::size_t b = idx[j];
          double r2 = 0.0;
          for (int d = 0; d < D; ++d) {
            const double dx = f.x[d][a] - f.x[d][b];
            r2 += dx * dx;
          }
          const double rr = std::sqrt(r2);
          F[j] = kernel.F(rr);
          if constexpr (Terms::needs_W) W[j] = kernel.W(rr);
        }
        sum.add(f, a, idx, F, W, n, terms);
        n = 0;
      };
      std::size_t pos = 0;  // the first bit of the range
      for (int k = 0; k < ranges; ++k) {
        const std::size_t end = pos + len[k];
        for (std::size_t p = pos; p < end;) {
          const unsigned sh = static_cast<unsigned>(p & 63);
          const std::size_t take = std::min<std::size_t>(64 - sh, end - p);
          std::uint64_t word = row[p >> 6] >> sh;
          if (take < 64) word &= (std::uint64_t{1} << take) - 1;
          const std::uint32_t base = first[k] + static_cast<std::uint32_t>(p - pos);
          for (; word != 0; word &= word - 1) {
            idx[n++] = base + static_cast<std::uint32_t>(std::countr_zero(word));
            if (n == detail::kBlock) flush();
          }
          p += take;
        }
        pos = end;
      }
      flush();
      store(static_cast<std::size_t>(a), sum.total());
    }
  }
}

}  // namespace reefsph
