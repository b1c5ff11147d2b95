// A progressive wave on a flat bed (tests/scenes/flat-flume.toml: H = 0.04 m,
// T = 0.85 s, K depth = 1.0, H/dp = 8, h = 1.5 dp), run once per scheme as
// CTest fixtures (`reefsph run` of the scene, as a user would run it); these
// tests read the waves.json the runs wrote.
//
// Measured on 2026-12-12 (perf/README.md, "Flat-bed flume at H/dp = 8"):
// improved W2 0.0386 m (-3.5%), loss W2 -> G2 13.2%; conventional W2
// 0.0389 m (-2.7%, waves scattered from 0.036 to 0.042 m), loss 21.7%;
// damping zone Kr = 0.007. With the paper's h = 1.25 dp neither the 5% at W2
// nor the ordering of the schemes holds (W2 -9.5%, losses 21% and 12%).
// Delta-plus (the wave scenes' scheme, h = 2 dp) runs the same scene at
// H/dp = 5.1 (dp = 7.78 mm); measured on 2026-12-15: W2 0.0402 m (+0.5%),
// loss W2 -> G2 2.7%, Kr 0.033, period at W2 0.853 s. Over ten wavelengths
// of a long flume at this H/dp it loses 1.67% per wavelength and the paper's
// improved scheme 10.1% (perf/waves.md, "Long flume").
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/waves/waves.hpp"

namespace {

nlohmann::json waves(const std::string& scheme) {
  const auto file = std::filesystem::path(REEFSPH_FLUME_RUNS) / scheme / "waves.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("no " + file.string() + ": the flat_flume_" + scheme + " fixture did not run");
  return nlohmann::json::parse(in);
}

double mean(const nlohmann::json& w, const std::string& gauge, const char* what, int min_waves) {
  const auto& g = w.at("gauges").at(gauge);
  // Enough waves after the ramp has reached the gauge that a start-up
  // transient cannot pass for the steady wave.
  EXPECT_GE(g.at("waves").get<int>(), min_waves) << gauge;
  return g.at(what).get<double>();
}

/// The second harmonic's height 2|a2| at every gauge of the array (x=...),
/// over Stokes' bound one for the target wave.
std::vector<double> second_harmonic_over_stokes(const nlohmann::json& w) {
  const auto& t = w.at("target");
  const double bound =
      2.0 * reefsph::bound_harmonic_amplitude(t.at("height").get<double>(), t.at("wave_number").get<double>(),
                                              t.at("depth").get<double>());
  std::vector<double> r;
  for (const auto& [name, g] : w.at("gauges").items())
    if (name.rfind("x=", 0) == 0 && g.contains("harmonic_heights"))
      r.push_back(g.at("harmonic_heights").at(1).get<double>() / bound);
  return r;
}

}  // namespace

