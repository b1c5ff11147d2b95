/// \file pair_loop_single.hpp
/// The pair loop in single precision (scene key scheme.pair_precision =
/// "single"): the cell-list loop of pair_loop.hpp with each pair's terms in
/// float, eight to a vector where the double loop has four.
///
/// A cell's candidates (its stencil's particles, in the double loop's
/// order) are staged once for all of its particles: positions relative to
/// the cell's lower corner, so that a float holds r_a - r_b to about 1e-7
/// of the kernel's support wherever the cell lies (absolute coordinates in
/// float would hold 11 m of flume to 1e-6 m, 4e-4 of a 2.5 mm particle
/// spacing), and the columns the terms read (Terms::inputs), in float. The
/// pairs are then found, blocked and summed as in the double loop: every
/// particle's pairs in the same (stencil cell, owned before halo, id)
/// order, each pair's share in float, the lanes in double. So the sums do
/// not depend on the thread count or the ranks (the cells' corners come
/// from the grid every process shares), and differ from the double loop's
/// by the float rounding of each share (about 1e-6 of it, 1e-5 where a
/// share takes the difference of two densities; test PairLoopSingle.*).
/// The particles' state, the integration and the wall images stay in
/// double.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>

#include "core/physics/pair_loop.hpp"

namespace reefsph {

namespace detail {

/// Candidates tested together in single precision (one AVX2 vector).
constexpr int kSingleWidth = 8;

/// What a staged candidate carries besides its position, in the order of
/// its record: velocity, density, pressure, mass, renormalised density
/// gradient (2D: seven floats and a zero, one 32-byte vector).
enum StagedField : int { kSV = 0, kSRho = 2, kSP = 3, kSM = 4, kSGrho = 5, kSFields = 8 };

/// The candidates of one cell staged in float: as CellCandidates, with each
/// candidate's columns as a record of kSFields floats beside its position,
/// so that a block's neighbours are loaded a whole record at a time. Left
/// unset on construction (it lives on the stack of every cell's
/// iteration); only [0, n) is read.
template <int D>
struct StagedCandidates {
  static_assert(D == 2, "the single-precision loop is two-dimensional");
  static constexpr int kCapacity = 1024;
  alignas(64) float x[D][kCapacity];
  alignas(64) float rec[kCapacity][kSFields];
  int n;
  int self;                              // the staged index of the cell's first owned particle
  StagedCandidates() : n(0), self(0) {}  // NOLINT(cppcoreguidelines-pro-type-member-init): see above

  /// Stage the candidates of cell r's stencil, reading the columns Inputs
  /// names from f (the others are staged as zeros); false (and nothing
  /// usable) when they do not fit. scalar: the reference form of the
  /// records (one float at a time), which the vector form must equal.
  template <unsigned Inputs>
  bool gather(const CellList<D>& cells, const FieldView<D>& f, std::size_t r, bool scalar = false) {
    const auto stencil = cells.stencil(r);
    if (cells.stencil_particles(stencil) + kSingleWidth > static_cast<std::size_t>(kCapacity)) return false;
    const auto cc = cells.cell_coords(r);
    double corner[D];
    for (int d = 0; d < D; ++d) corner[d] = cells.grid().origin[d] + cc[d] * cells.grid().cell;
    n = 0;
    for (const auto nb : stencil) {
      if (nb < 0) continue;
      const auto c = static_cast<std::size_t>(nb);
      if (c == r) self = n;
      for (const auto& [b0, b1] :
           {std::pair{cells.begin(c), cells.end(c)}, std::pair{cells.halo_begin(c), cells.halo_end(c)}}) {
        const int len = static_cast<int>(b1 - b0);
        // Through a pointer to the range's first particle: indexed as
        // f.x[d][b0 + i], whose 32-bit sum may wrap, the loads were not
        // contiguous to the compiler, which then loaded one at a time.
        for (int d = 0; d < D; ++d) {
          const double* xd = f.x[d] + b0;
          for (int i = 0; i < len; ++i) x[d][n + i] = static_cast<float>(xd[i] - corner[d]);
        }
        int i = 0;
#ifdef REEFSPH_SIMD_CANDIDATES
        if (!scalar) i = records_simd<Inputs>(f, b0, len);
#endif
        for (; i < len; ++i) record<Inputs>(f, b0 + i, rec[n + i]);
        n += len;
      }
    }
    // Whole groups of kSingleWidth, the padding at infinity (never within
    // the support, so never a pair) with records of zeros.
    for (; n % kSingleWidth != 0; ++n) {
      for (int d = 0; d < D; ++d) x[d][n] = std::numeric_limits<float>::infinity();
      std::fill(rec[n], rec[n] + kSFields, 0.0f);
    }
    return true;
  }

