/// \file pair_loop.hpp
/// The loops over particle pairs, written once and parameterised by the
/// kernel, the terms (pair_terms.hpp) and what to store per particle.
///
/// - pair_loop: the production loop over Morton-ordered cell lists, threaded
///   with OpenMP when asked, each thread on a contiguous share of the cells.
///   Each owned particle gathers its own sums (no scattered writes), so
///   results do not depend on the thread count:
///   every particle sums its neighbours in the same (cell, id) order. A
///   cell's candidates are gathered once for all its particles
///   (CellCandidates), which then test them as one run.
/// - reference_pair_loop: the plain scalar loop over all pairs, kept forever
///   as the reference the fast loop is tested against.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>

#include "core/particles/cell_list.hpp"
#include "core/physics/pair_summer.hpp"
#include "core/physics/pair_terms.hpp"

#if defined(__AVX2__)
#include <immintrin.h>
#define REEFSPH_SIMD_CANDIDATES 1
#endif

namespace reefsph {

namespace detail {

/// The pairs of one particle within the support, gathered a block at a time.
/// Only [0, n) is ever read: the constructor leaves the arrays unset (a
/// zeroed block cost 6% of a force pass, written for every particle). b and
/// r2 have room for the up to kCandidateWidth - 1 pairs that a group of
/// candidates tested together carries past a full block.
constexpr int kCandidateWidth = 4;
struct PairBlock {
  alignas(64) std::uint32_t b[kBlock + kCandidateWidth];
  alignas(64) double r2[kBlock + kCandidateWidth];
  alignas(64) double F[kBlock];
  alignas(64) double W[kBlock];
  int n;
  PairBlock() : n(0) {}  // NOLINT(cppcoreguidelines-pro-type-member-init): see above
};

/// The candidates of one cell's particles, gathered once for all of them:
/// the particles of its stencil cells in the pair loop's order (stencil
/// cell, owned before halo, index), their positions copied side by side and
/// padded to whole groups of kCandidateWidth with candidates at infinity
/// (never within the support). Every particle of the cell then tests one
/// run of candidates instead of two ranges per stencil cell: the same
/// candidates in the same order, so the same blocks. Left unset on
/// construction (it lives on the stack of every cell's iteration).
template <int D>
struct CellCandidates {
  static constexpr int kCapacity = 1024;
  alignas(64) double x[D][kCapacity];
  alignas(64) std::uint32_t b[kCapacity];
  int n;
  CellCandidates() : n(0) {}  // NOLINT(cppcoreguidelines-pro-type-member-init): see above
  /// The candidates of the stencil cells around a cell; false (and nothing
  /// usable) when they do not fit.
  bool gather(const CellList<D>& cells, const FieldView<D>& f, std::span<const std::int32_t> stencil) {
    if (cells.stencil_particles(stencil) + kCandidateWidth > static_cast<std::size_t>(kCapacity)) return false;
    n = 0;
    auto copy = [&](std::uint32_t b0, std::uint32_t b1) {
      for (std::uint32_t i = b0; i < b1; ++i, ++n) {
        for (int d = 0; d < D; ++d) x[d][n] = f.x[d][i];
        b[n] = i;
      }
    };
    for (const auto nb : stencil) {
      if (nb < 0) continue;
      const auto c = static_cast<std::size_t>(nb);
      copy(cells.begin(c), cells.end(c));
      copy(cells.halo_begin(c), cells.halo_end(c));
    }
    for (; n % kCandidateWidth != 0; ++n) {
      for (int d = 0; d < D; ++d) x[d][n] = std::numeric_limits<double>::infinity();
      b[n] = 0;
    }
    return true;
  }
};

/// What a loop tells an observer (the neighbour-list recorder): a particle's
/// pairs start, then arrive a block at a time in summation order.
struct NoObserver {
  void begin(std::size_t) const {}
  void block(std::size_t, const PairBlock&) const {}
};

/// Gathers the pairs of particle a from candidate ranges, evaluates the
/// kernel for each full block and feeds it to the summer and the observer.
template <int D, class Kernel, class Terms, class Observer>
struct Gatherer {
  const FieldView<D>& f;
  const Kernel& kernel;
  const Terms& terms;
  Observer& observer;
  double s2;
  std::size_t a;
  PairBlock blk;
  Summer<D, Terms> sum;

