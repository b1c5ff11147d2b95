/// \file pair_summer.hpp
/// How the loops over pairs (pair_loop.hpp, pair_loop_single.hpp, the
/// neighbour-list replay) sum a particle's pairs: a block at a time, each
/// pair's terms evaluated into the block's outputs, then added into four
/// lanes in a fixed order, so that every loop driver gives the same sums
/// for the same pairs in the same order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/physics/pair_terms.hpp"

namespace reefsph::detail {

/// Pairs are summed in blocks: the terms of up to kBlock pairs are first
/// evaluated into scratch arrays (a loop with no reduction, which the
/// compiler vectorises over the pairs), then added into kLanes partial sums
/// in a fixed order. Every loop driver feeds its pairs through Summer, so the
/// cell-list loop and a neighbour-list replay give bitwise the same sums.
constexpr int kBlock = 64;
constexpr int kLanes = 4;

/// Which Accumulator fields a term list writes (Terms::outputs).
template <class Terms>
constexpr bool writes(unsigned what) {
  return (Terms::outputs & what) != 0;
}

/// R: the precision of the pairs' terms (double, or float in the
/// single-precision loop, pair_loop_single.hpp); the lanes sum in double.
template <int D, class Terms, class R = double>
class Summer {
 public:
  /// Add the pairs (a, b[j]) for j < n (n <= kBlock), with F (and W when the
  /// terms need it) already evaluated.
  void add(const FieldView<D, R>& f, std::size_t a, const std::uint32_t* b, const R* F, const R* W, int n,
           const Terms& terms) {
    static_assert(kGroup == 1, "float blocks run to whole groups: add_block(), whose caller pads them");
    add_pairs(f, a, b, n, terms, given(F, W));
  }
  /// The pairs (a, j) for j < n of a view whose columns hold the block's
  /// neighbours in pair order and particle a at index a (the
  /// single-precision loop's block, pair_loop_single.hpp): the terms read
  /// their neighbours with contiguous loads. F and W, and the view's
  /// columns, run to whole groups of kGroup, the pairs past n being the
  /// particle with itself at F = W = 0.
  void add_block(const FieldView<D, R>& f, std::size_t a, const R* F, const R* W, int n, const Terms& terms) {
    add_pairs<true>(f, a, nullptr, n, terms, given(F, W));
  }
  /// The same with F (and W) evaluated from `kernel` at each pair's r, in the
  /// loop over the pairs (a replay, which has no r^2 of its own): the values
  /// the cell-list loop evaluates at the same r^2, so the same sums.
  template <class Kernel>
  void add_evaluating(const FieldView<D, R>& f, std::size_t a, const std::uint32_t* b, const Kernel& kernel, int n,
                      const Terms& terms) {
    static_assert(kGroup == 1, "float blocks run to whole groups: add_block(), whose caller pads them");
    add_pairs(f, a, b, n, terms, [&](int, PairGeom<D, R>& g) {
      const R r = std::sqrt(g.r2);
      g.F = kernel.F(r);
      g.W = Terms::needs_W ? kernel.W(r) : R(0);
    });
  }
  /// The sums: lanes combined as (0 + 1) + (2 + 3).
  Accumulator<D> total() const {
    Accumulator<D> acc;
    auto sum = [&](int c) { return (lane_[c][0] + lane_[c][1]) + (lane_[c][2] + lane_[c][3]); };
    int c = 0;
    if constexpr (writes<Terms>(kOutAcc))
      for (int d = 0; d < D; ++d) acc.a[d] = sum(c++);
    if constexpr (writes<Terms>(kOutDrho)) acc.drho = sum(c++);
    if constexpr (writes<Terms>(kOutShepard)) {
      acc.num = sum(c++);
      acc.den = sum(c++);
    }
    if constexpr (writes<Terms>(kOutGeometry)) {
      for (int k = 0; k < kSym<D>; ++k) acc.M[k] = sum(c++);
      for (int d = 0; d < D; ++d) acc.gc[d] = sum(c++);
      for (int d = 0; d < D; ++d) acc.gr[d] = sum(c++);
    }
    if constexpr (writes<Terms>(kOutTensile))
      for (int d = 0; d < D; ++d) acc.gt[d] = sum(c++);
    return acc;
  }

