// Hydrostatic tank, improved scheme, the built-in `hydrostatic` scene as it
// is (0.25 m of still water in a 0.5 m tank, 40 particles over the depth,
// c0 = 50 m/s, the default wall layer d = dp/2 and beta = 1, Shepard every 20
// steps).
//
// How long: 3.0 s, i.e. 600 acoustic crossings of the depth (H/c0 = 5 ms) and
// 3.6 periods of the tank's first sloshing mode (0.84 s), which the start-up
// transient excites. The pressures are averaged over 11 samples in
// [2.5 s, 3.0 s], more than half a sloshing period, so the remaining ringing
// (about +-1% in the interior at 2.5 s) averages out instead of deciding the
// result. Longer runs of the paper's method do not hold these bounds: the bed
// pressure drifts down by about 1% per second after 2 s, and at 4.15 s the
// compacting lattice sets off a +-9% sloshing (perf/README.md, "Hydrostatic
// tank"). This test checks the settled state the issue asks for, at 3 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "sim_support.hpp"

using namespace reefsph;
using namespace reefsph::testing;

namespace {

struct Sample {
  double t, lower, bed, side, level, ke;
};

}  // namespace

TEST(Hydrostatic, ImprovedSchemeHoldsStillWater) {
  const Scene sc = builtin("hydrostatic");
  const double dp = sc.particles.dp, H = sc.water[0].surface, L = 0.5, h = sc.h();
  const double rho0 = sc.fluid.rho0, g = sc.fluid.g;
  ASSERT_GE(H / dp, 40.0);
  SerialDomain dom;
  Simulation sim(sc, dom, Threading::openmp);
  const std::size_t n0 = sim.state().particles.owned();
  const std::size_t per_row = static_cast<std::size_t>(std::lround(L / dp));

  auto sample = [&]() {
    const auto& ps = sim.state().particles;
    // Pressure against rho0 g (H - y) at the particles' depths, summed over
    // three groups: the lower half away from the side walls, the bed layer
    // away from the side walls, and the strips within 2h of a side wall.
    double p_in = 0, ph_in = 0, p_bed = 0, ph_bed = 0, p_side = 0, ph_side = 0;
    std::vector<double> ys(ps.x(1).begin(), ps.x(1).begin() + static_cast<long>(ps.owned()));
    for (std::size_t i = 0; i < ps.owned(); ++i) {
      const double x = ps.x(0)[i], y = ps.x(1)[i], p = ps.p()[i], ph = rho0 * g * (H - y);
      if (y >= 0.5 * H) continue;
      const bool side = x < 2 * h || x > L - 2 * h;
      if (side) {
        p_side += p;
        ph_side += ph;
      } else {
        p_in += p;
        ph_in += ph;
        if (y < dp) {
          p_bed += p;
          ph_bed += ph;
        }
      }
    }
    // Free-surface level: mean height of the top row of particles.
    std::nth_element(ys.begin(), ys.end() - static_cast<long>(per_row), ys.end());
    const double level =
        std::accumulate(ys.end() - static_cast<long>(per_row), ys.end(), 0.0) / static_cast<double>(per_row);
    return Sample{sim.state().time,
                  p_in / ph_in - 1,
                  p_bed / ph_bed - 1,
                  p_side / ph_side - 1,
                  level,
                  sim.diagnostics().kinetic_energy};
  };

  std::vector<Sample> samples{sample()};
  const double t_end = 3.0, every = 0.05;
  double next = every;
  while (sim.state().time < t_end - 0.5 * sim.dt()) {
    sim.step();  // throws InstabilityError if a particle crosses a wall
    if (sim.state().time >= next - 0.5 * sim.dt()) {
      samples.push_back(sample());
      next += every;
    }
  }
  ASSERT_EQ(sim.state().particles.owned(), n0);

  double lower = 0, bed = 0, side = 0, n = 0, ke_late = 0, ke_early = 0;
  for (const auto& s : samples) {
    if (s.t >= 2.5 - 1e-9) {
      lower += s.lower;
      bed += s.bed;
      side += s.side;
      ke_late = std::max(ke_late, s.ke);
      n += 1;
    }
    if (s.t <= 1.0) ke_early = std::max(ke_early, s.ke);
    // The free surface stays within dp/2 of where it started.
    EXPECT_NEAR(s.level, samples.front().level, 0.5 * dp) << "t = " << s.t;
  }
  lower /= n;
  bed /= n;
  side /= n;
  RecordProperty("lower_half_error", std::to_string(lower));
  RecordProperty("bed_layer_error", std::to_string(bed));
  RecordProperty("side_strip_error", std::to_string(side));
  // Measured (this scene, averaged over 2.5-3.0 s): lower half +1.51%, bed
  // layer -0.62%, side strips +9.5%. The side strips lie within one kernel
  // support of a vertical wall, where the kernel is cut off and the pressure
  // term pushes particles into the layer (docs/design.md, section 1); they are bounded
  // separately, at 15%: above the +9.5% this wall model gives, well below the
  // +25% and more of a wall layer that fails (the start-up transient's peak).
  EXPECT_LT(std::abs(lower), 0.02);
  EXPECT_LT(std::abs(bed), 0.05);
  EXPECT_LT(std::abs(side), 0.15);
  // Kinetic energy decays: the start-up transient peaks in the first second;
  // what is left after 2.5 s is below half of that peak (measured: a fifth).
  EXPECT_LT(ke_late, 0.5 * ke_early);
}