  Gatherer(const FieldView<D>& f_, const Kernel& k, const Terms& t, Observer& o, double s2_, std::size_t a_)
      : f(f_), kernel(k), terms(t), observer(o), s2(s2_), a(a_) {}

  /// Candidates b in [b0, b1): keep those within the support, in order.
  /// The vector form where the build has it, which forms the same blocks.
  void candidates(std::uint32_t b0, std::uint32_t b1) {
#ifdef REEFSPH_SIMD_CANDIDATES
    if constexpr (D == 2) {
      candidates_simd(b0, b1);
      return;
    }
#endif
    candidates_scalar(b0, b1);
  }
  /// The candidates of a stencil's cells, range by range (owned, then halo):
  /// the form of a cell whose candidates do not fit a CellCandidates.
  void stencil_ranges(const CellList<D>& cells, std::span<const std::int32_t> stencil) {
    for (const auto nb : stencil) {
      if (nb < 0) continue;
      const auto cell = static_cast<std::size_t>(nb);
      candidates(cells.begin(cell), cells.end(cell));
      candidates(cells.halo_begin(cell), cells.halo_end(cell));
    }
  }
  /// The candidates of a cell's list, as candidates() would take them from
  /// the stencil's ranges.
  void candidates(const CellCandidates<D>& c) {
#ifdef REEFSPH_SIMD_CANDIDATES
    if constexpr (D == 2) {
      candidates_simd(c);
      return;
    }
#endif
    candidates_scalar(c);
  }
  /// The reference form of candidates(c): one candidate at a time.
  void candidates_scalar(const CellCandidates<D>& c) {
    for (int k = 0; k < c.n; ++k) {
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double dx = f.x[d][a] - c.x[d][k];
        r2 += dx * dx;
      }
      blk.b[blk.n] = c.b[k];
      blk.r2[blk.n] = r2;
      blk.n += r2 < s2 ? 1 : 0;
      if (blk.n == kBlock) flush();
    }
  }
  /// The reference: one candidate at a time, branch-free.
  void candidates_scalar(std::uint32_t b0, std::uint32_t b1) {
    double xa[D];
    for (int d = 0; d < D; ++d) xa[d] = f.x[d][a];
    for (std::uint32_t b = b0; b < b1; ++b) {
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double dx = xa[d] - f.x[d][b];
        r2 += dx * dx;
      }
      blk.b[blk.n] = b;
      blk.r2[blk.n] = r2;
      blk.n += r2 < s2 ? 1 : 0;
      if (blk.n == kBlock) flush();
    }
  }
#ifdef REEFSPH_SIMD_CANDIDATES
  /// Four candidates at a time (AVX2): r^2 as the scalar form computes it
  /// ((0 + dx^2) + dy^2 is dx^2 + dy^2 exactly), the ones within the support
  /// packed to the block's end by a permutation looked up from the mask.
  /// A block is flushed when it reaches exactly kBlock pairs, as the scalar
  /// form does, the up to three pairs past it carried into the next block:
  /// the blocks, and so the sums, are the scalar form's.
  void candidates_simd(std::uint32_t b0, std::uint32_t b1) {
    const __m256d xa = _mm256_set1_pd(f.x[0][a]), ya = _mm256_set1_pd(f.x[1][a]), lim = _mm256_set1_pd(s2);
    const __m128i step = _mm_setr_epi32(0, 1, 2, 3);
    std::uint32_t b = b0;
    int n = blk.n;
    for (; b + kCandidateWidth <= b1; b += kCandidateWidth) {
      const __m256d dx = _mm256_sub_pd(xa, _mm256_loadu_pd(f.x[0] + b));
      const __m256d dy = _mm256_sub_pd(ya, _mm256_loadu_pd(f.x[1] + b));
      const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      const int m = _mm256_movemask_pd(_mm256_cmp_pd(r2, lim, _CMP_LT_OQ));
      const auto& pk = kPack[static_cast<std::size_t>(m)];
      const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(pk.doubles.data()));
      _mm256_storeu_pd(blk.r2 + n, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(r2), lanes)));
      const __m128i ids = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(b)), step);
      const __m128i bytes = _mm_load_si128(reinterpret_cast<const __m128i*>(pk.bytes.data()));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(blk.b + n), _mm_shuffle_epi8(ids, bytes));
      n += std::popcount(static_cast<unsigned>(m));
      if (n >= kBlock) {
        blk.n = kBlock;
        flush();
        for (int j = kBlock; j < n; ++j) {
          blk.b[j - kBlock] = blk.b[j];
          blk.r2[j - kBlock] = blk.r2[j];
        }
        n -= kBlock;
      }
    }
    blk.n = n;
    candidates_scalar(b, b1);
  }
  /// Four candidates of a cell's list at a time: as candidates_simd(b0, b1)
  /// with the positions and indices read from the list, which has whole
  /// groups only (no scalar remainder).
  void candidates_simd(const CellCandidates<2>& c) {
    const __m256d xa = _mm256_set1_pd(f.x[0][a]), ya = _mm256_set1_pd(f.x[1][a]), lim = _mm256_set1_pd(s2);
    int n = blk.n;
    for (int k = 0; k < c.n; k += kCandidateWidth) {
      const __m256d dx = _mm256_sub_pd(xa, _mm256_load_pd(c.x[0] + k));
      const __m256d dy = _mm256_sub_pd(ya, _mm256_load_pd(c.x[1] + k));
      const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      const int m = _mm256_movemask_pd(_mm256_cmp_pd(r2, lim, _CMP_LT_OQ));
      const auto& pk = kPack[static_cast<std::size_t>(m)];
      const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(pk.doubles.data()));
      _mm256_storeu_pd(blk.r2 + n, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(r2), lanes)));
      const __m128i ids = _mm_load_si128(reinterpret_cast<const __m128i*>(c.b + k));
      const __m128i bytes = _mm_load_si128(reinterpret_cast<const __m128i*>(pk.bytes.data()));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(blk.b + n), _mm_shuffle_epi8(ids, bytes));
      n += std::popcount(static_cast<unsigned>(m));
      if (n >= kBlock) {
        blk.n = kBlock;
        flush();
        for (int j = kBlock; j < n; ++j) {
          blk.b[j - kBlock] = blk.b[j];
          blk.r2[j - kBlock] = blk.r2[j];
        }
        n -= kBlock;
      }
    }
    blk.n = n;
  }
  /// For each 4-bit mask, the permutations that pack its lanes to the front:
  /// 32-bit lane pairs for the r^2 (doubles), bytes for the indices.
  struct Pack {
    alignas(32) std::array<int, 8> doubles{};
    alignas(16) std::array<char, 16> bytes{};
  };
  static constexpr std::array<Pack, 16> make_pack() {
    std::array<Pack, 16> t{};
    for (int m = 0; m < 16; ++m) {
      int k = 0;
      for (int l = 0; l < 4; ++l) {
        if (!((m >> l) & 1)) continue;
        t[m].doubles[2 * k] = 2 * l;
        t[m].doubles[2 * k + 1] = 2 * l + 1;
        for (int c = 0; c < 4; ++c) t[m].bytes[4 * k + c] = static_cast<char>(4 * l + c);
        ++k;
      }
    }
    return t;
  }
  static constexpr std::array<Pack, 16> kPack = make_pack();
