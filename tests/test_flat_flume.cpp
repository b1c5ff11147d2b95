// A progressive wave on a flat bed (tests/scenes/flat-flume.toml: H = 0.04 m,
// T = 0.85 s, K depth = 1.0, H/dp = 8), run once per scheme as CTest
// fixtures (`reefsph run` of the scene, as a user would run it); these tests
// read the waves.json the runs wrote.
//
// What the flume measures at this resolution (commit of 2026-12-12, see
// perf/README.md "Flat-bed flume at H/dp = 8"): the wave maker's wave reaches
// W2 (0.40 m) 9.5% (improved) and 6.8% (conventional) below the target, and
// the improved scheme loses 21% of the height over the next wavelength
// against 12% for the conventional one. Neither the 5% at W2 nor the
// paper's ordering of the two schemes holds here: the decay is particle noise
// fed by the wave (perf/README.md "Standing wave"). The tests below hold what
// the engine does achieve, so that a change that makes it worse fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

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

}  // namespace

TEST(FlatFlume, DampingZoneReflectsLittle) {
  // Two-gauge separation (W2, G1 a quarter wavelength apart) of the improved
  // run: measured Kr = 0.021. 0.05 is what a wave-absorbing end is usually
  // asked to reach; the loss between the two gauges (about 3%) biases the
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

TEST(FlatFlume, WaveHeightAtW2AndItsLossAlongTheBed) {
  // Regression bounds, each a few percentage points outside what the flume
  // measured (improved: W2 0.905 of the target, loss W2 -> G2 21.3%;
  // conventional: 0.932 and 11.6%); the wave-to-wave scatter of the mean of
  // two or three waves is about 3%.
  struct Bound {
    const char* scheme;
    double min_w2_over_target, max_loss;
  };
  for (const Bound b : {Bound{"improved", 0.87, 0.25}, Bound{"conventional", 0.90, 0.15}}) {
    const auto w = waves(b.scheme);
    const double target = w.at("target").at("height").get<double>();
    const double h_w2 = mean(w, "W2", "mean_height", 3), h_g2 = mean(w, "G2", "mean_height", 2);
    const double loss = 1.0 - h_g2 / h_w2;
    RecordProperty(std::string(b.scheme) + "_W2_over_target", std::to_string(h_w2 / target));
    RecordProperty(std::string(b.scheme) + "_loss_per_wavelength", std::to_string(loss));
    EXPECT_GT(h_w2 / target, b.min_w2_over_target) << b.scheme;
    EXPECT_LT(h_w2 / target, 1.05) << b.scheme;
    EXPECT_LT(loss, b.max_loss) << b.scheme;
    EXPECT_GT(loss, 0.0) << b.scheme << ": a progressive wave cannot grow along a flat bed";
  }
}
