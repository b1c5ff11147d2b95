// The equivalence requirement of the MPI layer: a run on K ranks and T
// threads gives the same particle fields (matched by global id), the same
// diagnostics and the same gauge and paddle records as one process on one
// thread, bit for bit.
//
// The runs are CTest fixtures (tests/CMakeLists.txt): `reefsph run` without
// mpirun (SerialDomain, the reference), then `mpirun -np K reefsph run
// --threads T` for K = 1..4 and T = 1, 2, of
// - the dam break at a/dp = 20 for 0.12 s (6,576 steps), slabs first of equal
//   width (all the water on rank 0), checked every 50 steps with a tolerance
//   of 1.0: the first check moves most particles up, and later ones move
//   boundaries both ways as the surge spreads;
// - the reef tank at the preview resolution (17,887 particles), 0.015 s of
//   settling and 0.06 s with the paddle live (500 steps), balanced slabs;
//   its scheme, delta-plus, runs on the leap-frog: one fused pass with the
//   shift and Antuono's diffusion, half-step columns that migrate;
// - the same dam break with scheme.name = "delta-plus" (on symplectic Euler,
//   for its gradient correction): particle shifting (near walls and the
//   free surface), Antuono's diffusion, whose density gradients cross slab
//   boundaries through a halo refresh;
// - the reef tank with scheme.integrator = "symplectic-euler": two passes,
//   the second replaying the recorded pairs.
// - the reef tank runs its pass in single precision by default
//   (scheme.pair_precision): in float over each cell's staged candidates
//   (halo ones among them), the cells' corners taken from the grid every
//   rank shares; "reef-tank-double" is the same pass in double.
//
// Why bitwise is the right tolerance: a cell is wholly owned or wholly halo on
// any rank, the cell sort orders each cell by global id, so every neighbour
// sum adds the same terms in the same order; diagnostics are summed per cell
// column and then in column order; a gauge is read by the one rank that owns
// its column. Nothing is left to the order of a reduction across ranks.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/h5_support.hpp"

