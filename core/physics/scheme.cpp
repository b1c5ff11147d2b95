/// \file scheme.cpp
/// The "improved" scheme (Wendland C2, eq. (5), symplectic Euler, sec. 2.2)
/// and the "conventional" one (cubic spline, eq. (7)+(8), leap-frog), built
/// from the pair terms of pair_terms.hpp and the shared passes below.
#include "core/physics/scheme.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/particles/neighbour_list.hpp"
#include "core/physics/integrators.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_terms.hpp"
#include "core/physics/regularise.hpp"
#include "core/physics/wall_ghosts.hpp"

namespace reefsph {

namespace {

using PS = ParticleSet<2>;
constexpr int D = 2;

/// Run one neighbour pass with the production or the reference loop.
template <class Kernel, class Terms, class Store>
void run_pass(StepContext& ctx, const Kernel& k, const Terms& terms, Store&& store) {
  const PS& ps = ctx.state.particles;
  const FieldView<D> f = field_view(ps);
  if (ctx.reference_loop)
    reference_pair_loop<D>(ps.owned(), ps.size(), f, k, terms, store);
  else
    pair_loop<D>(ctx.cells, f, k, terms, store, ctx.threading);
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

/// Eq. (10): p = c0^2 (rho - rho0), for owned particles.
void equation_of_state(StepContext& ctx) {
  PS& ps = ctx.state.particles;
  const double c2 = ctx.scene.fluid.c0 * ctx.scene.fluid.c0, rho0 = ctx.scene.fluid.rho0;
  auto rho = ps.rho();
  auto p = ps.p();
  for_owned(ctx, [&](std::size_t i) { p[i] = c2 * (rho[i] - rho0); });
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
  ctx.domain.refresh_halo(ps, cols);
}

bool shepard_due(const StepContext& ctx) {
  const long n = ctx.scene.scheme.shepard_interval;
  return n > 0 && ctx.state.step > 0 && ctx.state.step % n == 0;
}

/// acc plus the sums of `terms` over particle a's wall images, when the
/// scene's walls are "ghosts" (wall_ghosts.hpp); acc itself otherwise.
template <class Kernel, class Terms>
Accumulator<D> with_ghosts(const StepContext& ctx, const Kernel& k, const Terms& terms, std::size_t a,
                           const Accumulator<D>& acc) {
  if (ctx.scene.walls.model != WallModel::ghosts || ctx.walls.empty()) return acc;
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
  const Walls::Mirrors mir = ctx.walls.mirrors(xa, ctx.cells.rank_of_point(xa));
  if (mir.count == 0) return acc;
  return plus(acc, ghost_sums(ctx.cells, field_view(ps), k, terms, a, mir, fl));
}

/// Store for force passes: acc = pair sum + gravity + wall layer (13).
struct ForceStore {
  StepContext& ctx;
  std::span<double> ax, ay;
  std::span<const double> x, y;
  explicit ForceStore(StepContext& c)
      : ctx(c),
        ax(c.state.particles.acc(0)),
        ay(c.state.particles.acc(1)),
        x(c.state.particles.x(0)),
        y(c.state.particles.x(1)) {}
  Vec2 total(std::size_t a, const Accumulator<D>& acc) const {
    Vec2 f(acc.a[0] + ctx.gravity.x(), acc.a[1] + ctx.gravity.y());
    if (!ctx.walls.empty()) {
      const Vec2 xa(x[a], y[a]);
      const auto c = ctx.walls.contact(xa, ctx.cells.rank_of_point(xa));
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
  void operator()(std::size_t a, const Accumulator<D>& acc) const {
    const Vec2 f = total(a, acc);
    ax[a] = f.x();
    ay[a] = f.y();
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
    case DiffusionKind::antuono:
      go(TermList<D, Base..., DeltaDiffusion<D>>{
          {base...,
           DeltaDiffusion<D>{sp.diffusion_delta, k.h, fl.c0, sp.density_diffusion == DiffusionKind::antuono}}});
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

/// The renormalisation pass (regularise.hpp) at r^n, rho^n: the renormalised
/// density gradient for Antuono's diffusion (halo refreshed) and this step's
/// particle shifts, from the speeds |v^{n+1}| the drift will use.
template <class Kernel>
void regularise(StepContext& ctx, const Kernel& k, const NeighbourList<D>* list) {
  const auto& sp = ctx.scene.scheme;
  PS& ps = ctx.state.particles;
  auto vx = ps.v(0), vy = ps.v(1);
  const ShiftRule rule{sp.shifting_coefficient, sp.shifting == ShiftingKind::delta_plus ? 0.2 : 0.0, k.h,
                       sp.shifting_surface_lambda, sp.shifting_max_over_dp * ctx.scene.particles.dp};
  auto gx = ps.grad_rho(0), gy = ps.grad_rho(1), sx = ps.shift(0), sy = ps.shift(1), px = ps.x(0), py = ps.x(1);
  const TermList<D, RenormalisationSums<D>> terms{{RenormalisationSums<D>{1.0 / k.W(ctx.scene.particles.dp)}}};
  auto store = [&](std::size_t a, const Accumulator<D>& acc) {
    // Antuono's gradient from the fluid's own sums: exact for linear fields.
    const Renormalised r = renormalise(acc.M);
    const Vec2 g = density_gradient(acc, r);
    gx[a] = g.x();
    gy[a] = g.y();
    if (sp.shifting == ShiftingKind::none) return;
    const double u = std::sqrt(vx[a] * vx[a] + vy[a] * vy[a]);
    // The shift and the surface test see the wall images: a wall is not a
    // free surface, and does not draw particles into it.
    const Accumulator<D> sums = with_ghosts(ctx, k, terms, a, acc);
    Vec2 dr = particle_shift(rule, sums, renormalise(sums.M), u * ctx.dt);
    if (!ctx.walls.empty()) {
      const Vec2 xa(px[a], py[a]);
      dr = ctx.walls.keep_off(xa, ctx.cells.rank_of_point(xa), dr);
    }
    sx[a] = dr.x();
    sy[a] = dr.y();
  };
  replay_or_run(ctx, k, terms, store, list);
  if (sp.density_diffusion == DiffusionKind::antuono) {
    static constexpr std::array<int, 2> cols{PS::kGradRho, PS::kGradRho + 1};
    ctx.domain.refresh_halo(ps, cols);
  }
}

/// The paper's method: Wendland C2, eq. (5), continuity (9) and symplectic
/// Euler (integrators.hpp). Both passes see r^n, so the force pass records
/// its pairs and the continuity pass replays them. With shifting or
/// Antuono's diffusion the renormalisation pass replays them too, before
/// the continuity pass. With the gradient correction a correction pass at
/// r^n comes first and records the pairs; the force and continuity passes
/// replay them with the corrected terms. "delta-plus" is this scheme with
/// those options on.
class ImprovedScheme final : public Scheme {
 public:
  explicit ImprovedScheme(const Scene& s)
      : name_(s.scheme.name == SchemeKind::delta_plus ? "delta-plus" : "improved"),
        kernel_{s.h()},
        momentum_{{PressureEnergyConsistent<D>{},
                   ArtificialViscosity<D>{s.scheme.beta_av, s.h(), s.scheme.eta2_over_h2 * s.h() * s.h()}}},
        corrected_{{PressureCorrected<D>{}, std::get<1>(momentum_.terms)}},
        corrects_(s.scheme.gradient_correction != GradientCorrection::none),
        corrected_from_(corrected_from(s)),
        // The support's area in particle areas, pi (2h/dp)^2, is a little
        // more than the pairs of a settled lattice (28 against 25 at h =
        // 1.5 dp, 50 against 45 at 2 dp): the first step's recording fits.
        list_(static_cast<int>(std::ceil(3.14159265358979 * 4.0 * s.particles.h_over_dp * s.particles.h_over_dp))) {}
  const char* name() const override { return name_; }
  const char* kernel_name() const override { return "wendland-c2"; }
  const char* integrator_name() const override { return SymplecticEuler::name; }
  double support() const override { return kernel_.support(); }

  void step(StepContext& ctx) override {
    if (shepard_due(ctx)) shepard(ctx, kernel_);
    // Every pass of the step sees r^n: the wall images are found once.
    if (ctx.scene.walls.model == WallModel::ghosts && !ctx.walls.empty()) {
      const PS& ps = ctx.state.particles;
      images_.begin_step(ctx.walls, ctx.cells, field_view(ps), ps.owned(), ps.size(), ctx.threading);
      ctx.images = &images_;
    }
    System sys{*this, ctx};
    SymplecticEuler::step(sys, ctx.dt);
    ctx.images = nullptr;
  }

 private:
  /// The steps symplectic Euler composes, on this scheme's passes.
  struct System {
    ImprovedScheme& scheme;
    StepContext& ctx;
    PS& ps = ctx.state.particles;
    /// The step's pair list; none with the reference loop.
    NeighbourList<D>* list() { return ctx.reference_loop ? nullptr : &scheme.list_; }
    /// The force pass records its pairs for the continuity pass (with the
    /// gradient correction, the correction pass records them before it).
    void forces() {
      ForceStore force(ctx);
      auto store_of = [&](const auto& terms) {
        return [&](std::size_t a, const Accumulator<D>& acc) {
          force(a, with_ghosts(ctx, scheme.kernel_, terms, a, acc));
        };
      };
      if (scheme.corrects_) {
        scheme.correct(ctx, list());
        replay_or_run(ctx, scheme.kernel_, scheme.corrected_, store_of(scheme.corrected_), list());
      } else {
        recording_pass(ctx, scheme.kernel_, scheme.momentum_, store_of(scheme.momentum_), list());
      }
    }
    void kick(double dt) {
      auto vx = ps.v(0), vy = ps.v(1), ax = ps.acc(0), ay = ps.acc(1);
      for_owned(ctx, [&](std::size_t i) {
        vx[i] += dt * ax[i];
        vy[i] += dt * ay[i];
      });
      static constexpr std::array<int, 2> vcols{PS::kV, PS::kV + 1};
      ctx.domain.refresh_halo(ps, vcols);
    }
    void continuity() {
      if (ctx.scene.scheme.regularises()) regularise(ctx, scheme.kernel_, list());
      if (scheme.corrects_)
        continuity_with<ContinuityCorrected<D>>();
      else
        continuity_with<Continuity<D>>();
    }
    template <class Cont>
    void continuity_with() {
      auto drho = ps.drho();
      const TermList<D, Cont> images{};
      continuity_pass<Cont>(
          ctx, scheme.kernel_,
          [&](std::size_t a, const Accumulator<D>& acc) {
            drho[a] = with_ghosts(ctx, scheme.kernel_, images, a, acc).drho;
          },
          list());
    }
    void compress(double dt) {
      auto rho = ps.rho(), drho = ps.drho();
      for_owned(ctx, [&](std::size_t i) { rho[i] += dt * drho[i]; });
      equation_of_state(ctx);
    }
    void drift(double dt) {
      auto x = ps.x(0), y = ps.x(1), vx = ps.v(0), vy = ps.v(1);
      if (ctx.scene.scheme.shifting == ShiftingKind::none) {
        for_owned(ctx, [&](std::size_t i) {
          x[i] += dt * vx[i];
          y[i] += dt * vy[i];
        });
        return;
      }
      auto sx = ps.shift(0), sy = ps.shift(1);
      for_owned(ctx, [&](std::size_t i) {
        x[i] += dt * vx[i] + sx[i];
        y[i] += dt * vy[i] + sy[i];
      });
    }
  };

  /// The correction pass at r^n: each particle's blended corrected-gradient
  /// matrix (regularise.hpp), the identity below the corrected depth; the
  /// halo's matrices refreshed. Records the step's pairs into `list`.
  void correct(StepContext& ctx, NeighbourList<D>* list) {
    PS& ps = ctx.state.particles;
    auto L0 = ps.corr(0), L1 = ps.corr(1), L2 = ps.corr(2);
    const auto y = ps.x(1);
    const TermList<D, RenormalisationSums<D>, ShepardSums<D>> terms{
        {RenormalisationSums<D>{1.0 / kernel_.W(ctx.scene.particles.dp)}, ShepardSums<D>{}}};
    auto store = [&](std::size_t a, const Accumulator<D>& acc) {
      std::array<double, 3> L{1.0, 0.0, 1.0};
      if (y[a] >= corrected_from_) L = corrected_matrix(with_ghosts(ctx, kernel_, terms, a, acc));
      L0[a] = L[0];
      L1[a] = L[1];
      L2[a] = L[2];
    };
    recording_pass(ctx, kernel_, terms, store, list);
    static constexpr std::array<int, 3> cols{PS::kCorr, PS::kCorr + 1, PS::kCorr + 2};
    ctx.domain.refresh_halo(ps, cols);
  }

  /// The lowest y whose particles are corrected (scheme.gradient_correction).
  static double corrected_from(const Scene& s) {
    if (s.scheme.gradient_correction != GradientCorrection::surface) return -std::numeric_limits<double>::infinity();
    double level = -std::numeric_limits<double>::infinity();
    for (const auto& w : s.water) level = std::max(level, w.surface);
    return level - s.scheme.gradient_correction_depth;
  }

  const char* name_;
  WendlandC2<D> kernel_;
  TermList<D, PressureEnergyConsistent<D>, ArtificialViscosity<D>> momentum_;
  // Eq. (5) with the corrected kernel gradient, when the scene asks for it.
  TermList<D, PressureCorrected<D>, ArtificialViscosity<D>> corrected_;
  bool corrects_;
  double corrected_from_;
  // Pairs of the force pass (or of the correction pass), replayed by the
  // passes after it; sized from the kernel (the constructor), then from the
  // pairs each recording found.
  NeighbourList<D> list_;
  // The step's wall images (walls.model = "ghosts").
  WallImages images_;
};

/// The baseline: cubic spline, eq. (7) with Cleary's viscosity (8) and
/// continuity (9) in one fused pass, and the leap-frog (integrators.hpp).
/// Shepard smoothing resets rho^{n-1/2} to the smoothed rho^n.
class ConventionalScheme final : public Scheme {
 public:
  explicit ConventionalScheme(const Scene& s)
      : kernel_{s.h()},
        momentum_{{PressureSymmetric<D>{},
                   ArtificialViscosity<D>{s.scheme.beta_av, s.h(), s.scheme.eta2_over_h2 * s.h() * s.h()},
                   LaminarViscosity<D>{s.scheme.xi, s.scheme.viscosity, s.scheme.eta2_over_h2 * s.h() * s.h()},
                   Continuity<D>{}}} {}
  const char* name() const override { return "conventional"; }
  const char* kernel_name() const override { return "cubic-spline"; }
  const char* integrator_name() const override { return LeapFrog::name; }
  double support() const override { return kernel_.support(); }

  void step(StepContext& ctx) override {
    PS& ps = ctx.state.particles;
    if (shepard_due(ctx)) {
      shepard(ctx, kernel_);
      auto rho = ps.rho(), rhoh = ps.rho_half();
      for_owned(ctx, [&](std::size_t i) { rhoh[i] = rho[i]; });
    }
    System sys{*this, ctx};
    LeapFrog::step(sys, ctx.dt, ctx.state.step == 0);
  }

 private:
  /// The steps the leap-frog composes, on this scheme's fused pass.
  struct System {
    ConventionalScheme& scheme;
    StepContext& ctx;
    PS& ps = ctx.state.particles;
    void rates() {
      ForceStore force(ctx);
      auto drho = ps.drho();
      auto store = [&](std::size_t a, const Accumulator<D>& acc) {
        // The images see the fused pass's terms without the diffusion.
        const Accumulator<D> all = with_ghosts(ctx, scheme.kernel_, scheme.momentum_, a, acc);
        force(a, all);
        drho[a] = all.drho;
      };
      const auto& [pr, av, lv, co] = scheme.momentum_.terms;
      with_diffusion(
          ctx, scheme.kernel_, [&](const auto& terms) { run_pass(ctx, scheme.kernel_, terms, store); }, pr, av, lv, co);
    }
    void start_half() {
      auto vx = ps.v(0), vy = ps.v(1), hx = ps.v_half(0), hy = ps.v_half(1), rho = ps.rho(), rhoh = ps.rho_half();
      for_owned(ctx, [&](std::size_t i) {
        hx[i] = vx[i];
        hy[i] = vy[i];
        rhoh[i] = rho[i];
      });
    }
    void kick_half(double k) {
      auto hx = ps.v_half(0), hy = ps.v_half(1), rhoh = ps.rho_half(), ax = ps.acc(0), ay = ps.acc(1);
      auto drho = ps.drho();
      for_owned(ctx, [&](std::size_t i) {
        hx[i] += k * ax[i];
        hy[i] += k * ay[i];
        rhoh[i] += k * drho[i];
      });
    }
    void drift_half(double dt) {
      auto x = ps.x(0), y = ps.x(1), hx = ps.v_half(0), hy = ps.v_half(1);
      for_owned(ctx, [&](std::size_t i) {
        x[i] += dt * hx[i];
        y[i] += dt * hy[i];
      });
    }
    void estimate(double h) {
      auto vx = ps.v(0), vy = ps.v(1), hx = ps.v_half(0), hy = ps.v_half(1), ax = ps.acc(0), ay = ps.acc(1);
      auto rho = ps.rho(), rhoh = ps.rho_half(), drho = ps.drho();
      for_owned(ctx, [&](std::size_t i) {
        vx[i] = hx[i] + h * ax[i];
        vy[i] = hy[i] + h * ay[i];
        rho[i] = rhoh[i] + h * drho[i];
      });
      equation_of_state(ctx);
    }
  };

  CubicSpline<D> kernel_;
  TermList<D, PressureSymmetric<D>, ArtificialViscosity<D>, LaminarViscosity<D>, Continuity<D>> momentum_;
};

}  // namespace

std::unique_ptr<Scheme> make_scheme(const Scene& scene) {
  switch (scene.scheme.name) {
    case SchemeKind::improved:
    case SchemeKind::delta_plus:
      return std::make_unique<ImprovedScheme>(scene);
    case SchemeKind::conventional:
      return std::make_unique<ConventionalScheme>(scene);
  }
  throw std::logic_error("make_scheme: unknown scheme");
}

}  // namespace reefsph