 private:
  /// value() in float where Inputs names In, else zero (value not called).
  template <unsigned Inputs, unsigned In, class Value>
  static float staged(Value&& value) {
    if constexpr ((Inputs & In) != 0)
      return static_cast<float>(value());
    else
      return 0.0f;
  }
  /// Column c of particle i in float, or zero when Inputs does not name it.
  template <unsigned Inputs, unsigned In>
  static float field(const double* c, std::uint32_t i) {
    return staged<Inputs, In>([&] { return c[i]; });
  }
  /// Particle i's density gradient d in float, from whichever column holds it.
  template <unsigned Inputs>
  static float gradient(const FieldView<D>& f, int d, std::uint32_t i) {
    if constexpr ((Inputs & kInGrho) != 0)
      return f.grho_f[d] ? f.grho_f[d][i] : static_cast<float>(f.grho[d][i]);
    else
      return 0.0f;
  }
  /// Particle i's record, one float at a time (the reference).
  template <unsigned Inputs>
  static void record(const FieldView<D>& f, std::uint32_t i, float* e) {
    e[kSV] = field<Inputs, kInV>(f.v[0], i);
    e[kSV + 1] = field<Inputs, kInV>(f.v[1], i);
    e[kSRho] = field<Inputs, kInRho>(f.rho, i);
    // The pressure and the mass from their columns, or eq. (10) of the
    // density and the uniform mass (FieldView::pressure(), mass()).
    e[kSP] = staged<Inputs, kInP>([&] { return f.pressure(static_cast<int>(i)); });
    e[kSM] = staged<Inputs, kInM>([&] { return f.mass(static_cast<int>(i)); });
    e[kSGrho] = gradient<Inputs>(f, 0, i);
    e[kSGrho + 1] = gradient<Inputs>(f, 1, i);
    e[7] = 0.0f;
  }
#ifdef REEFSPH_SIMD_CANDIDATES
  /// Four columns of four particles converted to float (zeros for a column
  /// Inputs does not name).
  template <unsigned Inputs, unsigned In>
  static __m128 four(const double* c, std::uint32_t i) {
    if constexpr ((Inputs & In) != 0)
      return _mm256_cvtpd_ps(_mm256_loadu_pd(c + i));
    else
      return _mm_setzero_ps();
  }
  /// The pressure of four particles in float: the column's, or eq. (10) of
  /// their densities, four at a time as eq10_pressure() works out one.
  template <unsigned Inputs>
  static __m128 four_pressures(const FieldView<D>& f, std::uint32_t i) {
    if constexpr ((Inputs & kInP) != 0) {
      if (f.p) return _mm256_cvtpd_ps(_mm256_loadu_pd(f.p + i));
      const __m256d rho = _mm256_loadu_pd(f.rho + i);
      return _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_set1_pd(f.c2), _mm256_sub_pd(rho, _mm256_set1_pd(f.rho0))));
    } else {
      return _mm_setzero_ps();
    }
  }
  /// The mass of four particles in float: the column's (a float one as it
  /// is), or the uniform mass.
  template <unsigned Inputs>
  static __m128 four_masses(const FieldView<D>& f, std::uint32_t i) {
    if constexpr ((Inputs & kInM) != 0)
      return f.m     ? _mm256_cvtpd_ps(_mm256_loadu_pd(f.m + i))
             : f.m_f ? _mm_loadu_ps(f.m_f + i)
                     : _mm_set1_ps(static_cast<float>(f.m0));
    else
      return _mm_setzero_ps();
  }
  /// The density gradient d of four particles in float.
  template <unsigned Inputs>
  static __m128 four_gradients(const FieldView<D>& f, int d, std::uint32_t i) {
    if constexpr ((Inputs & kInGrho) != 0)
      return f.grho_f[d] ? _mm_loadu_ps(f.grho_f[d] + i) : _mm256_cvtpd_ps(_mm256_loadu_pd(f.grho[d] + i));
    else
      return _mm_setzero_ps();
  }
  /// The records of particles [b0, b0 + len) four at a time: each column's
  /// four values converted together (the same rounding as one at a time)
  /// and transposed into four records; returns how many it wrote.
  template <unsigned Inputs>
  int records_simd(const FieldView<D>& f, std::uint32_t b0, int len) {
    int i = 0;
    for (; i + 4 <= len; i += 4) {
      const std::uint32_t b = b0 + static_cast<std::uint32_t>(i);
      __m128 lo0 = four<Inputs, kInV>(f.v[0], b), lo1 = four<Inputs, kInV>(f.v[1], b);
      __m128 lo2 = four<Inputs, kInRho>(f.rho, b), lo3 = four_pressures<Inputs>(f, b);
      __m128 hi0 = four_masses<Inputs>(f, b), hi1 = four_gradients<Inputs>(f, 0, b);
      __m128 hi2 = four_gradients<Inputs>(f, 1, b), hi3 = _mm_setzero_ps();
      _MM_TRANSPOSE4_PS(lo0, lo1, lo2, lo3);
      _MM_TRANSPOSE4_PS(hi0, hi1, hi2, hi3);
      _mm256_store_ps(rec[n + i], _mm256_set_m128(hi0, lo0));
      _mm256_store_ps(rec[n + i + 1], _mm256_set_m128(hi1, lo1));
      _mm256_store_ps(rec[n + i + 2], _mm256_set_m128(hi2, lo2));
      _mm256_store_ps(rec[n + i + 3], _mm256_set_m128(hi3, lo3));
    }
    return i;
  }
#endif
};