TEST(FlatFlume, SecondOrderPaddleMakesNoFreeSecondHarmonic) {
  // A linear piston makes, beside the wave's bound second harmonic (Stokes:
  // 2 a2 = 7.7 mm for this wave), a free one of about the same size that
  // travels slower, so the two beat over 0.8 m: the second harmonic the
  // gauges read swings from near zero at the paddle to twice the bound one
  // and back (measured on 2026-12-22 along the array from 0.1 to 1.55 m:
  // 0.61 to 1.43 times Stokes' with the first-order paddle). Madsen's
  // second-order paddle motion cancels the free harmonic: measured 0.88 to
  // 1.05 times Stokes'. Bounds: within 20% of Stokes with the second-order
  // paddle (Madsen's theory neglects the evanescent modes, which at kh = 1
  // leave a free residue of some percent, and at H/dp = 5 the scheme's own
  // dissipation takes a few more), a swing past 1.6 between the largest and
  // the smallest reading with the first-order one (measured 2.3; 1.2 with
  // the second order). Here most of the free harmonic is the absorption's:
  // with the bound harmonic left out of the target eta_D, the absorbing law
  // answers it as a reflected wave and radiates a free one (measured 0.62
  // to 1.37 times Stokes': fails); Madsen's own motion is 1.3% of the stroke
  // at kh = 1.02, so its sign is held by the unit test
  // WaveMaker.SecondOrderPaddleAddsMadsensMotionAndTheBoundHarmonic (with it
  // reversed this flume read 0.82 to 1.10, inside the bound).
  const auto second = second_harmonic_over_stokes(waves("second-order"));
  const auto first = second_harmonic_over_stokes(waves("delta-plus"));
  ASSERT_GE(second.size(), 25u);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < second.size(); ++i) EXPECT_NEAR(second[i], 1.0, 0.2) << "array gauge " << i;
  const auto [lo1, hi1] = std::minmax_element(first.begin(), first.end());
  RecordProperty("first_order_swing", std::to_string(*hi1 / *lo1));
  EXPECT_GT(*hi1 / *lo1, 1.6);
  // The wave itself: W2's height within the 3% of the delta-plus run above.
  const auto w = waves("second-order");
  EXPECT_EQ(w.at("target").at("generation").get<std::string>(), "second-order");
  EXPECT_NEAR(mean(w, "W2", "mean_height", 3) / w.at("target").at("height").get<double>(), 1.0, 0.03);
}

TEST(FlatFlume, ImprovedSchemeGeneratesTargetHeightAtW2) {
  // The bound: within 5% of the target at H/dp >= 8, after the ramp
  // (three waves at W2, 2.86 depths from the paddle as in the reef tank).
  const auto w = waves("improved");
  const double target = w.at("target").at("height").get<double>();
  EXPECT_GE(target / 0.005, 8.0);  // H/dp of the scene
  const double h_w2 = mean(w, "W2", "mean_height", 3);
  RecordProperty("W2_over_target", std::to_string(h_w2 / target));
  EXPECT_NEAR(h_w2 / target, 1.0, 0.05);
}

TEST(FlatFlume, ConventionalSchemeLosesMoreHeightAlongTheBed) {
  // Loss from W2 to G2, one wavelength further, measured for each scheme.
  // The paper's claim is asserted as measured: no margin is assumed. The
  // difference measured (8.5 points) is over twice the wave-to-wave scatter
  // of the improved run's means (about 2%).
  const auto imp = waves("improved"), conv = waves("conventional");
  const double loss_imp = 1.0 - mean(imp, "G2", "mean_height", 2) / mean(imp, "W2", "mean_height", 3);
  const double loss_conv = 1.0 - mean(conv, "G2", "mean_height", 2) / mean(conv, "W2", "mean_height", 3);
  RecordProperty("loss_per_wavelength_improved", std::to_string(loss_imp));
  RecordProperty("loss_per_wavelength_conventional", std::to_string(loss_conv));
  EXPECT_GT(loss_imp, 0.0) << "a progressive wave cannot grow along a flat bed";
  EXPECT_GT(loss_conv, loss_imp);
}

TEST(FlatFlume, DampingZoneReflectsLittle) {
  // Two-gauge separation (W2, G1 a quarter wavelength apart) of the improved
  // run: measured Kr = 0.007. 0.05 is what a wave-absorbing end is usually
  // asked to reach; the loss between the two gauges (about 2%) biases the
  // separation by about that much, so a working absorber reads below it.
  const auto w = waves("improved");
  const auto& r = w.at("reflection");
  ASSERT_TRUE(r.contains("coefficient")) << r.dump();
  RecordProperty("reflection_coefficient", std::to_string(r.at("coefficient").get<double>()));
  EXPECT_LT(r.at("coefficient").get<double>(), 0.05);
  EXPECT_GT(r.at("incident_height").get<double>(), 0.5 * w.at("target").at("height").get<double>());
}

