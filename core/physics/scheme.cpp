/// \file scheme.cpp
/// The "improved" scheme (Wendland C2, eq. (5), symplectic Euler, sec. 2.2)
/// and its "delta-plus" options, built from the pair terms of pair_terms.hpp
/// and the passes of scheme_passes.hpp; make_scheme() for every scheme.
#include "core/physics/scheme.hpp"

#include <cmath>
#include <limits>

#include "core/physics/integrators.hpp"
#include "core/physics/scheme_passes.hpp"

namespace reefsph {

namespace {

using namespace passes;

/// The paper's method: Wendland C2, eq. (5), continuity (9) and symplectic
/// Euler (integrators.hpp). Both passes see r^n, so the force pass records
/// its pairs and the continuity pass replays them. With shifting or
/// Antuono's diffusion the force pass also takes the renormalisation sums
/// (both see r^n and rho^n). With the gradient correction a correction pass
/// at r^n comes first and records the pairs; the force and continuity passes
/// replay them with the corrected terms, and the renormalisation pass
/// replays them after the kick. "delta-plus" is this scheme with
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
        leap_frog_(s.scheme.integrator == IntegratorKind::leap_frog),
        fuses_(s.scheme.regularises() && !corrects_),
        corrected_from_(corrected_from(s)),
        // The support's area in particle areas, pi (2h/dp)^2, is a little
        // more than the pairs of a settled lattice (28 against 25 at h =
        // 1.5 dp, 50 against 45 at 2 dp): the first step's recording fits.
        list_(static_cast<int>(std::ceil(3.14159265358979 * 4.0 * s.particles.h_over_dp * s.particles.h_over_dp))) {}
  const char* name() const override { return name_; }
  const char* kernel_name() const override { return "wendland-c2"; }
  const char* integrator_name() const override { return leap_frog_ ? LeapFrog::name : SymplecticEuler::name; }
  bool carries_half_step() const override { return leap_frog_; }
  double support() const override { return kernel_.support(); }

  void step(StepContext& ctx) override {
    if (shepard_due(ctx)) {
      shepard(ctx, kernel_);
      if (leap_frog_) LeapFrogSteps{ctx}.reset_half_density();
    }
    // Every pass of the step sees r^n: the wall images are found once.
    if (ctx.scene.walls.model == WallModel::ghosts && !ctx.walls.empty()) {
      const PS& ps = ctx.state.particles;
      images_.begin_step(ctx.walls, ctx.cells, field_view(ps), ps.owned(), ps.size(), ctx.threading);
      ctx.images = &images_;
    }
    if (leap_frog_) {
      LeapFrogSystem sys{*this, ctx, ctx.state.step == 0};
      LeapFrog::step(sys, ctx.dt, sys.first);
    } else {
      System sys{*this, ctx};
      SymplecticEuler::step(sys, ctx.dt);
    }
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
      } else if (scheme.fuses_) {
        // The renormalisation sums see r^n and rho^n as the force terms do:
        // one pass takes both (the same pairs in the same blocks, so the same
        // sums as two passes). The shift needs |v^{n+1}|, computed here as
        // kick() will compute it.
        const Regulariser<WendlandC2<D>> reg(ctx, scheme.kernel_);
        auto vx = ps.v(0), vy = ps.v(1);
        const double dt = ctx.dt;
        auto store = [&](std::size_t a, const Accumulator<D>& acc) {
          const Vec2 acc_a = force(a, with_ghosts(ctx, scheme.kernel_, scheme.momentum_, a, acc));
          const double ux = vx[a] + dt * acc_a.x(), uy = vy[a] + dt * acc_a.y();
          reg(a, acc, std::sqrt(ux * ux + uy * uy));
        };
        with_shift_sums(ctx, scheme.kernel_, scheme.momentum_,
                        [&](const auto& terms) { recording_pass(ctx, scheme.kernel_, terms, store, list()); });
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
      if (scheme.fuses_)
        refresh_gradient_halo(ctx);  // the force pass took the renormalisation sums
      else if (ctx.scene.scheme.regularises())
        regularise(ctx, scheme.kernel_, list());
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
    void drift(double dt) { drift_by(ctx, dt, ps.v(0), ps.v(1)); }
  };

