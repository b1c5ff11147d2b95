// The reefsph program: bad scenes exit with code 2 and name the key; a short
// run writes every output file with the documented columns and conserves
// mass exactly.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_support.hpp"

using namespace std::string_literals;

using reefsph::testing::Result;
using reefsph::testing::run;
using reefsph::testing::run_env;
using reefsph::testing::temp_dir;

TEST(Cli, BadScenesExitTwoAndNameTheKey) {
  const auto dir = temp_dir("bad");
  const std::string good = run("show-scene hydrostatic").output;
  ASSERT_NE(good.find("[particles]"), std::string::npos);
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"dp = 0.00625", "", "particles.dp"},                // missing key
      {"dp = 0.00625", "dp = \"small\"", "particles.dp"},  // wrong type
      {"dp = 0.00625", "dp = -0.00625", "particles.dp"},   // negative
      {"c0 = 50.0", "c0 = 50.0\nmach = 3", "fluid.mach"},  // unknown key
  };
  for (const auto& c : cases) {
    std::string text = good;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const auto file = dir / "bad.toml";
    std::ofstream(file) << text;
    for (const std::string verb : {"check", "run"}) {
      const std::string extra = verb == "run"s ? " --quiet --out " + (dir / "out").string() : "";
      const Result r = run(verb + " " + file.string() + extra);
      EXPECT_EQ(r.code, 2) << verb << ": " << r.output;
      EXPECT_NE(r.output.find(c.key), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
    }
  }
  EXPECT_EQ(run("run no-such-scene.toml").code, 2);
  const Result folder = run("run " + dir.string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(folder.code, 2) << folder.output;
  EXPECT_NE(folder.output.find("is a folder, not a scene file"), std::string::npos) << folder.output;
  EXPECT_EQ(run("run hydrostatic --set particles.dp=0").code, 2);
  EXPECT_EQ(run("run hydrostatic --threads 0").code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "run.json")) << "a rejected scene must not start a run";
}

TEST(Cli, ShortRunWritesOutputsAndConservesMass) {
  const auto dir = temp_dir("run");
  const Result r =
      run("run dam-break --quiet --threads 2 --set time.end=0.01 --set output.snapshot_interval=0.005 "
          "--out " +
          dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"run.json", "diagnostics.csv", "snapshots.h5", "snapshots.xdmf"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream csv(dir / "diagnostics.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time,step,mass,momentum_x,momentum_y,kinetic_energy,potential_energy,internal_energy,"
                         "max_speed,max_density_error",
                         0),
            0u)
      << header;
  // Mass: every particle keeps its mass and none is created or destroyed, so
  // the total is the same sum of the same numbers: exactly equal.
  std::string line, first, last;
  while (std::getline(csv, line)) {
    if (first.empty()) first = line;
    last = line;
  }
  auto column = [](const std::string& l, int k) {
    std::stringstream s(l);
    std::string v;
    for (int i = 0; i <= k; ++i) std::getline(s, v, ',');
    return v;
  };
  EXPECT_EQ(column(first, 2), column(last, 2));
  EXPECT_NE(column(first, 1), column(last, 1));
  // ParaView draws points only as cells: the XDMF index must give the
  // Polyvertex topology its connectivity (checked in ParaView 5.11).
  std::ifstream xd(dir / "snapshots.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(xd)), std::istreambuf_iterator<char>());
  EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"3200\""), std::string::npos);
  EXPECT_NE(xdmf.find("snapshots.h5:/vertices_3200"), std::string::npos);
  std::ifstream js(dir / "run.json");
  const std::string run_json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"code_version\"", "\"particles\": 3200", "\"dt\"", "\"c0\"", "\"steps\"",
                          "\"wall_seconds\"", "\"particle_steps_per_second\"", "\"threads\": 2", "\"completed\""})
    EXPECT_NE(run_json.find(key), std::string::npos) << key;
}

TEST(Cli, DetectedInstabilityExitsThreeAndKeepsResults) {
  // A density bound no real run can meet trips the first check (step 10):
  // the run stops with code 3, says why, and leaves readable results.
  const auto dir = temp_dir("unstable");
  const Result r = run("run dam-break --quiet --threads 1 --set limits.max_density_error=1e-12 --out " + dir.string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("limits.max_density_error"), std::string::npos) << r.output;
  std::ifstream js(dir / "run.json");
  const std::string run_json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(run_json.find("\"status\": \"unstable\""), std::string::npos) << run_json;
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots.xdmf"));
}

