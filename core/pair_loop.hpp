/// \file pair_loop.hpp
/// The loops over particle pairs, written once and parameterised by the
/// kernel, the terms (pair_terms.hpp) and what to store per particle.
///
/// - pair_loop: the production loop over Morton-ordered cell lists, threaded
///   with OpenMP over cells when asked. Each owned particle gathers its own
///   sums (no scattered writes), so results do not depend on the thread count:
///   every particle sums its neighbours in the same (cell, id) order.
/// - reference_pair_loop: the plain scalar loop over all pairs, kept forever
///   as the reference the fast loop is tested against.
#pragma once

#include <cmath>
#include <cstddef>

#include "core/cell_list.hpp"
#include "core/pair_terms.hpp"

namespace reefsph {

/// How a loop driver runs; a property of the call, never of a term.
enum class Threading { serial, openmp };

namespace detail {
template <int D, class Kernel, class Terms>
inline void visit_pair(const FieldView<D>& f, int a, int b, const Kernel& k, double s2, const Terms& terms,
                       Accumulator<D>& acc) {
  PairGeom<D> g;
  g.r2 = 0.0;
  for (int d = 0; d < D; ++d) {
    g.dx[d] = f.x[d][a] - f.x[d][b];
    g.r2 += g.dx[d] * g.dx[d];
  }
  if (g.r2 >= s2) return;
  const double r = std::sqrt(g.r2);
  g.F = k.F(r);
  if constexpr (Terms::needs_W) g.W = k.W(r);
  terms(f, a, b, g, acc);
}
}  // namespace detail

/// For every owned particle a (in cell order), accumulate `terms` over all
/// neighbours b within the kernel support (a itself included), then call
/// store(a, acc).
namespace detail {
struct NoStart {
  void operator()(std::size_t) const {}
};
}  // namespace detail

/// `start(a)`, when given, is called before particle a's sums begin.
template <int D, class Kernel, class Terms, class Store, class Start = detail::NoStart>
void pair_loop(const CellList<D>& cells, const FieldView<D>& f, const Kernel& kernel, const Terms& terms, Store&& store,
               Threading threading, Start&& start = {}) {
  const double s2 = kernel.support() * kernel.support();
  const long nc = static_cast<long>(cells.cells());
#pragma omp parallel for schedule(dynamic, 64) if (threading == Threading::openmp)
  for (long r = 0; r < nc; ++r) {
    const auto b0 = cells.begin(static_cast<std::size_t>(r));
    const auto e0 = cells.end(static_cast<std::size_t>(r));
    if (b0 == e0) continue;
    const auto stencil = cells.stencil(static_cast<std::size_t>(r));
    for (auto a = b0; a < e0; ++a) {
      start(static_cast<std::size_t>(a));
      Accumulator<D> acc;
      for (const auto nb : stencil) {
        if (nb < 0) continue;
        const auto cell = static_cast<std::size_t>(nb);
        for (auto b = cells.begin(cell); b < cells.end(cell); ++b)
          detail::visit_pair(f, static_cast<int>(a), static_cast<int>(b), kernel, s2, terms, acc);
        for (auto b = cells.halo_begin(cell); b < cells.halo_end(cell); ++b)
          detail::visit_pair(f, static_cast<int>(a), static_cast<int>(b), kernel, s2, terms, acc);
      }
      store(static_cast<std::size_t>(a), acc);
    }
  }
}

/// Reference: every owned a against every particle b in [0, n_total).
template <int D, class Kernel, class Terms, class Store>
void reference_pair_loop(std::size_t n_owned, std::size_t n_total, const FieldView<D>& f, const Kernel& kernel,
                         const Terms& terms, Store&& store) {
  const double s2 = kernel.support() * kernel.support();
  for (std::size_t a = 0; a < n_owned; ++a) {
    Accumulator<D> acc;
    for (std::size_t b = 0; b < n_total; ++b)
      detail::visit_pair(f, static_cast<int>(a), static_cast<int>(b), kernel, s2, terms, acc);
    store(a, acc);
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
  f.p = ps.p().data();
  f.m = ps.m().data();
  return f;
}

}  // namespace reefsph