  /// The steps the leap-frog composes (integrators.hpp): eq. (5) and
  /// continuity (9) with the scene's diffusion in one pass at r^n and the
  /// estimates v^n, rho^n, with the renormalisation sums when the particles
  /// shift or Antuono's diffusion needs the density gradient. Nothing is
  /// recorded: no pass replays the pairs. Antuono's diffusion reads the
  /// neighbours' gradients of the step before (a carried column).
  struct LeapFrogSystem {
    ImprovedScheme& scheme;
    StepContext& ctx;
    bool first;  // the run's first step: v^{-1/2} is v^0 (start_half)
    PS& ps = ctx.state.particles;
    /// One pass of `terms`, the neighbours' density gradients read from the
    /// step before's.
    template <class Terms, class Store>
    void pass(const Terms& terms, Store&& store) {
      FieldView<D> f = field_view(ps);
      if (lagged()) view_gradients(f, ps, PS::kGradLag);
      run_rates_pass(ctx, f, scheme.kernel_, terms, store);
    }
    /// Antuono's diffusion reads the gradients of the step before (the pass
    /// that computes this step's is the one that uses them).
    bool lagged() const { return ctx.scene.scheme.lags_gradient(); }
    /// The run's first step has no step before: its gradients from a pass
    /// of the renormalisation sums at r^0 (as the Regulariser takes them).
    void prime_gradient() {
      const TermList<D, RenormalisationSums<D>> terms{};
      const RateColumn gx = ps.rate(PS::kGradLag), gy = ps.rate(PS::kGradLag + 1);
      run_pass(ctx, scheme.kernel_, terms, [&](std::size_t a, const Accumulator<D>& acc) {
        const Vec2 g = density_gradient(acc, renormalise(acc.M));
        gx.set(a, g.x());
        gy.set(a, g.y());
      });
      static constexpr std::array<int, 2> cols{PS::kGradLag, PS::kGradLag + 1};
      ctx.domain.refresh_halo(ps, cols);
    }
    void rates() {
      if (lagged() && first) prime_gradient();
      ForceStore force(ctx);
      const RateColumn drho = ps.rate(PS::kDrho);
      const auto& [pr, av] = scheme.momentum_.terms;
      // The images take eq. (5) and continuity, not the diffusion (as the
      // symplectic passes and the conventional scheme's fused pass do).
      const TermList<D, PressureEnergyConsistent<D>, ArtificialViscosity<D>, Continuity<D>> imaged{{pr, av, {}}};
      // Returns the acceleration as stored.
      auto rates_of = [&](std::size_t a, const Accumulator<D>& acc) {
        const Accumulator<D> all = with_ghosts(ctx, scheme.kernel_, imaged, a, acc);
        drho.set(a, all.drho);
        return force(a, all);
      };
      if (!ctx.scene.scheme.regularises()) {
        with_diffusion(
            ctx, scheme.kernel_, [&](const auto& terms) { pass(terms, rates_of); }, pr, av, Continuity<D>{});
        return;
      }
      // The shift needs |v^{n+1/2}|, computed here as kick_half() will.
      const Regulariser<WendlandC2<D>> reg(ctx, scheme.kernel_);
      auto vx = first ? ps.v(0) : ps.v_half(0), vy = first ? ps.v(1) : ps.v_half(1);
      const double k = first ? 0.5 * ctx.dt : ctx.dt;
      auto store = [&](std::size_t a, const Accumulator<D>& acc) {
        const Vec2 acc_a = rates_of(a, acc);
        const double ux = vx[a] + k * acc_a.x(), uy = vy[a] + k * acc_a.y();
        reg(a, acc, std::sqrt(ux * ux + uy * uy));
      };
      auto go = [&](const auto& terms) {
        with_shift_sums(ctx, scheme.kernel_, terms, [&](const auto& all) { pass(all, store); });
      };
      with_diffusion(ctx, scheme.kernel_, go, pr, av, Continuity<D>{});
      // This step's gradients (the Regulariser's) are the next step's lagged
      // ones; the halo's come with the next step's halo of carried columns.
      if (lagged())
        for (int d = 0; d < D; ++d) ps.swap_columns(PS::kGradRho + d, PS::kGradLag + d);
    }
    void start_half() { LeapFrogSteps{ctx}.start_half(); }
    void kick_half(double k) { LeapFrogSteps{ctx}.kick_half(k); }
    void drift_half(double dt) { LeapFrogSteps{ctx}.drift_half(dt); }
    void estimate(double h) { LeapFrogSteps{ctx}.estimate(h); }
  };

  /// The correction pass at r^n: each particle's blended corrected-gradient
  /// matrix (regularise.hpp), the identity below the corrected depth; the
  /// halo's matrices refreshed. Records the step's pairs into `list`.
  void correct(StepContext& ctx, NeighbourList<D>* list) {
    PS& ps = ctx.state.particles;
    auto L0 = ps.corr(0), L1 = ps.corr(1), L2 = ps.corr(2);
    const auto y = ps.x(1);
    const TermList<D, RenormalisationSums<D>, ShepardSums<D>> terms{};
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
  // scheme.integrator = "leap-frog": one fused pass a step (LeapFrogSystem).
  bool leap_frog_;
  // Shifting or Antuono's diffusion without the gradient correction: the
  // force pass also takes the renormalisation sums.
  bool fuses_;
  double corrected_from_;
  // Pairs of the force pass (or of the correction pass), replayed by the
  // passes after it; sized from the kernel (the constructor), then from the
  // pairs each recording found.
  NeighbourList<D> list_;
  // The step's wall images (walls.model = "ghosts").
  WallImages images_;
};

}  // namespace

std::unique_ptr<Scheme> make_scheme(const Scene& scene) {
  switch (scene.scheme.name) {
    case SchemeKind::improved:
    case SchemeKind::delta_plus:
      return std::make_unique<ImprovedScheme>(scene);
    case SchemeKind::conventional:
      return passes::make_conventional(scene);
  }
  throw std::logic_error("make_scheme: unknown scheme");
}

}  // namespace reefsph