TEST(Cli, CheckPrintsTheResolvedSceneAsToml) {
  // `reefsph check` output is TOML a script can read back: every section's
  // resolved keys, the wall lines and gauges as arrays of tables, and the
  // derived values, here those of the reef tank with an override.
  const Result r = run("check reef-tank --set particles.dp=0.02 --set scheme.name=conventional");
  ASSERT_EQ(r.code, 0) << r.output;
  toml::table t;
  ASSERT_NO_THROW(t = toml::parse(r.output)) << r.output;
  EXPECT_EQ(t["particles"]["dp"].value<double>(), 0.02);
  EXPECT_EQ(t["scheme"]["name"].value<std::string>(), "conventional");
  EXPECT_EQ(t["scheme"]["shepard_interval"].value<long>(), 0);  // the conventional scheme's default
  EXPECT_EQ(t["derived"]["kernel"].value<std::string>(), "cubic-spline");
  EXPECT_EQ(t["derived"]["kernel_support"].value<double>(), 2.0 * (2.0 * 0.02));  // the scene's h = 2 dp
  ASSERT_TRUE(t["walls"]["line"].is_array_of_tables());
  ASSERT_TRUE(t["gauges"]["point"].is_array_of_tables());
  EXPECT_EQ(t["gauges"]["point"][3]["name"].value<std::string>(), "W4");
}

namespace {

// A calibration of made-up rates (`json`), so that the estimate's
// arithmetic is known.
std::filesystem::path calibration_file(const std::string& name, const std::string& json) {
  const auto cal = temp_dir(name) / "calibration.json";
  std::ofstream(cal) << json;
  return cal;
}

// `check reef-tank --threads 1 ARGS` reading the calibration `cal`: its
// output parsed (and as printed), the exit code expected zero.
std::pair<toml::table, std::string> check_with(const std::filesystem::path& cal, const std::string& args) {
  const Result r = run_env("REEFSPH_CALIBRATION=" + cal.string(), "check reef-tank --threads 1 " + args);
  EXPECT_EQ(r.code, 0) << r.output;
  return {toml::parse(r.output), r.output};
}

// The estimate's seconds per particle-step.
double estimated_cost(const toml::table& t) {
  return t["estimate"]["wall_seconds"].value<double>().value() /
         t["estimate"]["particle_steps"].value<double>().value();
}

}  // namespace

