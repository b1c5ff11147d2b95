// Known failure modes, through the reefsph program: a time step past the
// stable limit, a particle driven through a wall, a NaN in one particle.
// Each must be detected and stop the run with exit code 3 and a message
// naming the step, the time, a particle, where it is and what is wrong; the
// state it stopped in goes to unstable.h5 for inspection, and nothing
// non-finite reaches the result files (diagnostics.csv, snapshots.h5).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/cli_support.hpp"
#include "tests/h5_support.hpp"

namespace {

using reefsph::testing::Result;
using reefsph::testing::run;
using reefsph::testing::run_env;
using reefsph::testing::slurp;
using reefsph::testing::temp_dir;
namespace fs = std::filesystem;

/// Every density of every snapshot in an snapshots.h5-style file.
std::vector<double> all_densities(const fs::path& file) {
  std::vector<double> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file.string());
  for (const auto& g : reefsph::testing::groups(f)) {
    const auto v = reefsph::testing::read<double>(f, "/snapshots/" + g + "/density", H5T_NATIVE_DOUBLE);
    out.insert(out.end(), v.begin(), v.end());
  }
  H5Fclose(f);
  return out;
}

/// The run stopped as an instability should: exit 3, the message's parts,
/// run.json saying so, the final state written apart.
void expect_detected(const Result& r, const fs::path& dir, const std::string& what) {
  EXPECT_EQ(r.code, 3) << r.output;
  for (const std::string& part : std::vector<std::string>{"instability at step ", ", t = ", "particle ", " at (", what})
    EXPECT_NE(r.output.find(part), std::string::npos) << "'" << part << "' missing from: " << r.output;
  EXPECT_NE(slurp(dir / "run.json").find("\"status\": \"unstable\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "unstable.h5"));
  EXPECT_TRUE(fs::exists(dir / "unstable.xdmf"));
}

}  // namespace

TEST(Failures, TimeStepPastTheStableLimit) {
  // dt_factor = 1: ten times the paper's eq. (11) step; the dam break's
  // pressure waves then grow without bound within a few dozen steps.
  const auto dir = temp_dir("dt");
  const Result r =
      run("run dam-break --quiet --threads 1 --set time.end=0.05 --set time.dt_factor=1.0 --out " + dir.string());
  expect_detected(r, dir, "density");
}

TEST(Failures, ParticleDrivenThroughAWall) {
  // Gravity 2,000 times the Earth's, the speed and density limits lifted:
  // the column is driven into the bed faster than the wall layer (13) can
  // stop it, and a particle ends up more than the layer width behind it.
  const auto dir = temp_dir("wall");
  const Result r =
      run("run dam-break --quiet --threads 1 --set time.end=0.01 --set fluid.g=20000 "
          "--set limits.max_speed_over_c0=100 --set limits.max_density_error=100 --out " +
          dir.string());
  expect_detected(r, dir, "through a wall");
}

TEST(Failures, NanInOneParticleNeverReachesTheResults) {
  // Particle 100's density made NaN after step 15 (between the checks every
  // 10 steps): the check before the next row catches it.
  const auto dir = temp_dir("nan");
  const Result r = run_env("REEFSPH_INJECT_FAULT=nan:15:100",
                           "run dam-break --quiet --threads 1 --set time.end=0.002 --out " + dir.string());
  expect_detected(r, dir, "particle 100 has a non-finite density = nan");
  const std::string diag = slurp(dir / "diagnostics.csv");
  EXPECT_EQ(diag.find("nan"), std::string::npos) << diag;
  EXPECT_EQ(diag.find("inf"), std::string::npos) << diag;
  for (const double rho : all_densities(dir / "snapshots.h5")) ASSERT_TRUE(std::isfinite(rho));
  int nans = 0;
  for (const double rho : all_densities(dir / "unstable.h5")) nans += std::isnan(rho) ? 1 : 0;
  EXPECT_EQ(nans, 1) << "unstable.h5 must hold the state the run stopped in";
  EXPECT_EQ(run_env("REEFSPH_INJECT_FAULT=nan:x", "run dam-break --quiet --out " + (dir / "x").string()).code, 2);
}