#endif
  void flush() {
    const int n = blk.n;
    for (int j = 0; j < n; ++j) {
      const double r = std::sqrt(blk.r2[j]);
      blk.F[j] = kernel.F(r);
      if constexpr (Terms::needs_W) blk.W[j] = kernel.W(r);
    }
    observer.block(a, blk);
    sum.add(f, a, blk.b, blk.F, blk.W, n, terms);
    blk.n = 0;
  }
};

/// one_cell(r) for every cell r. Each thread takes a contiguous share of the
/// cells holding an equal share of the particles: the particles the loops
/// over particles (schedule static) gave it, so it reads mostly what it
/// wrote. Cells handed out in chunks of 64 to whichever thread was free (the
/// schedule until 2026-12-22) cost two threads a tenth of their speed in
/// contention between the cores (perf/speed.md).
template <int D, class OneCell>
void for_each_cell(const CellList<D>& cells, Threading threading, OneCell&& one_cell) {
#pragma omp parallel if (threading == Threading::openmp)
  {
#ifdef _OPENMP
    const auto [first, last] = cells.share(omp_get_thread_num(), omp_get_num_threads());
#else
    const auto [first, last] = cells.share(0, 1);
#endif
    for (std::size_t r = first; r < last; ++r) one_cell(r);
  }
}

}  // namespace detail