TEST(Cli, CheckEstimatesTheRunFromTheCalibration) {
  // The wall time is particle-steps times the calibrated cost per
  // particle-step, linear in the pairs per particle (0.9 pi (2h/dp)^2)
  // between the two kernels calibrated: exact at h = 2 dp, interpolated at
  // 1.75 dp. The rates here are made up so that the arithmetic is known.
  const auto cal = calibration_file("calibration", R"({"date": "test", "cpu": "test", "rates": [
      {"scheme": "delta-plus", "h_over_dp": 1.5, "threads": 1, "particle_steps_per_second": 2.0e6},
      {"scheme": "delta-plus", "h_over_dp": 2.0, "threads": 1, "particle_steps_per_second": 1.0e6},
      {"scheme": "delta-plus+leap-frog", "h_over_dp": 2.0, "threads": 1, "particle_steps_per_second": 4.0e6},
      {"scheme": "delta-plus+leap-frog+single", "h_over_dp": 2.0, "threads": 1, "particle_steps_per_second": 8.0e6}]})");
  auto estimate = [&](const std::string& sets) { return check_with(cal, sets); };
  {
    auto [t, out] = estimate("--set scheme.integrator=symplectic-euler");
    const double ps = t["estimate"]["particle_steps"].value<double>().value();
    EXPECT_EQ(ps, static_cast<double>(t["derived"]["particles"].value<long>().value()) *
                      static_cast<double>(t["estimate"]["steps"].value<long>().value()));
    EXPECT_NEAR(t["estimate"]["wall_seconds"].value<double>().value(), ps * 1.0e-6, 1e-9 * ps * 1.0e-6);
    // Delta-plus at h = 2 dp loses 1.54% per wavelength at H/dp = 5.1
    // (measured): 2.4 wavelengths to W6 keep 96% of the height, no warning.
    EXPECT_GT(t["estimate"]["height_left_at_last_gauge"].value<double>().value(), 0.95);
    EXPECT_EQ(out.find("of its height before the last gauge"), std::string::npos) << out;
    EXPECT_EQ(t["estimate"]["measured_loss_is_upper_bound"].value<bool>(), false);
  }
  {
    // At dp = 5 mm (H/dp = 12) the ten-wavelength flume at H/dp = 10 (0.87%
    // per wavelength) lies within a factor of two: its row, not a bound.
    auto [t, out] = estimate("--set particles.dp=0.005");
    EXPECT_EQ(t["estimate"]["measured_at_wave_height_over_dp"].value<double>(), 10.0);
    EXPECT_EQ(t["estimate"]["measured_loss_is_upper_bound"].value<bool>(), false);
    EXPECT_EQ(out.find("of its height before the last gauge"), std::string::npos) << out;
  }
  {
    // At the paper's dp = 2.5 mm (H/dp = 24) no ten-wavelength flume lies
    // within a factor of two; the one-wavelength CI flume reads high with the
    // paddle's near field. The coarser long flume (H/dp = 10) bounds the loss
    // from above: still no warning.
    auto [t, out] = estimate("--set particles.dp=0.0025");
    EXPECT_EQ(t["estimate"]["measured_at_wave_height_over_dp"].value<double>(), 10.0);
    EXPECT_EQ(t["estimate"]["measured_loss_is_upper_bound"].value<bool>(), true);
    EXPECT_EQ(out.find("of its height before the last gauge"), std::string::npos) << out;
  }
  {
    auto [t, out] = estimate("--set particles.h_over_dp=1.75 --set scheme.integrator=symplectic-euler");
    const double frac = (1.75 * 1.75 - 1.5 * 1.5) / (2.0 * 2.0 - 1.5 * 1.5);
    const double ps = t["estimate"]["particle_steps"].value<double>().value();
    const double want = ps * (0.5e-6 + frac * 0.5e-6);
    EXPECT_NEAR(t["estimate"]["wall_seconds"].value<double>().value(), want, 1e-9 * want);
  }
  {
    // Delta-plus with the leap-frog (its default, the reef tank's) has rates
    // of its own (calibrate measures both integrators); the improved scheme
    // with it has none here.
    for (const std::string sets : {"--set scheme.pair_precision=double",
                                   "--set scheme.integrator=leap-frog --set scheme.pair_precision=double"}) {
      auto [t, out] = estimate(sets);
      const double ps = t["estimate"]["particle_steps"].value<double>().value();
      EXPECT_NEAR(t["estimate"]["wall_seconds"].value<double>().value(), ps * 0.25e-6, 1e-9 * ps * 0.25e-6) << sets;
    }
    auto [u, out2] = estimate("--set scheme.name=improved --set scheme.integrator=leap-frog");
    EXPECT_NE(out2.find("no rate for improved+leap-frog"), std::string::npos) << out2;
    // Single-precision pairs (delta-plus's default with the leap-frog) have
    // their own rates (calibrate measures them), which the conventional
    // scheme lacks here.
    for (const std::string sets : {"", "--set scheme.pair_precision=single"}) {
      auto [v, out3] = estimate(sets);
      const double ps = v["estimate"]["particle_steps"].value<double>().value();
      EXPECT_NEAR(v["estimate"]["wall_seconds"].value<double>().value(), ps * 0.125e-6, 1e-9 * ps * 0.125e-6)
          << sets << out3;
    }
    auto [w, out4] = estimate("--set scheme.name=conventional --set scheme.pair_precision=single");
    EXPECT_NE(out4.find("no rate for conventional+single"), std::string::npos) << out4;
  }
  {
    // The paper's improved scheme loses 10.1% per wavelength at this
    // resolution: the check warns, and there is no rate for it.
    auto [t, out] = estimate("--set scheme.name=improved --set particles.h_over_dp=1.5");
    EXPECT_NE(out.find("of its height before the last gauge"), std::string::npos) << out;
    EXPECT_NE(out.find("no rate for improved"), std::string::npos) << out;
    EXPECT_FALSE(t["estimate"]["wall_seconds"].value<double>().has_value());
  }
  {
    // The Ursell number H L^2 / h^3: case A4, L = 3.4876 m in 0.35 m of
    // water, 0.06 * 3.4876^2 / 0.35^3 = 17.02. The second-order paddle is
    // within Stokes' second order there (below 8 pi^2 / 3 = 26.3), and not
    // with T = 3 s (L = 5.35 m: 41.0), where check warns.
    auto [t, out] = estimate("--set wave.generation=second-order");
    EXPECT_NEAR(t["estimate"]["ursell_number"].value<double>().value(), 17.02, 0.01);
    EXPECT_EQ(out.find("Ursell"), std::string::npos) << out;
    auto [u, long_wave] = estimate("--set wave.generation=second-order --set wave.period=3");
    EXPECT_NEAR(u["estimate"]["ursell_number"].value<double>().value(), 41.0, 0.1);
    EXPECT_NE(long_wave.find("Ursell number"), std::string::npos) << long_wave;
  }
}