/// The pairs of one staged particle within the support, a block at a time:
/// the neighbours' staged indices, positions and r^2 as the candidate test
/// found them, then their records turned into columns (one row per
/// field), with particle a itself at index kA of every row.
struct SingleBlock {
  static constexpr int kRow = kBlock + 2 * kSingleWidth;
  static constexpr int kA = kBlock + kSingleWidth;  // particle a's slot
  alignas(64) std::uint32_t k[kRow];
  alignas(64) float x[2][kRow];
  alignas(64) float r2[kRow];
  alignas(64) float F[kRow];
  alignas(64) float W[kRow];
  alignas(64) float col[kSFields][kRow];
  int n;
  SingleBlock() : n(0) {}  // NOLINT(cppcoreguidelines-pro-type-member-init): only what is written is read
  /// The columns as the terms read them: pair j's neighbour at index j,
  /// particle a at index kA.
  FieldView<2, float> view() const {
    FieldView<2, float> f{};
    for (int d = 0; d < 2; ++d) {
      f.x[d] = x[d];
      f.v[d] = col[kSV + d];
      f.grho[d] = col[kSGrho + d];
    }
    f.rho = col[kSRho];
    f.p = col[kSP];
    f.m = col[kSM];
    return f;  // L stays null: the gradient correction has no single-precision pass
  }
};

/// Gathers the pairs of staged particle a from its cell's staged candidates,
/// evaluates the kernel in float for each full block, turns the block's
/// records into columns and feeds the summer.
template <int D, class Kernel, class Terms>
struct SingleGatherer {
  const StagedCandidates<D>& c;
  const Kernel& kernel;
  const Terms& terms;
  float s2;
  int a;  // staged index
  // The reference forms only (candidates_scalar, columns_scalar), which the
  // vector forms are tested against: the same blocks, bit for bit.
  bool scalar;
  SingleBlock blk;
  Summer<D, Terms, float> sum;

  SingleGatherer(const StagedCandidates<D>& c_, const Kernel& k, const Terms& t, float s2_, int a_,
                 bool scalar_ = false)
      : c(c_), kernel(k), terms(t), s2(s2_), a(a_), scalar(scalar_) {}

