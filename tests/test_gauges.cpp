// Wave gauges on still water read zero: the fluid-fraction surface of a
// lattice sits at the top of the particles' volume.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_support.hpp"

using namespace reefsph;
using namespace reefsph::testing;

namespace {

Scene hydrostatic_with_gauges() {
  std::string text = find_builtin("hydrostatic")->toml;
  text += R"toml(
[gauges]
interval = 0.01
[[gauges.point]]
name = "mid"
x = 0.25
[[gauges.point]]
name = "off-lattice"
x = 0.1234
[[gauges.point]]
name = "near-wall"
x = 0.03
)toml";
  Config c = Config::from_string(text, "hydrostatic+gauges");
  return read_scene(c);
}

}  // namespace

TEST(Gauges, StillWaterReadsZero) {
  const Scene sc = hydrostatic_with_gauges();
  const double dp = sc.particles.dp;
  SerialDomain dom;
  Simulation sim(sc, dom, Threading::openmp);
  std::vector<double> eta;
  // On the initial lattice the 1/2 contour of sum V W lies within 0.01 dp of
  // the top of the particles' volume (a lattice-sum property of the Wendland
  // kernel at h = 1.25 dp); dp/4 is the issue's bound and leaves room for the
  // settling below.
  sim.gauge_elevations(eta);
  ASSERT_EQ(eta.size(), 3u);
  for (double e : eta) EXPECT_NEAR(e, 0.0, 0.25 * dp);
  // While the tank settles (0.25 s, 16,000 steps), every gauge stays within
  // dp/4 of still water.
  double worst = 0.0;
  while (sim.state().time < 0.25) {
    sim.step();
    if (sim.state().step % 200 == 0) {
      sim.gauge_elevations(eta);
      for (double e : eta) {
        ASSERT_TRUE(std::isfinite(e));
        worst = std::max(worst, std::abs(e));
      }
    }
  }
  RecordProperty("worst_still_water_reading_over_dp", std::to_string(worst / dp));
  EXPECT_LT(worst, 0.25 * dp);
}

TEST(Gauges, DryLineReadsNaN) {
  const Scene sc = hydrostatic_with_gauges();
  SerialDomain dom;
  Simulation sim(sc, dom, Threading::serial);
  EXPECT_TRUE(std::isnan(sim.elevation_at(-0.2)));  // outside the tank
}