TEST(Cli, CalibrateMeasuresEverySchemeAtBothSizes) {
  // Every scheme that check can be asked about (rate_key's names), at both
  // kernels and at the two sizes check interpolates between, whose particle
  // counts are those check derives for the reef tank at dp = 10 and 5 mm;
  // each rate a finite particle-steps per second. Then check reads them.
  const auto dir = temp_dir("calibrate");
  const auto cal = dir / "calibration.json";
  const Result r = run("calibrate --threads 1 --steps 1 --out " + cal.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(cal);
  const auto j = nlohmann::json::parse(in);
  auto particles_at = [](const std::string& dp) {
    const Result c = run("check reef-tank --set particles.dp=" + dp);
    EXPECT_EQ(c.code, 0) << c.output;
    return toml::parse(c.output)["derived"]["particles"].value<long>().value();
  };
  const long coarse = particles_at("0.01"), fine = particles_at("0.005");
  int found = 0;
  for (const std::string scheme : {"improved", "conventional", "delta-plus", "delta-plus+leap-frog",
                                   "conventional+single", "delta-plus+leap-frog+single"})
    for (const double h : {1.25, 2.0, 2.5})
      for (const long n : {coarse, fine}) {
        int hits = 0;
        for (const auto& e : j.at("rates"))
          if (e.at("scheme") == scheme && e.at("h_over_dp") == h && e.at("particles") == n && e.at("threads") == 1) {
            const double rate = e.at("particle_steps_per_second").get<double>();
            EXPECT_TRUE(std::isfinite(rate) && rate > 0.0) << scheme << " at " << n;
            ++hits;
          }
        EXPECT_EQ(hits, 1) << scheme << ", h = " << h << " dp, " << n << " particles";
        found += hits;
      }
  EXPECT_EQ(found, 36);
  const Result c = run_env("REEFSPH_CALIBRATION=" + cal.string(), "check reef-tank --threads 1");
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_GT(toml::parse(c.output)["estimate"]["wall_seconds"].value<double>().value_or(0.0), 0.0) << c.output;
}

TEST(Cli, CheckEstimatesAlongTheNearestKernels) {
  // Three kernels calibrated: the cost is linear in the pairs per particle
  // (0.9 pi (2h/dp)^2) between the nearest two, not along one line over
  // all three (made-up rates: 1, 4 and 5 us a particle-step at h = 1.5, 2
  // and 2.5 dp; the line from the first to the last would read 2.75 us at
  // h = 2 dp). 2.25 dp lies between the last two, 2.75 dp beyond them.
  const auto cal = calibration_file("calibration-kernels", R"({"date": "test", "cpu": "test", "rates": [
      {"scheme": "delta-plus", "h_over_dp": 1.5, "threads": 1, "particle_steps_per_second": 1.0e6},
      {"scheme": "delta-plus", "h_over_dp": 2.0, "threads": 1, "particle_steps_per_second": 0.25e6},
      {"scheme": "delta-plus", "h_over_dp": 2.5, "threads": 1, "particle_steps_per_second": 0.2e6}]})");
  auto cost = [&](const std::string& h) {
    return estimated_cost(
        check_with(cal, "--set scheme.integrator=symplectic-euler --set particles.h_over_dp=" + h).first);
  };
  EXPECT_NEAR(cost("2.0"), 4.0e-6, 1e-15);
  const double between = (2.25 * 2.25 - 4.0) / (6.25 - 4.0), beyond = (2.75 * 2.75 - 4.0) / (6.25 - 4.0);
  EXPECT_NEAR(cost("2.25"), 4.0e-6 + between * 1.0e-6, 1e-15);
  EXPECT_NEAR(cost("2.75"), 4.0e-6 + beyond * 1.0e-6, 1e-15);
}