  void candidates() {
#ifdef REEFSPH_SIMD_CANDIDATES
    if (!scalar) {
      candidates_simd();
      return;
    }
#endif
    candidates_scalar();
  }
  /// The reference: one candidate at a time, branch-free.
  void candidates_scalar() {
    for (int k = 0; k < c.n; ++k) {
      float r2 = 0.0f;
      for (int d = 0; d < D; ++d) {
        const float dx = c.x[d][a] - c.x[d][k];
        r2 += dx * dx;
      }
      blk.k[blk.n] = static_cast<std::uint32_t>(k);
      for (int d = 0; d < D; ++d) blk.x[d][blk.n] = c.x[d][k];
      blk.r2[blk.n] = r2;
      blk.n += r2 < s2 ? 1 : 0;
      if (blk.n == kBlock) flush();
    }
  }
  /// Turn the records of pairs [0, m) (whole groups) into the block's
  /// columns, one field a row: the reference, a float at a time.
  void columns_scalar(int m) {
    for (int j = 0; j < m; ++j)
      for (int e = 0; e < kSFields; ++e) blk.col[e][j] = c.rec[blk.k[j]][e];
  }
#ifdef REEFSPH_SIMD_CANDIDATES
  /// Eight candidates at a time (AVX2): r^2 as the scalar form computes it,
  /// the ones within the support packed to the block's end by a permutation
  /// looked up from the mask (the same for the r^2, the positions and the
  /// indices, all 32 bits wide). A block is flushed at exactly kBlock pairs,
  /// the pairs past it carried into the next: the scalar form's blocks.
  void candidates_simd() {
    const __m256 xa = _mm256_set1_ps(c.x[0][a]), ya = _mm256_set1_ps(c.x[1][a]), lim = _mm256_set1_ps(s2);
    const __m256i step = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    int n = blk.n;
    for (int k = 0; k < c.n; k += kSingleWidth) {
      const __m256 xb = _mm256_load_ps(c.x[0] + k), yb = _mm256_load_ps(c.x[1] + k);
      const __m256 dx = _mm256_sub_ps(xa, xb);
      const __m256 dy = _mm256_sub_ps(ya, yb);
      const __m256 r2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
      const int m = _mm256_movemask_ps(_mm256_cmp_ps(r2, lim, _CMP_LT_OQ));
      const __m256i lanes =
          _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack[static_cast<std::size_t>(m)].data()));
      _mm256_storeu_ps(blk.r2 + n, _mm256_permutevar8x32_ps(r2, lanes));
      _mm256_storeu_ps(blk.x[0] + n, _mm256_permutevar8x32_ps(xb, lanes));
      _mm256_storeu_ps(blk.x[1] + n, _mm256_permutevar8x32_ps(yb, lanes));
      const __m256i ids = _mm256_add_epi32(_mm256_set1_epi32(k), step);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(blk.k + n), _mm256_permutevar8x32_epi32(ids, lanes));
      n += std::popcount(static_cast<unsigned>(m));
      if (n >= kBlock) {
        blk.n = kBlock;
        flush();
        for (int j = kBlock; j < n; ++j) {
          blk.k[j - kBlock] = blk.k[j];
          blk.x[0][j - kBlock] = blk.x[0][j];
          blk.x[1][j - kBlock] = blk.x[1][j];
          blk.r2[j - kBlock] = blk.r2[j];
        }
        n -= kBlock;
      }
    }
    blk.n = n;
  }
  /// The same as columns_scalar(m), eight records at a time: loaded whole
  /// and transposed (the same floats in the same places).
  void columns_simd(int m) {
    static_assert(kSFields == 8, "a record is one vector of eight floats");
    for (int q = 0; q < m; q += 8) {
      __m256 r[8];
      for (int l = 0; l < 8; ++l) r[l] = _mm256_load_ps(c.rec[blk.k[q + l]]);
      const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
      const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
      const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
      const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
      const __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
      const __m256 u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
      const __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
      const __m256 u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
      const __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
      const __m256 u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
      const __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
      const __m256 u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
      _mm256_store_ps(blk.col[0] + q, _mm256_permute2f128_ps(u0, u4, 0x20));
      _mm256_store_ps(blk.col[1] + q, _mm256_permute2f128_ps(u1, u5, 0x20));
      _mm256_store_ps(blk.col[2] + q, _mm256_permute2f128_ps(u2, u6, 0x20));
      _mm256_store_ps(blk.col[3] + q, _mm256_permute2f128_ps(u3, u7, 0x20));
      _mm256_store_ps(blk.col[4] + q, _mm256_permute2f128_ps(u0, u4, 0x31));
      _mm256_store_ps(blk.col[5] + q, _mm256_permute2f128_ps(u1, u5, 0x31));
      _mm256_store_ps(blk.col[6] + q, _mm256_permute2f128_ps(u2, u6, 0x31));
      _mm256_store_ps(blk.col[7] + q, _mm256_permute2f128_ps(u3, u7, 0x31));
    }
  }
  /// For each 8-bit mask, the permutation that packs its lanes to the front.
  static constexpr std::array<std::array<int, 8>, 256> make_pack() {
    std::array<std::array<int, 8>, 256> t{};
    for (int m = 0; m < 256; ++m) {
      int k = 0;
      for (int l = 0; l < 8; ++l)
        if ((m >> l) & 1) t[m][k++] = l;
    }
    return t;
  }
  alignas(32) static constexpr std::array<std::array<int, 8>, 256> kPack = make_pack();
