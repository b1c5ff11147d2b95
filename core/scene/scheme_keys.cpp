/// \file scheme_keys.cpp
/// The [scheme] key table: the method and each of its options (one
/// declaration per key: default, range, unit, help). Checks across sections
/// are in scene.cpp.
#include "core/scene/scene.hpp"

namespace reefsph {

namespace {
const Range kPositive = Range::positive();
const Range kNonNegative = Range::non_negative();
}  // namespace

const std::vector<Key<SchemeParams>>& SchemeParams::keys() {
  using P = SchemeParams;
  static const std::vector<Key<P>> k{
      choice<P>("name", &P::name, SchemeKind::improved, "the scheme:"),
      // Shepard smoothing: every 20 steps in the improved scheme (the
      // paper's sec. 2.2), off by default in the conventional one.
      integer<P>("shepard_interval", &P::shepard_interval,
                 Default<long, P>::derived("`20` (improved), `0` (conventional, delta-plus)",
                                           [](const P& p) { return p.name == SchemeKind::improved ? 20L : 0L; }),
                 kNonNegative, "steps between Shepard density smoothings, eq. (12); 0 = off"),
      choice<P>("shepard_correction", &P::shepard_correction, ShepardCorrection::none,
                "what Shepard smoothing averages:"),
      number<P>("beta_av", &P::beta_av, 0.1, kNonNegative, "",
                "artificial viscosity beta_av, Pi = beta_av phi^2 / rho_ab for approaching pairs, eq. (5)-(7)"),
      number<P>("eta2_over_h2", &P::eta2_over_h2, 0.01, kPositive, "", "softening eta^2 / h^2 in eq. (6) and (8)"),
      number<P>("viscosity", &P::viscosity, 1.0e-3, kNonNegative, "Pa s",
                "dynamic viscosity mu of Cleary's laminar term, eq. (8); conventional scheme only"),
      number<P>("xi", &P::xi, 4.96333, kNonNegative, "", "Cleary's xi, eq. (8); conventional scheme only"),
      choice<P>("density_diffusion", &P::density_diffusion,
                Default<DiffusionKind, P>::derived("`\"antuono\"` (delta-plus), `\"none\"` (the paper's schemes)",
                                                   [](const P& p) {
                                                     return p.name == SchemeKind::delta_plus ? DiffusionKind::antuono
                                                                                             : DiffusionKind::none;
                                                   }),
                "a diffusive term in the continuity equation:"),
      number<P>("diffusion_delta", &P::diffusion_delta, 0.1, Range::between(0.0, 1.0), "",
                "delta of the density diffusion term"),
      choice<P>("shifting", &P::shifting,
                Default<ShiftingKind, P>::derived("`\"lind\"` (delta-plus), `\"none\"` (the paper's schemes)",
                                                  [](const P& p) {
                                                    return p.name == SchemeKind::delta_plus ? ShiftingKind::lind
                                                                                            : ShiftingKind::none;
                                                  }),
                "particle shifting, which keeps the particles evenly spread under shear (applied in the drift; "
                "the improved and delta-plus schemes only):"),
      number<P>("shifting_coefficient", &P::shifting_coefficient,
                Default<double, P>::derived("`2` (lind), `4` (delta-plus)",
                                            [](const P& p) { return p.shifting == ShiftingKind::lind ? 2.0 : 4.0; }),
                kNonNegative, "",
                "A of the shift: Lind's A in [1, 6] (DualSPHysics uses 2); delta-plus's CFL Ma (2h)^2 is 4 h U dt"),
      number<P>("shifting_surface_lambda", &P::shifting_surface_lambda, 0.95, Range::between(0.0, 1.0), "",
                "a particle whose renormalisation matrix has its smallest eigenvalue lambda below this is near the "
                "free surface and shifts only along it, so that the surface does not diffuse (lambda is 1 inside "
                "the fluid, about 0.5 on the surface row and 0.85 on the row below with 2h = 3 dp). With 0.75 the "
                "row below shifted up towards the sparse surface and a standing wave's water rose 0.17 dp in ten "
                "periods; 0.95 cuts that three times (perf/waves.md)"),
      number<P>("shifting_max_over_dp", &P::shifting_max_over_dp, 0.05, kPositive, "",
                "largest shift of one step, in dp (a guard; the shift is about 1e-3 dp per step in a wave)"),
      choice<P>("gradient_correction", &P::gradient_correction, GradientCorrection::none,
                "kernel gradient correction in the pressure term of eq. (5) and in continuity (9) (symplectic Euler "
                "only; an experiment: in the H/dp = 8 standing wave it made the run unstable, perf/waves.md, and "
                "delta-plus does not use it):"),
      number<P>("gradient_correction_depth", &P::gradient_correction_depth, 0.0, kNonNegative, "m",
                "with `gradient_correction = \"surface\"`: how far below the still-water level (the highest "
                "`surface` of the [[water]] regions) particles are corrected; required there. A linear wave's "
                "kinetic energy falls as exp(-2 k z) with depth z: half a wavelength holds 99.8% of it"),
      // After gradient_correction, which delta-plus's default depends on.
      choice<P>("integrator", &P::integrator,
                Default<IntegratorKind, P>::derived(
                    "`\"symplectic-euler\"` (improved, the paper's), `\"leap-frog\"` (conventional, the paper's; "
                    "delta-plus, unless `gradient_correction` is set)",
                    [](const P& p) {
                      switch (p.name) {
                        case SchemeKind::improved:
                          return IntegratorKind::symplectic_euler;
                        case SchemeKind::delta_plus:
                          return p.gradient_correction == GradientCorrection::none ? IntegratorKind::leap_frog
                                                                                   : IntegratorKind::symplectic_euler;
                        case SchemeKind::conventional:
                          break;
                      }
                      return IntegratorKind::leap_frog;
                    }),
                "the time integrator (core/physics/integrators.hpp); the conventional scheme takes only "
                "\"leap-frog\":"),
      // After integrator, which its default depends on. Delta-plus's single
      // precision carried the waves as double did, within the scatter of
      // runs that should agree: standing wave, flat flume over ten
      // wavelengths, still tank for 60 s, reef tank A4 at dp = 10 and 5 mm
      // (perf/accuracy/README.md); the paper's schemes keep double.
      choice<P>("pair_precision", &P::pair_precision,
                Default<PairPrecision, P>::derived(
                    "`\"single\"` (delta-plus with the leap-frog), `\"double\"` (the paper's schemes; "
                    "delta-plus with symplectic Euler)",
                    [](const P& p) {
                      return p.name == SchemeKind::delta_plus && p.integrator == IntegratorKind::leap_frog
                                 ? PairPrecision::single
                                 : PairPrecision::double_;
                    }),
                "the precision of the pair terms (`\"single\"` needs `integrator = \"leap-frog\"`):"),
  };
  return k;
}

}  // namespace reefsph
