/// \file conventional_scheme.cpp
/// The "conventional" scheme (cubic spline, eq. (7)+(8), leap-frog), built
/// from the pair terms of pair_terms.hpp and the passes of scheme_passes.hpp.
#include "core/physics/integrators.hpp"
#include "core/physics/scheme_passes.hpp"

namespace reefsph::passes {

namespace {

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
  bool carries_half_step() const override { return true; }
  double support() const override { return kernel_.support(); }

  void step(StepContext& ctx) override {
    if (shepard_due(ctx)) {
      shepard(ctx, kernel_);
      LeapFrogSteps{ctx}.reset_half_density();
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
      const RateColumn drho = ps.rate(PS::kDrho);
      auto store = [&](std::size_t a, const Accumulator<D>& acc) {
        // The images see the fused pass's terms without the diffusion.
        const Accumulator<D> all = with_ghosts(ctx, scheme.kernel_, scheme.momentum_, a, acc);
        force(a, all);
        drho.set(a, all.drho);
      };
      const auto& [pr, av, lv, co] = scheme.momentum_.terms;
      with_diffusion(
          ctx, scheme.kernel_,
          [&](const auto& terms) {
            run_rates_pass(ctx, field_view(ctx.state.particles), scheme.kernel_, terms, store);
          },
          pr, av, lv, co);
    }
    void start_half() { LeapFrogSteps{ctx}.start_half(); }
    void kick_half(double k) { LeapFrogSteps{ctx}.kick_half(k); }
    void drift_half(double dt) { LeapFrogSteps{ctx}.drift_half(dt); }
    void estimate(double h) { LeapFrogSteps{ctx}.estimate(h); }
  };

  CubicSpline<D> kernel_;
  TermList<D, PressureSymmetric<D>, ArtificialViscosity<D>, LaminarViscosity<D>, Continuity<D>> momentum_;
};

}  // namespace

std::unique_ptr<Scheme> make_conventional(const Scene& s) { return std::make_unique<ConventionalScheme>(s); }

}  // namespace reefsph::passes