 private:
  /// Kernel values already evaluated: pair j's F[j] (and W[j]).
  static auto given(const R* F, const R* W) {
    return [F, W](int j, PairGeom<D, R>& g) {
      g.F = F[j];
      g.W = Terms::needs_W ? W[j] : R(0);
    };
  }
  /// The pairs' terms into a block of outputs, then into the lanes;
  /// kernel(j, g) fills g.F and g.W of pair j from g.r2. Contiguous: pair
  /// j's neighbour is index j of the view (add_block), b is not read.
  template <bool Contiguous = false, class KernelValues>
  [[gnu::always_inline]] inline void add_pairs(const FieldView<D, R>& f, std::size_t a, const std::uint32_t* b, int n,
                                               const Terms& terms, KernelValues&& kernel) {
    alignas(64) R out[kOutputs][kBlock + std::max(kLanes, kGroup)];
    const int ia = static_cast<int>(a);
    // Float blocks run to whole groups of kGroup pairs, one vector each, so
    // the vector loop leaves no scalar remainder: the caller's b, F and W
    // hold the pairs past n as the particle with itself and F = W = 0, whose
    // shares are zeros (every term is a product with F or W of finite
    // factors: r_ab = 0, the particle's own finite columns), so the sums
    // take them as they are. Their sign does not matter: the partial sums
    // start at +0, and x + (-0) is x.
    const int groups = (n + kGroup - 1) / kGroup;
    const int m = kGroup == 1 ? n : groups * kGroup;
    for (int j = 0; j < m; ++j) {
      const int ib = Contiguous ? j : static_cast<int>(b[j]);
      PairGeom<D, R> g;
      g.r2 = 0;
      for (int d = 0; d < D; ++d) {
        g.dx[d] = f.x[d][ia] - f.x[d][ib];
        g.r2 += g.dx[d] * g.dx[d];
      }
      kernel(j, g);
      Accumulator<D, R> t;
      terms(f, ia, ib, g, t);
      int c = 0;
      if constexpr (writes<Terms>(kOutAcc))
        for (int d = 0; d < D; ++d) out[c++][j] = t.a[d];
      if constexpr (writes<Terms>(kOutDrho)) out[c++][j] = t.drho;
      if constexpr (writes<Terms>(kOutShepard)) {
        out[c++][j] = t.num;
        out[c++][j] = t.den;
      }
      if constexpr (writes<Terms>(kOutGeometry)) {
        for (int k = 0; k < kSym<D>; ++k) out[c++][j] = t.M[k];
        for (int d = 0; d < D; ++d) out[c++][j] = t.gc[d];
        for (int d = 0; d < D; ++d) out[c++][j] = t.gr[d];
      }
      if constexpr (writes<Terms>(kOutTensile))
        for (int d = 0; d < D; ++d) out[c++][j] = t.gt[d];
    }
    if constexpr (kGroup == 1) {
      // Pad to whole lanes with zeros, then add lane by lane.
      const int padded = (n + kLanes - 1) / kLanes * kLanes;
      for (int c = 0; c < kOutputs; ++c)
        for (int j = n; j < padded; ++j) out[c][j] = 0;
      for (int c = 0; c < kOutputs; ++c)
        for (int j = 0; j < padded; j += kLanes)
          for (int l = 0; l < kLanes; ++l) lane_[c][l] += static_cast<double>(out[c][j + l]);
    } else {
      // Each output summed over the block in kGroup float partials, which
      // then go into the double lanes.
      for (int c = 0; c < kOutputs; ++c) {
        R part[kGroup] = {};
        for (int q = 0; q < groups; ++q)
          for (int l = 0; l < kGroup; ++l) part[l] += out[c][q * kGroup + l];
        for (int l = 0; l < kLanes; ++l)
          lane_[c][l] += static_cast<double>(part[l]) + static_cast<double>(part[l + kLanes]);
      }
    }
  }
  /// Pairs evaluated together: four lanes of doubles a pair at a time (the
  /// compiler vectorises the loop over a block), groups of eight floats.
  static constexpr int kGroup = std::is_same_v<R, float> ? 2 * kLanes : 1;
  static_assert(kGroup == 1 || kGroup == 2 * kLanes, "float groups fill two lanes each");
  static constexpr int kOutputs =
      (writes<Terms>(kOutAcc) ? D : 0) + (writes<Terms>(kOutDrho) ? 1 : 0) + (writes<Terms>(kOutShepard) ? 2 : 0) +
      (writes<Terms>(kOutGeometry) ? kSym<D> + 2 * D : 0) + (writes<Terms>(kOutTensile) ? D : 0);
  static_assert(kOutputs > 0, "a term list must write something");
  static_assert(kLanes == 4, "total() combines four lanes");
  double lane_[kOutputs][kLanes] = {};
};

}  // namespace reefsph::detail
