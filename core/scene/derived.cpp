/// \file derived.cpp
/// Values the scene derives from its keys: the time step of eq. (11), the
/// step counts, and the sound speed of fluid.c0 = "auto".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/scene/scene.hpp"
#include "core/waves/waves.hpp"

namespace reefsph {

double Scene::dt() const {
  const double h_ = h();
  const double sound = h_ / fluid.c0;
  const double grav = fluid.g > 0.0 ? std::sqrt(h_ / fluid.g) : sound;
  return time.dt_factor * std::min(sound, grav);
}

long Scene::steps() const { return static_cast<long>(std::ceil(time.end / dt() - 1e-9)); }

long Scene::settle_steps() const { return settle.enabled ? std::lround(settle.time / dt()) : 0L; }

/// fluid.c0 = "auto" (FluidParams::keys() says what it is): the larger of
/// ten times the fastest flow and k sqrt(g D) over the deepest water D. The
/// second bounds the hydrostatic compression g D / c0^2 (1 / k^2): in a still
/// tank the pressure reads high by about twice that with particles.mass =
/// "rho0" (perf/waves.md: 1.2% at 60 s with c0 = 22 m/s in 0.25 m of water,
/// 1.0% with 31 m/s), so k = 30 there; with "initial-density" by half of it,
/// the compressed column's own extra weight, and at k = 15 the tank holds
/// every target for a minute, no worse than at k = 20 (0.67% and 0.77% in the
/// lower half at 60 s: shifting's slow drift, not c0, sets that;
/// perf/still-water.md).
void resolve_auto_c0(Scene& sc) {
  // Over the water regions: H, the largest height of water over a region's
  // bottom at its still level (a dam break's fall), and D, the deepest water
  // from bottom to the highest of the still level and the polygon's top.
  double H = 0.0, D = 0.0;
  for (const auto& w : sc.water) {
    double bottom = std::numeric_limits<double>::infinity(), top = w.surface;
    for (const auto& q : w.polygon) {
      bottom = std::min(bottom, q.y());
      top = std::max(top, q.y());
    }
    H = std::max(H, w.surface - bottom);
    D = std::max(D, top - bottom);
  }
  std::ostringstream flow;
  double U = 0.0;
  if (sc.wave.enabled) {
    const double omega = 2.0 * std::numbers::pi / sc.wave.period;
    const double K = wave_number(omega, sc.wave.depth, sc.fluid.g);
    const double celerity = omega / K;
    const double orbital = 0.5 * sc.wave.height * omega / std::tanh(K * sc.wave.depth);
    U = std::max(celerity, orbital);
    flow << "10 x " << (celerity >= orbital ? "the linear celerity " : "the orbital speed at the crest ") << U
         << " m/s (T = " << sc.wave.period << " s, depth " << sc.wave.depth << " m, H = " << sc.wave.height << " m)";
  } else {
    U = std::sqrt(2.0 * sc.fluid.g * H);
    flow << "10 x sqrt(2 g H) = 10 x " << U << " m/s (H = " << H << " m, the water's height)";
  }
  const int k = sc.particles.mass == ParticleMass::initial_density ? 15 : 30;
  const double hydrostatic = k * std::sqrt(sc.fluid.g * D);
  sc.fluid.c0 = std::max(10.0 * U, hydrostatic);
  if (!(sc.fluid.c0 > 0.0))
    throw InputError(sc.source +
                     ": fluid.c0 = \"auto\" finds no flow speed in this scene (no wave, no water height or no "
                     "gravity): give c0 as a number");
  std::ostringstream basis;
  char compression[16];
  std::snprintf(compression, sizeof compression, "%.2f%%", 100.0 / (k * k));
  basis << "the larger of " << flow.str() << " and " << k << " sqrt(g D) = " << hydrostatic << " m/s (D = " << D
        << " m, the deepest water: hydrostatic compression g D / c0^2 of " << compression << ")";
  sc.fluid.c0_basis = basis.str();
}

void resolve_auto_dt_factor(Scene& sc) {
  // The stability map's dam break (a/dp = 20 to the run-up, t = 0.6 s): the
  // largest factor each scheme survives on each integrator, and the standing
  // wave's loss per period against the factor (delta-plus: 0.99 / 0.95 /
  // 1.11 / 1.17% at 0.1 / 0.2 / 0.3 / 0.4), both in perf/accuracy. The
  // leap-frog carries the improved and delta-plus schemes about half as far
  // as symplectic Euler (0.2125 and 0.4375 against 0.775 and 0.875), so its
  // factors are its own, 2.5 times or more below those.
  const bool leap_frog = sc.scheme.integrator == IntegratorKind::leap_frog;
  switch (sc.scheme.name) {
    case SchemeKind::conventional:
      sc.time.dt_factor = 0.1;
      sc.time.dt_factor_basis = "the conventional scheme's leap-frog survives 0.25 in the dam break: 0.1 (eq. 11)";
      break;
    case SchemeKind::improved:
      sc.time.dt_factor = leap_frog ? 0.08 : 0.2;
      sc.time.dt_factor_basis =
          leap_frog ? "the improved scheme on the leap-frog survives 0.2125 in the dam break (0.775 on symplectic "
                      "Euler): 0.08"
                    : "the improved scheme survives 0.775 in the dam break, and a standing wave decays alike at 0.1 "
                      "and 0.2: 0.2";
      break;
    case SchemeKind::delta_plus:
      sc.time.dt_factor = leap_frog ? 0.175 : 0.2;
      sc.time.dt_factor_basis =
          leap_frog ? "delta-plus on the leap-frog survives 0.4375 in the dam break (0.875 on symplectic Euler): "
                      "0.175"
                    : "delta-plus survives 0.875 in the dam break, waves 0.35 but not 0.4; a standing wave loses "
                      "0.95% per period at 0.2, 1.11% at 0.3: 0.2";
      break;
  }
}

}  // namespace reefsph