// particles.mass: still water on the lattice, compressed by its own weight
// (rho = rho0 + rho0 g (H - y) / c0^2, compression eps = g (H - y) / c0^2),
// is held up by the SPH pressure gradient only as well as the particles'
// volumes m / rho match the lattice's dp^2. Momentum (5) over a regular
// lattice with p linear in y gives, to first order in eps (a lattice sum
// for each of sum dp^2 grad W = 0 and sum dp^2 f_b grad W = grad f):
// - m = rho0 dp^2: a_y = g ((rho0 / rho)^2 (1 - 2 eps) - 1) = -4 g eps;
// - m = rho dp^2: a_y = g (rho0 / rho - 1) = -g eps, what is left being the
//   linear initial pressure's own departure from the compressible profile.
// The first step's accelerations of the interior particles (more than one
// support from the walls and the surface) are compared with these, at c0 =
// 8 m/s (eps = 3.8% at the bed) so that the difference stands well above the
// lattice-sum error of h = 2.5 dp (M_yy = 1.000); the bound of +-0.5 g eps is
// half the gap to the next candidate (-2 g eps, a single missing factor).
TEST(Hydrostatic, InitialDensityMassBalancesTheCompressedColumn) {
  for (const char* mass : {"rho0", "initial-density"}) {
    const Scene sc = builtin("hydrostatic", {"scheme.name=delta-plus", "particles.dp=0.0125", "particles.h_over_dp=2.5",
                                             "fluid.c0=8", std::string("particles.mass=") + mass});
    const double H = sc.water[0].surface, L = 0.5, s = 2 * sc.h(), g = sc.fluid.g, c2 = sc.fluid.c0 * sc.fluid.c0;
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::serial);
    // The accelerations are those of r^0, where the particles started (by id:
    // the step may reorder them).
    std::map<std::uint64_t, Vec2> start;
    {
      const auto& ps0 = sim.state().particles;
      for (std::size_t i = 0; i < ps0.owned(); ++i) start[ps0.id()[i]] = Vec2(ps0.x(0)[i], ps0.x(1)[i]);
    }
    sim.step();
    const auto& ps = sim.state().particles;
    double ratio = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < ps.owned(); ++i) {
      const Vec2 r = start.at(ps.id()[i]);
      if (r.x() < s || r.x() > L - s || r.y() < s || r.y() > H - s) continue;
      ratio += ps.value(ParticleSet<2>::kAcc + 1, i) / (g * g * (H - r.y()) / c2);
      ++n;
    }
    ASSERT_GT(n, 100);
    ratio /= n;
    RecordProperty(std::string("ay_over_g_eps_") + mass, std::to_string(ratio));
    EXPECT_NEAR(ratio, std::string(mass) == "rho0" ? -4.0 : -1.0, 0.5) << mass;
  }
}