namespace {

namespace fs = std::filesystem;
using reefsph::testing::groups;
using reefsph::testing::read;

fs::path run_dir(const std::string& scene, const std::string& run) { return fs::path(REEFSPH_MPI_RUNS) / scene / run; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string() + " (did its CTest fixture run?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every snapshot of `run` equals the reference's, particle by particle.
void expect_same_snapshots(const std::string& scene, const std::string& run) {
  const auto ref_path = (run_dir(scene, "serial") / "snapshots.h5").string();
  const auto run_path = (run_dir(scene, run) / "snapshots.h5").string();
  const hid_t a = H5Fopen(ref_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t b = H5Fopen(run_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(a, 0) << ref_path;
  ASSERT_GE(b, 0) << run_path;
  const auto ga = groups(a), gb = groups(b);
  ASSERT_EQ(ga, gb) << "snapshot groups differ";
  ASSERT_GE(ga.size(), 2u);
  for (const auto& g : ga) {
    const std::string base = "/snapshots/" + g + "/";
    const auto ida = read<std::uint64_t>(a, base + "id", H5T_NATIVE_UINT64);
    const auto idb = read<std::uint64_t>(b, base + "id", H5T_NATIVE_UINT64);
    ASSERT_EQ(ida.size(), idb.size()) << g;
    // Rows are in storage order: sort both by id.
    auto order = [](const std::vector<std::uint64_t>& id) {
      std::vector<std::size_t> o(id.size());
      std::iota(o.begin(), o.end(), 0);
      std::sort(o.begin(), o.end(), [&](std::size_t i, std::size_t j) { return id[i] < id[j]; });
      return o;
    };
    const auto oa = order(ida), ob = order(idb);
    for (std::size_t i = 0; i < oa.size(); ++i) ASSERT_EQ(ida[oa[i]], idb[ob[i]]) << g << ": particle sets differ";
    for (const auto& [field, width] : {std::pair{"position", 2}, {"velocity", 2}, {"density", 1}, {"pressure", 1}}) {
      const auto va = read<double>(a, base + field, H5T_NATIVE_DOUBLE);
      const auto vb = read<double>(b, base + field, H5T_NATIVE_DOUBLE);
      long differ = 0;
      std::uint64_t first = 0;
      for (std::size_t i = 0; i < oa.size(); ++i)
        for (int d = 0; d < width; ++d)
          if (va[oa[i] * width + d] != vb[ob[i] * width + d]) {
            if (differ++ == 0) first = ida[oa[i]];
          }
      EXPECT_EQ(differ, 0) << g << " " << field << ": " << differ << " values differ, first at particle " << first;
    }
  }
  H5Fclose(a);
  H5Fclose(b);
}

nlohmann::json run_json(const std::string& scene, const std::string& run) {
  return nlohmann::json::parse(slurp(run_dir(scene, run) / "run.json"));
}

/// Each of `files` the one-process run wrote (a dam break writes no gauge
/// files) is byte for byte the same in `run`.
void expect_same_files_as_serial(const std::string& scene, const std::string& run,
                                 std::initializer_list<const char*> files) {
  for (const char* f : files) {
    const auto ref = run_dir(scene, "serial") / f;
    if (!fs::exists(ref)) continue;
    EXPECT_EQ(slurp(run_dir(scene, run) / f), slurp(ref)) << run << ": " << f << " differs from the one-process run";
  }
}

struct Case {
  std::string scene;
  int ranks, threads;
};

// gtest prints a parameter with this (instead of its bytes).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scene << " on " << c.ranks << " rank(s) x " << c.threads << " thread(s)";
}

std::string name_of(const Case& c) { return "np" + std::to_string(c.ranks) + "_t" + std::to_string(c.threads); }

class Equivalence : public ::testing::TestWithParam<Case> {};

TEST_P(Equivalence, SameParticlesDiagnosticsAndGaugesAsOneProcess) {
  const auto& c = GetParam();
  const auto run = name_of(c);
  const auto j = run_json(c.scene, run);
  ASSERT_EQ(j.at("status"), "completed");
  ASSERT_EQ(j.at("parallel").at("ranks").get<int>(), c.ranks);
  ASSERT_EQ(j.at("parallel").at("threads").get<int>(), c.threads);
  EXPECT_EQ(j.at("timing").at("steps"), run_json(c.scene, "serial").at("timing").at("steps"));
  expect_same_snapshots(c.scene, run);
  expect_same_files_as_serial(c.scene, run, {"diagnostics.csv", "gauges.csv", "paddle.csv"});
}

std::vector<Case> cases() {
  std::vector<Case> v;
  for (const char* scene : {"dam-break", "reef-tank", "dam-break-delta-plus", "dam-break-conventional",
                            "reef-tank-symplectic-euler", "reef-tank-double"})
    for (int k = 1; k <= 4; ++k)
      for (int t = 1; t <= 2; ++t) v.push_back({scene, k, t});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Runs, Equivalence, ::testing::ValuesIn(cases()), [](const auto& param_info) {
  auto s = param_info.param.scene;
  std::replace(s.begin(), s.end(), '-', '_');
  return s + "_" + name_of(param_info.param);
});

// A run stopped part-way and resumed from its checkpoint is the run that was
// not stopped: the same particles in every snapshot, the same rows of every
// file (none lost, none twice) and the same wave analysis, bit for bit. The
// checkpoint holds every carried column at full precision and the cell sort
// restores the storage order from the particles alone, so nothing is
// approximated; any difference is a lost or stale piece of state.
// The reef tank's restarts (its delta-plus on the leap-frog: half-step
// columns and the step before's density gradient through the checkpoint),
// the conventional scheme's on the dam break (its leap-frog's half-step
// columns), and the reef tank's on symplectic Euler.
class Restart : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(Restart, ResumedRunEqualsTheUninterruptedOne) {
  const auto& [scene, run] = GetParam();
  const auto j = run_json(scene, run);
  ASSERT_EQ(j.at("status"), "completed") << run;
  ASSERT_TRUE(j.contains("resumed")) << run << ": run.json records no resume";
  EXPECT_EQ(j.at("timing").at("steps"), run_json(scene, "serial").at("timing").at("steps"));
  expect_same_snapshots(scene, run);
  expect_same_files_as_serial(scene, run,
                              {"diagnostics.csv", "gauges.csv", "paddle.csv", "waves.json", "snapshots.xdmf"});
}

INSTANTIATE_TEST_SUITE_P(Runs, Restart,
                         ::testing::Values(std::pair{"reef-tank", "restart_settle"},
                                           std::pair{"reef-tank", "restart_np2_np3"},
                                           std::pair{"reef-tank", "restart_sigterm"},
                                           std::pair{"reef-tank", "restart_extend"},
                                           std::pair{"dam-break-conventional", "restart_conventional"},
                                           std::pair{"reef-tank-symplectic-euler", "restart_symplectic_euler"}),
                         [](const auto& param_info) { return param_info.param.second; });

// balance.csv over both invocations of a resumed run: the rows the first
// wrote before its checkpoint, then the resumed invocation's, starting with
// its own initial split at the checkpoint's step; in (phase, step) order,
// the settling phase's steps counted from 0 and the run proper's again. The
// checks fall on every rebalance_interval-th step of each phase. Which
// invocation wrote a row shows in its mean particles per rank: N / 2 on two
// ranks, N / 3 on three (printed to 0.1, so within 0.05 x ranks).
TEST(Restart, BalanceLogSpansEveryInvocation) {
  for (const std::string run : {"restart_np2_np3", "restart_settle"}) {
    const auto j = run_json("reef-tank", run);
    const long every = j.at("parameters").at("parallel").at("rebalance_interval");
    const long settle = j.at("settle").at("steps"), steps = j.at("derived").at("steps");
    const auto& resumed = j.at("resumed").at(0);
    const std::string ck_phase = resumed.at("phase");
    const long ck_step = resumed.at("step");
    // (phase, step, ranks) of every row, by the rule above: the checks of
    // both phases, each before the checkpoint written by the first
    // invocation (with its initial split, when it ran on several ranks), the
    // resumed invocation's split, then its checks (one at the checkpoint's
    // own step included: it comes at the start of the next step).
    struct Row {
      std::string phase;
      long step;
      int ranks;
    };
    auto before = [&](const std::string& phase, long step) {
      return phase != ck_phase ? phase == "settle" : step < ck_step;
    };
    const int first_ranks = run == "restart_np2_np3" ? 2 : 1, resumed_ranks = run == "restart_np2_np3" ? 3 : 2;
    std::vector<Row> checks;
    for (long k = every; k < settle; k += every) checks.push_back({"settle", k, 0});
    for (long k = every; k < steps; k += every) checks.push_back({"run", k, 0});
    std::vector<Row> expected;
    if (first_ranks > 1) {
      expected.push_back({"settle", 0, first_ranks});
      for (const auto& c : checks)
        if (before(c.phase, c.step)) expected.push_back({c.phase, c.step, first_ranks});
    }
    expected.push_back({ck_phase, ck_step, resumed_ranks});
    for (const auto& c : checks)
      if (!before(c.phase, c.step)) expected.push_back({c.phase, c.step, resumed_ranks});
    std::istringstream in(slurp(run_dir("reef-tank", run) / "balance.csv"));
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line, "step,imbalance,imbalance_after,work_imbalance,max_particles,mean_particles,moved,phase");
    double n = 0.0;  // particles
    std::size_t i = 0;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::istringstream fs(line);
      for (std::string x; std::getline(fs, x, ',');) f.push_back(x);
      ASSERT_EQ(f.size(), 8u) << run << ": " << line;
      ASSERT_LT(i, expected.size()) << run << ": more rows than checks: " << line;
      const Row& e = expected[i++];
      EXPECT_EQ(f[7], e.phase) << run << ": " << line;
      EXPECT_EQ(std::stol(f[0]), e.step) << run << ": " << line;
      const double total = std::stod(f[5]) * e.ranks;
      if (n == 0.0) n = total;
      EXPECT_NEAR(total, n, 0.05 * e.ranks) << run << ": " << line << " (not " << e.ranks << " ranks' share)";
    }
    EXPECT_EQ(i, expected.size()) << run << ": rows missing";
  }
}

// The dam-break runs must exercise what the equivalence is about: slab
// boundaries that moved, and particles that crossed them both ways.
TEST(Decomposition, DamBreakRunsRebalanceAndMigrateBothWays) {
  for (int k = 2; k <= 4; ++k) {
    const auto p = run_json("dam-break", "np" + std::to_string(k) + "_t1").at("parallel");
    EXPECT_GE(p.at("rebalances").get<long>(), 1) << k << " ranks";
    EXPECT_GT(p.at("migrated_to_lower_ranks").get<long>(), 0) << k << " ranks";
    EXPECT_GT(p.at("migrated_to_higher_ranks").get<long>(), 0) << k << " ranks";
  }
}

// The bound on the load imbalance (max/mean owned particles over
// ranks) at 2 and 4 ranks. The reef tank at the preview resolution has 300
// cell columns of about 60 particles, so column granularity allows about
// 1.5% at 4 ranks; 1.10 leaves room for the drift between checks. Measured
// 1.0005 (2 ranks) and 1.005 (4 ranks).
TEST(Decomposition, ReefTankImbalanceStaysUnderTenPercent) {
  for (int k : {2, 4}) {
    const auto text = slurp(run_dir("reef-tank", "np" + std::to_string(k) + "_t1") / "balance.csv");
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line, "step,imbalance,imbalance_after,work_imbalance,max_particles,mean_particles,moved,phase");
    int rows = 0;
    while (std::getline(in, line)) {
      const double imbalance = std::stod(line.substr(line.find(',') + 1));
      EXPECT_LT(imbalance, 1.10) << k << " ranks: " << line;
      ++rows;
    }
    EXPECT_GE(rows, 5) << "too few balance checks in the log";
  }
}

}  // namespace