TEST(Cli, CheckEstimatesBetweenTheCalibratedSizes) {
  // calibrate measures two sizes of the reef tank; check takes the cost per
  // particle-step linear in 1 / sqrt(particles) through them (a tank of
  // fixed shape: the share of particles near its walls and surface falls
  // so), beyond them too, but at least half the larger size's. Made-up
  // rates at 10,000 and 40,000 particles (1 / sqrt(N) = 0.01 and 0.005): 1
  // and 0.5 us a particle-step.
  auto cal = calibration_file("calibration-sizes", R"({"date": "test", "cpu": "test", "particles": 10000, "rates": [
      {"scheme": "delta-plus+leap-frog+single", "h_over_dp": 2.0, "threads": 1, "particles": 10000,
       "particle_steps_per_second": 1.0e6},
      {"scheme": "delta-plus+leap-frog+single", "h_over_dp": 2.0, "threads": 1, "particles": 40000,
       "particle_steps_per_second": 2.0e6}]})");
  auto cost = [&](const std::string& sets) {
    const toml::table t = check_with(cal, sets).first;
    return std::pair{static_cast<double>(t["derived"]["particles"].value<long>().value()), estimated_cost(t)};
  };
  auto line = [](double n) { return 0.5e-6 + 0.5e-6 * (1.0 / std::sqrt(n) - 0.005) / 0.005; };
  {
    const auto [n, c] = cost("");  // dp = 10 mm: 17,887 particles, between the two
    ASSERT_GT(n, 10000.0);
    ASSERT_LT(n, 40000.0);
    EXPECT_NEAR(c, line(n), 1e-9 * line(n));
  }
  for (const std::string dp : {"0.005", "0.02"}) {  // 71,842 and fewer than 10,000: beyond the two
    const auto [n, c] = cost("--set particles.dp=" + dp);
    ASSERT_TRUE(n > 40000.0 || n < 10000.0) << n;
    EXPECT_NEAR(c, line(n), 1e-9 * line(n)) << dp;
  }
  {
    // At dp = 2.5 mm (287,714 particles) the line reads 0.43 us, above the
    // floor; a calibration whose smaller size costs more than twice the
    // larger's would take a large run below it: half the larger's.
    cal = calibration_file("calibration-sizes-floor", R"({"date": "test", "cpu": "test", "particles": 10000,
      "rates": [
      {"scheme": "delta-plus+leap-frog+single", "h_over_dp": 2.0, "threads": 1, "particles": 10000,
       "particle_steps_per_second": 1.0e6},
      {"scheme": "delta-plus+leap-frog+single", "h_over_dp": 2.0, "threads": 1, "particles": 40000,
       "particle_steps_per_second": 4.0e6}]})");
    const auto [n, c] = cost("--set particles.dp=0.0025");
    ASSERT_GT(n, 200000.0);
    EXPECT_NEAR(c, 0.125e-6, 1e-15);
  }
}

TEST(Cli, BadSceneCorpusExitsTwoAndSaysWhy) {
  // tests/bad-scenes: one mistake per file (empty, binary, not UTF-8, not
  // TOML, missing, negative, NaN, infinite, huge and mistyped values, unknown
  // keys, polygons that cross themselves or lie outside the walls, a paddle
  // that is not vertical, gauges off the flume, more particles than the
  // machine holds, ...), and beside each NAME.toml a NAME.expect holding part
  // of the message it must produce. Every one must exit 2 with a message
  // naming the file, and leave no output folder behind.
  const auto corpus = std::filesystem::path(REEFSPH_SOURCE_DIR) / "tests" / "bad-scenes";
  const auto dir = temp_dir("corpus");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(corpus)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    const std::string name = e.path().stem().string();
    std::ifstream ex(std::filesystem::path(e.path()).replace_extension(".expect"));
    std::string expect;
    ASSERT_TRUE(std::getline(ex, expect)) << name << ": no .expect beside it";
    const auto out = dir / name;
    const Result r = run("run '" + e.path().string() + "' --quiet --threads 1 --out '" + out.string() + "'");
    EXPECT_EQ(r.code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find(e.path().filename().string()), std::string::npos) << name << ": " << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << name << ": expected '" << expect << "' in " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << name << ": left an output folder";
  }
  EXPECT_GE(files, 30);
}