/// For every owned particle a (in cell order), accumulate `terms` over all
/// neighbours b within the kernel support (a itself included), in the order
/// (stencil cell, owned before halo, id), then call store(a, acc).
/// `observer`, when given, sees every pair (neighbour_list.hpp records them).
template <int D, class Kernel, class Terms, class Store, class Observer = detail::NoObserver>
void pair_loop(const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel, const Terms& terms, Store&& store,
               Threading threading, Observer&& observer = {}) {
  const double s2 = kernel.support() * kernel.support();
  auto one_cell = [&](std::size_t r) {
    const auto b0 = cells.begin(r);
    const auto e0 = cells.end(r);
    if (b0 == e0) return;
    const auto stencil = cells.stencil(r);
    detail::CellCandidates<D> listed;
    const bool fits = listed.gather(cells, f, stencil);
    for (auto a = b0; a < e0; ++a) {
      detail::Gatherer<D, Kernel, Terms, std::remove_reference_t<Observer>> g(f, kernel, terms, observer, s2, a);
      observer.begin(a);
      if (fits)
        g.candidates(listed);
      else
        g.stencil_ranges(cells, stencil);
      g.flush();
      store(static_cast<std::size_t>(a), g.sum.total());
    }
  };
  detail::for_each_cell(cells, threading, one_cell);
}

/// Reference: every owned a against every particle b in [0, n_total), one
/// pair at a time in index order, with no blocks and no lanes.
template <int D, class Kernel, class Terms, class Store>
void reference_pair_loop(std::size_t n_owned, std::size_t n_total, const FieldView<D>& f, const Kernel& kernel,
                         const Terms& terms, Store&& store) {
  const double s2 = kernel.support() * kernel.support();
  for (std::size_t a = 0; a < n_owned; ++a) {
    Accumulator<D> acc;
    for (std::size_t b = 0; b < n_total; ++b) {
      PairGeom<D> g;
      g.r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        g.dx[d] = f.x[d][a] - f.x[d][b];
        g.r2 += g.dx[d] * g.dx[d];
      }
      if (g.r2 >= s2) continue;
      const double r = std::sqrt(g.r2);
      g.F = kernel.F(r);
      g.W = Terms::needs_W ? kernel.W(r) : 0.0;
      terms(f, static_cast<int>(a), static_cast<int>(b), g, acc);
    }
    store(a, acc);
  }
}

/// Point f's density gradients at columns [first, first + D) of ps: grho
/// when they are double, grho_f when they are float (only the
/// single-precision loop reads those).
template <int D>
void view_gradients(FieldView<D>& f, const ParticleSet<D>& ps, int first) {
  for (int d = 0; d < D; ++d) {
    const bool narrow = ps.narrow(first + d);
    f.grho[d] = narrow ? nullptr : ps.data(first + d);
    f.grho_f[d] = narrow ? ps.fcol(first + d).data() : nullptr;
  }
}

template <int D>
FieldView<D> field_view(const ParticleSet<D>& ps) {
  FieldView<D> f{};
  for (int d = 0; d < D; ++d) {
    f.x[d] = ps.x(d).data();
    f.v[d] = ps.v(d).data();
  }
  f.rho = ps.rho().data();
  f.p = ps.in_use(ParticleSet<D>::kP) ? ps.p().data() : nullptr;
  const bool masses = ps.in_use(ParticleSet<D>::kM), narrow_masses = masses && ps.narrow(ParticleSet<D>::kM);
  f.m = masses && !narrow_masses ? ps.m().data() : nullptr;
  f.m_f = narrow_masses ? ps.fcol(ParticleSet<D>::kM).data() : nullptr;
  f.m0 = ps.uniform_mass();
  f.c2 = ps.eos_c2();
  f.rho0 = ps.eos_rho0();
  view_gradients(f, ps, ParticleSet<D>::kGradRho);
  for (int k = 0; k < D * (D + 1) / 2; ++k) f.L[k] = ps.corr(k).data();
  return f;
}

}  // namespace reefsph