#endif
  void flush() {
    const int n = blk.n;
    // Whole groups: the pairs past n are the particle with itself (dx = 0)
    // at F = W = 0, whose shares are zero.
    const int m = (n + kSingleWidth - 1) / kSingleWidth * kSingleWidth;
    for (int j = n; j < m; ++j) {
      blk.k[j] = static_cast<std::uint32_t>(a);
      for (int d = 0; d < D; ++d) blk.x[d][j] = c.x[d][a];
      blk.r2[j] = 0.0f;
    }
    for (int j = 0; j < m; ++j) {
      const float r = std::sqrt(blk.r2[j]);
      blk.F[j] = j < n ? kernel.F(r) : 0.0f;
      if constexpr (Terms::needs_W) blk.W[j] = j < n ? kernel.W(r) : 0.0f;
    }
#ifdef REEFSPH_SIMD_CANDIDATES
    if (!scalar)
      columns_simd(m);
    else
#endif
      columns_scalar(m);
    for (int d = 0; d < D; ++d) blk.x[d][SingleBlock::kA] = c.x[d][a];
    for (int e = 0; e < kSFields; ++e) blk.col[e][SingleBlock::kA] = c.rec[a][e];
    sum.add_block(blk.view(), SingleBlock::kA, blk.F, blk.W, n, terms);
    blk.n = 0;
  }
};

}  // namespace detail

/// pair_loop() with each pair's terms in single precision: for every owned
/// particle a (in cell order), `terms` over its neighbours within the
/// support in the double loop's order, then store(a, acc) with the sums in
/// double. A cell whose stencil holds more than the staging's capacity
/// (about 110 particles a cell) runs the double loop for its particles
/// (reading the density gradients from their float columns when they are).
template <int D, class Kernel, class Terms, class Store>
void pair_loop_single(const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel, const Terms& terms,
                      Store&& store, Threading threading) {
  const double s2 = kernel.support() * kernel.support();
  const auto s2f = static_cast<float>(s2);
  constexpr unsigned inputs = Terms::inputs;
  static_assert((inputs & kInL) == 0, "a record has no corrected-gradient matrix: the correction runs in double");
  auto one_cell = [&](std::size_t r) {
    const auto b0 = cells.begin(r);
    const auto e0 = cells.end(r);
    if (b0 == e0) return;
    detail::StagedCandidates<D> staged;
    if (!staged.template gather<inputs>(cells, f, r)) {
      auto crowded = [&](const auto& t) {
        detail::NoObserver none;
        const auto stencil = cells.stencil(r);
        for (auto a = b0; a < e0; ++a) {
          detail::Gatherer<D, Kernel, std::decay_t<decltype(t)>, detail::NoObserver> g(f, kernel, t, none, s2, a);
          g.stencil_ranges(cells, stencil);
          g.flush();
          store(static_cast<std::size_t>(a), g.sum.total());
        }
      };
      if constexpr ((inputs & kInGrho) != 0)
        if (f.grho_f[0]) return crowded(WithFloatGradients<Terms>::of(terms));
      crowded(terms);
      return;
    }
    for (auto a = b0; a < e0; ++a) {
      detail::SingleGatherer<D, Kernel, Terms> g(staged, kernel, terms, s2f, staged.self + static_cast<int>(a - b0));
      g.candidates();
      g.flush();
      store(static_cast<std::size_t>(a), g.sum.total());
    }
  };
  detail::for_each_cell(cells, threading, one_cell);
}

}  // namespace reefsph