TEST(FlatFlume, WavePeriodIsThePaddles) {
  // The zero up-crossing period at W2 and G1 (three waves each) against the
  // paddle's: the gauges sample every 0.01 s, so one period of 0.85 s is read
  // to about 1%; 2% leaves room for the crossings' jitter in the noise.
  for (const std::string scheme : {"improved", "conventional"}) {
    const auto w = waves(scheme);
    const double period = w.at("target").at("period").get<double>();
    for (const std::string g : {"W2", "G1"})
      EXPECT_NEAR(mean(w, g, "mean_period", 3) / period, 1.0, 0.02) << scheme << " " << g;
  }
}

TEST(FlatFlume, DeltaPlusGeneratesTargetHeightAtW2) {
  // The wave-accuracy issue's bound for the incident wave of the reef tank
  // (W2 within 3% of the target), here at H/dp = 5.1; measured +0.5%.
  const auto w = waves("delta-plus");
  const double target = w.at("target").at("height").get<double>();
  const double h_w2 = mean(w, "W2", "mean_height", 3);
  RecordProperty("W2_over_target", std::to_string(h_w2 / target));
  EXPECT_NEAR(h_w2 / target, 1.0, 0.03);
  EXPECT_NEAR(mean(w, "W2", "mean_period", 3) / w.at("target").at("period").get<double>(), 1.0, 0.02);
}

TEST(FlatFlume, DeltaPlusKeepsTheWaveOverAWavelength) {
  // Loss W2 -> G2 at H/dp = 5.1: measured 2.7% here and 1.67% per
  // wavelength fitted over ten wavelengths; the paper's improved scheme
  // loses 15% over this wavelength at H/dp = 5 (perf/waves.md). One
  // wavelength and two waves at G2 read the loss to about +-3% (the piston's
  // free second harmonic beats over about one wavelength, and the reflection,
  // Kr 0.03, moves heights by 3% along the flume), so the bound is 6%: a
  // regression to a third of the paper's loss fails it, the scatter does not.
  const auto w = waves("delta-plus");
  const double loss = 1.0 - mean(w, "G2", "mean_height", 2) / mean(w, "W2", "mean_height", 3);
  RecordProperty("loss_per_wavelength_delta_plus", std::to_string(loss));
  EXPECT_LT(loss, 0.06);
  EXPECT_GT(loss, -0.03) << "a progressive wave cannot grow along a flat bed beyond the reading's scatter";
  const auto& r = w.at("reflection");
  ASSERT_TRUE(r.contains("coefficient")) << r.dump();
  EXPECT_LT(r.at("coefficient").get<double>(), 0.05);
}

TEST(FlatFlume, SinglePrecisionPairsCarryTheWaveAsDouble) {
  // Delta-plus's run (its pair terms in float, the default) against the same
  // run in double: the float rounding (about 1e-6 of
  // each pair's share) makes another realisation of the same flow, not
  // another wave. Measured (2026-12-24): the first harmonic within 0.53% of
  // the double run's at every gauge of the array (mean +0.06%), zero
  // up-crossing heights of two or three waves within 1.3%, the loss W2 -> G2
  // 4.74% against 4.81%. Bounds: the first harmonic within 2% everywhere (a
  // margin of four; a staged column wrong or a neighbour lost changes the
  // wave by far more) and the double run's own bound on the loss.
  const auto d = waves("double"), s = waves("delta-plus");
  int compared = 0;
  for (const auto& [name, g] : d.at("gauges").items()) {
    if (!g.contains("harmonic_heights")) continue;
    const auto& gs = s.at("gauges").at(name);
    ASSERT_TRUE(gs.contains("harmonic_heights")) << name;
    const double hd = g.at("harmonic_heights").at(0).get<double>(), hs = gs.at("harmonic_heights").at(0).get<double>();
    EXPECT_NEAR(hs / hd, 1.0, 0.02) << name;
    ++compared;
  }
  EXPECT_GE(compared, 25);
  const double loss = 1.0 - mean(s, "G2", "mean_height", 2) / mean(s, "W2", "mean_height", 3);
  RecordProperty("loss_per_wavelength_single", std::to_string(loss));
  EXPECT_LT(loss, 0.06);
  EXPECT_GT(loss, -0.03);
}
