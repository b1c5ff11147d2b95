/// \file scheme_passes.hpp
/// The passes the schemes of scheme.cpp and conventional_scheme.cpp are built
/// from: one neighbour pass with the production or the reference loop, the
/// recorded and replayed passes, the equation of state, Shepard's filter, the
/// wall images' share of a pass, the force store with the wall layer, the
/// density diffusion the scene asks for and particle regularisation. Internal
/// to the schemes' sources.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <utility>

#include "core/particles/neighbour_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop_single.hpp"
#include "core/physics/pair_terms.hpp"
#include "core/physics/regularise.hpp"
#include "core/physics/scheme.hpp"
#include "core/physics/wall_ghosts.hpp"

namespace reefsph::passes {

using PS = ParticleSet<2>;
constexpr int D = 2;

/// Run one neighbour pass with the production or the reference loop, on the
/// columns `f` points to.
template <class Kernel, class Terms, class Store>
void run_pass(StepContext& ctx, const FieldView<D>& f, const Kernel& k, const Terms& terms, Store&& store) {
  const PS& ps = ctx.state.particles;
  if (ctx.reference_loop)
    reference_pair_loop<D>(ps.owned(), ps.size(), f, k, terms, store);
  else
    pair_loop<D>(ctx.cells, f, k, terms, store, ctx.threading);
}

/// Run one neighbour pass on the particles' own columns.
template <class Kernel, class Terms, class Store>
void run_pass(StepContext& ctx, const Kernel& k, const Terms& terms, Store&& store) {
  run_pass(ctx, field_view(ctx.state.particles), k, terms, std::forward<Store>(store));
}

/// The one rates pass of a leap-frog step on the columns `f` points to: in
/// single precision when the scene asks for it (scheme.pair_precision), as
/// run_pass() otherwise. The reference loop is always double.
template <class Kernel, class Terms, class Store>
void run_rates_pass(StepContext& ctx, const FieldView<D>& f, const Kernel& k, const Terms& terms, Store&& store) {
  if (ctx.scene.scheme.pair_precision == PairPrecision::single && !ctx.reference_loop)
    pair_loop_single<D>(ctx.cells, f, k, terms, store, ctx.threading);
  else
    run_pass(ctx, f, k, terms, store);
}

/// A pass replayed from `list` when it holds this step's pairs (bitwise the
/// sums of the loop that recorded them), run over the cell lists otherwise.
template <class Kernel, class Terms, class Store>
void replay_or_run(StepContext& ctx, const Kernel& k, const Terms& terms, Store&& store, const NeighbourList<D>* list) {
  if (list && list->valid())
    list_pair_loop<D>(*list, ctx.state.particles.owned(), field_view(ctx.state.particles), k, terms, store,
                      ctx.threading);
  else
    run_pass(ctx, k, terms, store);
}

/// A pass that records this step's pairs into `list` for the passes after
/// it; a plain pass without a list (the reference loop).
template <class Kernel, class Terms, class Store>
void recording_pass(StepContext& ctx, const Kernel& k, const Terms& terms, Store&& store, NeighbourList<D>* list) {
  if (!list) {
    run_pass(ctx, k, terms, store);
    return;
  }
  list->prepare(ctx.state.particles.owned());
  pair_loop_recording<D>(ctx.cells, field_view(ctx.state.particles), k, terms, store, ctx.threading, *list);
}

/// Apply fn(i) to every owned particle, threaded as the context asks.
template <class Fn>
void for_owned(StepContext& ctx, Fn&& fn) {
  const long n = static_cast<long>(ctx.state.particles.owned());
#pragma omp parallel for schedule(static) if (ctx.threading == Threading::openmp)
  for (long i = 0; i < n; ++i) fn(static_cast<std::size_t>(i));
}

/// Eq. (10): p = c0^2 (rho - rho0), for owned particles; nothing to do
/// where the set holds no pressure column (ParticleSet::pressure() works it
/// out as it is read, by the same eq10_pressure()).
inline void equation_of_state(StepContext& ctx) {
  PS& ps = ctx.state.particles;
  if (!ps.in_use(PS::kP)) return;
  const double c2 = ctx.scene.fluid.c0 * ctx.scene.fluid.c0, rho0 = ctx.scene.fluid.rho0;
  auto rho = ps.rho();
  auto p = ps.p();
  for_owned(ctx, [&](std::size_t i) { p[i] = eq10_pressure(rho[i], c2, rho0); });
}

/// Eq. (12), then eq. (10): rho_a = sum m_b W_ab / sum (m_b/rho_b) W_ab.
template <class Kernel>
void shepard(StepContext& ctx, const Kernel& k) {
  PS& ps = ctx.state.particles;
  auto work = ps.work();
  auto store = [&](std::size_t a, const Accumulator<D>& acc) { work[a] = acc.num / acc.den; };
  if (ctx.scene.scheme.shepard_correction == ShepardCorrection::hydrostatic) {
    const HydrostaticShepardSums<D> t{ctx.scene.fluid.rho0, ctx.scene.fluid.c0, ctx.gravity};
    run_pass(ctx, k, TermList<D, HydrostaticShepardSums<D>>{{t}}, store);
  } else {
    run_pass(ctx, k, TermList<D, ShepardSums<D>>{}, store);
  }
  auto rho = ps.rho();
  for_owned(ctx, [&](std::size_t i) { rho[i] = work[i]; });
  equation_of_state(ctx);
  static constexpr std::array<int, 2> cols{PS::kRho, PS::kP};
  ctx.domain.refresh_halo(ps, std::span<const int>(cols).first(ps.in_use(PS::kP) ? 2 : 1));
}

inline bool shepard_due(const StepContext& ctx) {
  const long n = ctx.scene.scheme.shepard_interval;
  return n > 0 && ctx.state.step > 0 && ctx.state.step % n == 0;
}

/// The sums of `terms` over the wall images of particle a (wall_ghosts.hpp):
/// with_ghosts()' work where there is some, kept out of line.
template <class Kernel, class Terms>
[[gnu::noinline]] Accumulator<D> ghost_images(const StepContext& ctx, const Kernel& k, const Terms& terms,
                                              std::size_t a, const Accumulator<D>& acc) {
  const PS& ps = ctx.state.particles;
  const GhostFluid fl{ctx.scene.fluid.rho0, ctx.scene.fluid.c0, ctx.gravity};
  if (WallImages* images = ctx.images) {
    // This step's images: the first pass that asks records them, the others replay.
    const int s = images->slot(a);
    if (s < 0) return acc;
    int count = 0;
    if (const std::uint32_t* e = images->replay(s, count))
      return plus(acc, ghost_sums_replay(field_view(ps), k, terms, a, images->mirrors(s), fl, e, count));
    detail::ImageRecord rec{};
    detail::ImageRecord* r = images->record(s, rec);
    const Accumulator<D> sums = ghost_sums(ctx.cells, field_view(ps), k, terms, a, images->mirrors(s), fl, r);
    if (r) images->recorded(s, rec);
    return plus(acc, sums);
  }
  const Vec2 xa(ps.x(0)[a], ps.x(1)[a]);
  const Walls::Mirrors mir = ctx.walls.mirrors(xa, ctx.cells.cell_of(a));
  if (mir.count == 0) return acc;
  return plus(acc, ghost_sums(ctx.cells, field_view(ps), k, terms, a, mir, fl));
}

/// acc plus the sums of `terms` over particle a's wall images, when the
/// scene's walls are "ghosts"; acc itself otherwise. Inlined into every
/// store, so that a scene without images, or a particle without mirrors
/// (nine in ten), pays a test and no call (the call and the copy of acc were
/// 3% of a dam-break step with the layer walls).
template <class Kernel, class Terms>
[[gnu::always_inline]] inline Accumulator<D> with_ghosts(const StepContext& ctx, const Kernel& k, const Terms& terms,
                                                         std::size_t a, const Accumulator<D>& acc) {
  if (ctx.scene.walls.model != WallModel::ghosts || ctx.walls.empty()) return acc;
  if (ctx.images && ctx.images->slot(a) < 0) return acc;
  return ghost_images(ctx, k, terms, a, acc);
}

/// Store for force passes: acc = pair sum + gravity + wall layer (13).
struct ForceStore {
  StepContext& ctx;
  RateColumn ax, ay;
  std::span<const double> x, y;
  explicit ForceStore(StepContext& c)
      : ctx(c),
        ax(c.state.particles.rate(PS::kAcc)),
        ay(c.state.particles.rate(PS::kAcc + 1)),
        x(c.state.particles.x(0)),
        y(c.state.particles.x(1)) {}
  Vec2 total(std::size_t a, const Accumulator<D>& acc) const {
    Vec2 f(acc.a[0] + ctx.gravity.x(), acc.a[1] + ctx.gravity.y());
    if (!ctx.walls.empty()) {
      const Vec2 xa(x[a], y[a]);
      const auto c = ctx.walls.contact(xa, ctx.cells.cell_of(a));
      f += c.acc;
      if (c.lost) {
        // Rare: a serial section costs nothing, and the smallest id makes
        // the report the same at any thread count.
#pragma omp critical(reefsph_lost)
        {
          ++ctx.lost;
          const std::uint64_t id = ctx.state.particles.id()[a];
          if (id < ctx.lost_id) {
            ctx.lost_id = id;
            ctx.lost_at = xa;
          }
        }
      }
    }
    return f;
  }
  /// Store particle a's acceleration; returns it as stored (rounded to
  /// float when the rates are narrow).
  Vec2 operator()(std::size_t a, const Accumulator<D>& acc) const {
    const Vec2 f = total(a, acc);
    return {ax.set(a, f.x()), ay.set(a, f.y())};
  }
};

/// The density diffusion term the scene asks for, added to `base` (the
/// continuity or the fused pass's terms), handed to go(terms).
template <class Kernel, class Go, class... Base>
void with_diffusion(const StepContext& ctx, const Kernel& k, Go&& go, const Base&... base) {
  const auto& sp = ctx.scene.scheme;
  const auto& fl = ctx.scene.fluid;
  switch (sp.density_diffusion) {
    case DiffusionKind::fourtakas:
      go(TermList<D, Base..., DensityDiffusion<D>>{
          {base..., DensityDiffusion<D>{sp.diffusion_delta, k.h, fl.c0, fl.rho0, ctx.gravity}}});
      return;
    case DiffusionKind::molteni:
      go(TermList<D, Base..., DeltaDiffusion<D, false>>{{base..., {sp.diffusion_delta, k.h, fl.c0}}});
      return;
    case DiffusionKind::antuono:
      go(TermList<D, Base..., DeltaDiffusion<D, true>>{{base..., {sp.diffusion_delta, k.h, fl.c0}}});
      return;
    case DiffusionKind::none:
      go(TermList<D, Base...>{{base...}});
      return;
  }
}

/// Continuity (9) (`Cont`: plain or corrected), with density diffusion when
/// the scene asks for it; replayed from `list` when it holds this step's pairs.
template <class Cont, class Kernel, class Store>
void continuity_pass(StepContext& ctx, const Kernel& k, Store&& store, const NeighbourList<D>* list) {
  auto go = [&](const auto& terms) { replay_or_run(ctx, k, terms, store, list); };
  with_diffusion(ctx, k, go, Cont{});
}

/// The renormalisation sums a step's shift needs, appended to `terms` and
/// handed to go(terms): RenormalisationSums, and the anti-clustering sum when
/// the scene shifts as delta-plus does (no scene pays for what it does not
/// use: with Lind's shift the sum was multiplied by zero).
template <class Kernel, class Terms, class Go>
void with_shift_sums(const StepContext& ctx, const Kernel& k, const Terms& terms, Go&& go) {
  const auto with = append(terms, RenormalisationSums<D>{});
  if (ctx.scene.scheme.shifting == ShiftingKind::delta_plus)
    go(append(with, AntiClusteringSum<D>{1.0 / k.W(ctx.scene.particles.dp)}));
  else
    go(with);
}

/// What the renormalisation sums (regularise.hpp) of one particle give: the
/// renormalised density gradient for Antuono's diffusion and this step's
/// particle shift, from the speed |v^{n+1}| the drift will use.
template <class Kernel>
struct Regulariser {
  StepContext& ctx;
  const Kernel& k;
  ShiftRule rule;
  RateColumn gx, gy, sx, sy;
  std::span<const double> px, py;
  Regulariser(StepContext& c, const Kernel& kernel)
      : ctx(c),
        k(kernel),
        rule{c.scene.scheme.shifting_coefficient, c.scene.scheme.shifting == ShiftingKind::delta_plus ? 0.2 : 0.0,
             kernel.h, c.scene.scheme.shifting_surface_lambda,
             c.scene.scheme.shifting_max_over_dp * c.scene.particles.dp},
        gx(c.state.particles.rate(PS::kGradRho)),
        gy(c.state.particles.rate(PS::kGradRho + 1)),
        sx(c.state.particles.rate(PS::kShift)),
        sy(c.state.particles.rate(PS::kShift + 1)),
        px(c.state.particles.x(0)),
        py(c.state.particles.x(1)) {}
  /// acc: particle a's fluid sums of the terms with_shift_sums() appends
  /// (other fields are not read); u: its speed |v^{n+1}|.
  void operator()(std::size_t a, const Accumulator<D>& acc, double u) const {
    // Antuono's gradient from the fluid's own sums: exact for linear fields.
    const Renormalised r = renormalise(acc.M);
    const Vec2 g = density_gradient(acc, r);
    gx.set(a, g.x());
    gy.set(a, g.y());
    if (ctx.scene.scheme.shifting == ShiftingKind::none) return;
    // The shift and the surface test see the wall images: a wall is not a
    // free surface, and does not draw particles into it.
    Accumulator<D> sums;
    with_shift_sums(ctx, k, TermList<D>{}, [&](const auto& terms) { sums = with_ghosts(ctx, k, terms, a, acc); });
    Vec2 dr = particle_shift(rule, sums, renormalise(sums.M), u * ctx.dt);
    if (!ctx.walls.empty()) {
      const Vec2 xa(px[a], py[a]);
      dr = ctx.walls.keep_off(xa, ctx.cells.cell_of(a), dr);
    }
    sx.set(a, dr.x());
    sy.set(a, dr.y());
  }
};

/// The renormalised gradient's halo, refreshed once every owned particle has
/// its own (the continuity pass reads the neighbours').
inline void refresh_gradient_halo(StepContext& ctx) {
  if (ctx.scene.scheme.density_diffusion != DiffusionKind::antuono) return;
  static constexpr std::array<int, 2> cols{PS::kGradRho, PS::kGradRho + 1};
  ctx.domain.refresh_halo(ctx.state.particles, cols);
}

/// The renormalisation pass at r^n, rho^n, after the kick (speeds v^{n+1}):
/// replayed from `list`. The force pass takes these sums itself when it can
/// (ImprovedScheme::fuses_); this pass serves the gradient correction's
/// steps, whose force pass replays another pass's pairs.
template <class Kernel>
void regularise(StepContext& ctx, const Kernel& k, const NeighbourList<D>* list) {
  PS& ps = ctx.state.particles;
  auto vx = ps.v(0), vy = ps.v(1);
  const Regulariser<Kernel> reg(ctx, k);
  auto store = [&](std::size_t a, const Accumulator<D>& acc) { reg(a, acc, std::sqrt(vx[a] * vx[a] + vy[a] * vy[a])); };
  with_shift_sums(ctx, k, TermList<D>{}, [&](const auto& terms) { replay_or_run(ctx, k, terms, store, list); });
  refresh_gradient_halo(ctx);
}

/// Drift: r += dt u, plus this step's shift when the scene shifts the
/// particles (u: v^{n+1} for symplectic Euler, v^{n+1/2} for the leap-frog).
inline void drift_by(StepContext& ctx, double dt, std::span<const double> ux, std::span<const double> uy) {
  PS& ps = ctx.state.particles;
  auto x = ps.x(0), y = ps.x(1);
  if (ctx.scene.scheme.shifting == ShiftingKind::none) {
    for_owned(ctx, [&](std::size_t i) {
      x[i] += dt * ux[i];
      y[i] += dt * uy[i];
    });
    return;
  }
  ps.with_rate_type([&](auto type) {
    using T = decltype(type);
    auto sx = ps.col_as<T>(PS::kShift), sy = ps.col_as<T>(PS::kShift + 1);
    for_owned(ctx, [&](std::size_t i) {
      x[i] += dt * ux[i] + static_cast<double>(sx[i]);
      y[i] += dt * uy[i] + static_cast<double>(sy[i]);
    });
  });
}

/// The leap-frog's steps on the particle columns (integrators.hpp), shared
/// by the schemes that run it; their rate pass is their own.
struct LeapFrogSteps {
  StepContext& ctx;
  PS& ps = ctx.state.particles;
  /// v^{-1/2} := v^0, rho^{-1/2} := rho^0.
  void start_half() {
    auto vx = ps.v(0), vy = ps.v(1), hx = ps.v_half(0), hy = ps.v_half(1), rho = ps.rho(), rhoh = ps.rho_half();
    for_owned(ctx, [&](std::size_t i) {
      hx[i] = vx[i];
      hy[i] = vy[i];
      rhoh[i] = rho[i];
    });
  }
  void kick_half(double k) {
    auto hx = ps.v_half(0), hy = ps.v_half(1), rhoh = ps.rho_half();
    ps.with_rate_type([&](auto type) {
      using T = decltype(type);
      auto ax = ps.col_as<T>(PS::kAcc), ay = ps.col_as<T>(PS::kAcc + 1), drho = ps.col_as<T>(PS::kDrho);
      for_owned(ctx, [&](std::size_t i) {
        hx[i] += k * static_cast<double>(ax[i]);
        hy[i] += k * static_cast<double>(ay[i]);
        rhoh[i] += k * static_cast<double>(drho[i]);
      });
    });
  }
  void drift_half(double dt) { drift_by(ctx, dt, ps.v_half(0), ps.v_half(1)); }
  /// After Shepard's filter: rho^{n-1/2} := the smoothed rho^n.
  void reset_half_density() {
    auto rho = ps.rho(), rhoh = ps.rho_half();
    for_owned(ctx, [&](std::size_t i) { rhoh[i] = rho[i]; });
  }
  /// v^{n+1} = v^{n+1/2} + h F^n, likewise rho; then the equation of state.
  void estimate(double h) {
    auto vx = ps.v(0), vy = ps.v(1), hx = ps.v_half(0), hy = ps.v_half(1);
    auto rho = ps.rho(), rhoh = ps.rho_half();
    ps.with_rate_type([&](auto type) {
      using T = decltype(type);
      auto ax = ps.col_as<T>(PS::kAcc), ay = ps.col_as<T>(PS::kAcc + 1), drho = ps.col_as<T>(PS::kDrho);
      for_owned(ctx, [&](std::size_t i) {
        vx[i] = hx[i] + h * static_cast<double>(ax[i]);
        vy[i] = hy[i] + h * static_cast<double>(ay[i]);
        rho[i] = rhoh[i] + h * static_cast<double>(drho[i]);
      });
    });
    equation_of_state(ctx);
  }
};

/// The conventional scheme (conventional_scheme.cpp).
std::unique_ptr<Scheme> make_conventional(const Scene& s);

}  // namespace reefsph::passes
