// Whole time steps: the production loops (cell lists, neighbour-list replay,
// OpenMP) against the plain all-pairs reference loop, for both schemes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "sim_support.hpp"

using namespace reefsph;
using namespace reefsph::testing;

namespace {

std::map<std::uint64_t, std::array<double, 5>> run_steps(const std::string& scheme, const std::string& loop,
                                                         Threading th, int steps,
                                                         const std::vector<std::string>& extra = {}) {
  // A coarse dam break (a/dp = 10, 200 particles) through the first 300
  // steps of its collapse, with Shepard smoothing every 20 steps.
  std::vector<std::string> sets{"particles.dp=0.0146", "scheme.name=" + scheme, "run.loop=" + loop,
                                "scheme.shepard_interval=20"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const Scene sc = builtin("dam-break", sets);
  SerialDomain dom;
  Simulation sim(sc, dom, th);
  for (int s = 0; s < steps; ++s) sim.step();
  std::map<std::uint64_t, std::array<double, 5>> out;
  const auto& ps = sim.state().particles;
  for (std::size_t i = 0; i < ps.owned(); ++i)
    out[ps.id()[i]] = {ps.x(0)[i], ps.x(1)[i], ps.v(0)[i], ps.v(1)[i], ps.rho()[i]};
  return out;
}

void compare(const std::string& scheme, const std::vector<std::string>& extra = {}) {
  const auto fast = run_steps(scheme, "cells", Threading::openmp, 300, extra);
  const auto ref = run_steps(scheme, "reference", Threading::serial, 300, extra);
  ASSERT_EQ(fast.size(), ref.size());
  // The two loops add the same pair terms in different orders, so they
  // differ by rounding (1e-16 relative per step); 300 steps of a collapsing
  // column amplify that to ~1e-13 at most. 1e-10 of the field's scale
  // (1 m, 1 m/s, 1000 kg/m^3) separates rounding from any real difference.
  const double scale[5] = {1.0, 1.0, 1.0, 1.0, 1000.0};
  for (const auto& [id, f] : fast) {
    const auto& r = ref.at(id);
    for (int c = 0; c < 5; ++c) ASSERT_NEAR(f[c], r[c], 1e-10 * scale[c]) << scheme << " id " << id << " field " << c;
  }
}

}  // namespace

TEST(Simulation, ImprovedFastLoopsEqualReference) { compare("improved"); }
TEST(Simulation, ConventionalFastLoopsEqualReference) { compare("conventional"); }
// Delta-plus with the leap-frog: one fused pass with the renormalisation
// sums, the shift and the wall images, nothing recorded; its pair terms in
// double here (the single-precision loop is held to the reference loop in
// test_pair_loop_single).
TEST(Simulation, DeltaPlusLeapFrogFastLoopsEqualReference) {
  compare("delta-plus", {"scheme.integrator=leap-frog", "scheme.pair_precision=double"});
}

// The leap-frog's fused pass adds continuity, the diffusion and the
// renormalisation sums to the same blocks of the same pairs as symplectic
// Euler's force pass, each output in its own lanes: the first step's
// accelerations (both at r^0, v^0, rho^0, wall images included) are
// bitwise the force pass's (both in double). The densities are not: the
// leap-frog's continuity sees v^0, symplectic Euler's v^1.
TEST(Simulation, LeapFrogFusedPassGivesTheForcePassAccelerations) {
  auto first_step = [](const std::string& integrator) {
    const Scene sc =
        builtin("dam-break", {"particles.dp=0.0146", "scheme.name=delta-plus", "scheme.density_diffusion=fourtakas",
                              "scheme.integrator=" + integrator, "scheme.pair_precision=double"});
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::openmp);
    sim.step();
    std::map<std::uint64_t, std::array<double, 3>> out;
    const auto& ps = sim.state().particles;
    for (std::size_t i = 0; i < ps.owned(); ++i)
      out[ps.id()[i]] = {ps.value(ParticleSet<2>::kAcc, i), ps.value(ParticleSet<2>::kAcc + 1, i), ps.rho()[i]};
    return out;
  };
  const auto lf = first_step("leap-frog"), se = first_step("symplectic-euler");
  ASSERT_EQ(lf.size(), se.size());
  int rho_differs = 0;
  for (const auto& [id, a] : lf) {
    const auto& b = se.at(id);
    ASSERT_EQ(a[0], b[0]) << "id " << id;
    ASSERT_EQ(a[1], b[1]) << "id " << id;
    rho_differs += a[2] != b[2] ? 1 : 0;
  }
  EXPECT_GT(rho_differs, 0);
}

TEST(Simulation, ThreadCountDoesNotChangeResults) {
  // Every particle sums its neighbours in (cell, id) order whatever the
  // thread count: results are bitwise equal.
  EXPECT_EQ(run_steps("improved", "cells", Threading::serial, 200),
            run_steps("improved", "cells", Threading::openmp, 200));
}

TEST(Simulation, DampingZoneActsOnlyInsideIt) {
  // A zone beyond every particle changes nothing (bitwise); a zone over the
  // whole column takes kinetic energy out of the collapse. Falling for
  // t = 400 dt = 0.0146 s, a particle relaxed at lambda = 200/s reaches
  // g (1 - exp(-lambda t))/lambda = 0.33 of the free speed g t: a third of the
  // speed, a ninth of the kinetic energy. Bound: a quarter.
  auto ke_after = [](const std::vector<std::string>& extra) {
    std::string text = find_builtin("dam-break")->toml;
    Config c = Config::from_string(text, "dam-break");
    for (const auto& s : std::vector<std::string>{"particles.dp=0.0146"}) c.set(s);
    for (const auto& s : extra) c.set(s);
    const Scene sc = read_scene(c);
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::serial);
    for (int s = 0; s < 400; ++s) sim.step();
    return sim.diagnostics().kinetic_energy;
  };
  const double free = ke_after({});
  EXPECT_GT(free, 0.0);
  EXPECT_EQ(ke_after({"damping.x_start=0.5", "damping.x_end=0.6", "damping.rate=50"}), free);
  EXPECT_LT(ke_after({"damping.x_start=-1.0", "damping.x_end=-0.5", "damping.rate=200"}), 0.25 * free);
}

// Antuono's diffusion is zero on any linear density field; with the
// leap-frog it reads the neighbours' gradients of the step before, and the
// first step's from a pass of its own. On the still tank's hydrostatic
// lattice (c0 = 8 m/s: a density slope of 0.15% per 0.1 m) the first step's
// density rates within a support of the free surface, where the kernel is
// cut, are then those without diffusion, to rounding; Molteni's form, which
// is Antuono's with zero gradients, moves them by the cut slope's
// diffusion (deeper down a full support sums a linear field to zero in
// either form). Bound: a hundredth of Molteni's departure (measured: under
// 1e-6 of it; without the first step's pass the two are equal).
TEST(Simulation, LeapFrogAntuonoDiffusionVanishesOnHydrostatics) {
  auto rates = [](const std::string& diffusion) {
    const Scene sc = builtin("hydrostatic", {"scheme.name=delta-plus", "scheme.integrator=leap-frog",
                                             "scheme.density_diffusion=" + diffusion, "particles.dp=0.0125",
                                             "particles.h_over_dp=2.5", "fluid.c0=8", "scheme.shifting=none"});
    const double H = sc.water[0].surface, L = 0.5, s = 2.0 * sc.h();
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::serial);
    sim.step();
    std::map<std::uint64_t, double> out;
    const auto& ps = sim.state().particles;
    for (std::size_t i = 0; i < ps.owned(); ++i) {
      const double x = ps.x(0)[i], y = ps.x(1)[i];
      if (x > s && x < L - s && y > H - s) out[ps.id()[i]] = ps.value(ParticleSet<2>::kDrho, i);
    }
    return out;
  };
  const auto none = rates("none"), antuono = rates("antuono"), molteni = rates("molteni");
  ASSERT_GT(none.size(), 50u);
  double off_antuono = 0.0, off_molteni = 0.0;
  for (const auto& [id, d] : none) {
    off_antuono = std::max(off_antuono, std::abs(antuono.at(id) - d));
    off_molteni = std::max(off_molteni, std::abs(molteni.at(id) - d));
  }
  RecordProperty("antuono_over_molteni", std::to_string(off_antuono / off_molteni));
  EXPECT_GT(off_molteni, 0.0);
  EXPECT_LT(off_antuono, 0.01 * off_molteni);
}

TEST(Simulation, SchemesAllocateOnlyTheColumnsTheyUse) {
  // Always: the pair inputs (x, v, rho, p, m: 7, less the pressure where the
  // single-precision loop works it out from the density, and the mass where
  // it does and every particle weighs rho0 dp^2) and the 3 rates (acc,
  // drho). The leap-frog (conventional scheme) carries its half-step
  // velocity and density (3); the Shepard filter (the improved scheme's
  // default) needs a scratch column (1); particle regularisation
  // (delta-plus) the density gradient and the shift (4); the gradient
  // correction its matrix (3). A column a scheme does not use holds no
  // memory, and the memory estimate counts what is allocated.
  auto columns = [](const std::vector<std::string>& sets, std::size_t& bytes) {
    std::vector<std::string> all{"particles.dp=0.0146"};
    all.insert(all.end(), sets.begin(), sets.end());
    const Scene sc = builtin("dam-break", all);
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::serial);
    sim.step();  // a step with the wall images of delta-plus's ghosts
    const auto& ps = sim.state().particles;
    using PS = ParticleSet<2>;
    const bool leap_frog = sc.scheme.integrator == IntegratorKind::leap_frog;
    EXPECT_EQ(ps.in_use(PS::kVHalf), leap_frog);
    const bool lagged = leap_frog && sc.scheme.density_diffusion == DiffusionKind::antuono;
    const bool pressure = ps.in_use(PS::kP), mass = pressure || sc.particles.mass != ParticleMass::rho0;
    EXPECT_EQ(ps.in_use(PS::kM), mass);
    // Carried columns and the id.
    EXPECT_EQ(ps.packed_width(), 6 + (pressure ? 1 : 0) + (mass ? 1 : 0) + (leap_frog ? 3 : 0) + (lagged ? 2 : 0));
    EXPECT_EQ(ps.work().size(), sc.scheme.shepard_interval > 0 ? ps.size() : 0u);
    const std::size_t gradients = ps.narrow(PS::kGradRho) ? ps.fcol(PS::kGradRho).size() : ps.grad_rho(0).size();
    EXPECT_EQ(gradients, sc.scheme.regularises() ? ps.size() : 0u);
    EXPECT_EQ(ps.corr(0).size(), sc.scheme.gradient_correction != GradientCorrection::none ? ps.size() : 0u);
    bytes = sim.memory_bytes();
    return ps.columns_in_use();
  };
  std::size_t improved = 0, delta_plus = 0, corrected = 0, conventional = 0, leap_frog = 0;
  EXPECT_EQ(columns({"scheme.name=improved"}, improved), 11);
  EXPECT_EQ(columns({"scheme.name=conventional"}, conventional), 13);
  EXPECT_EQ(columns({"scheme.name=delta-plus", "scheme.integrator=symplectic-euler"}, delta_plus), 14);
  EXPECT_EQ(columns({"scheme.name=delta-plus", "scheme.gradient_correction=all"}, corrected), 17);
  // Delta-plus with the leap-frog: its half-step columns, and no recorded
  // pairs, which the estimate of a run's peak leaves out (2 bytes a pair).
  // With Antuono's diffusion it carries the step before's density gradient
  // too (2); its pairs in single precision, it holds no pressure column.
  EXPECT_EQ(columns({"scheme.name=delta-plus", "scheme.integrator=leap-frog"}, leap_frog), 18);
  const double h = 2.0, pairs = 2.0 * pairs_per_particle(h);
  const std::string kernel = "particles.h_over_dp=2";
  EXPECT_LT(pair_and_image_bytes_per_particle(
                builtin("dam-break", {"scheme.name=delta-plus", kernel, "scheme.integrator=leap-frog"})) +
                pairs,
            pair_and_image_bytes_per_particle(
                builtin("dam-break", {"scheme.name=delta-plus", kernel, "scheme.integrator=symplectic-euler"})) +
                1.0);
  EXPECT_LT(improved, delta_plus);
  EXPECT_LT(delta_plus, corrected);
}

// Single-precision pairs hold the step's rates, shift and density gradients
// in float: nine columns of 4 bytes instead of 8 (the acceleration, the
// density rate, the shift, this step's and the step before's gradient), the
// other eight of delta-plus on the leap-frog in double; on the reference
// loop (double arithmetic throughout) the gradients stay double. Where the
// single-precision loop stages the candidates (the cell lists) the pressure
// holds no column, masses of rho0 dp^2 none either, and initial-density
// masses a column of floats; the double loops keep both columns in double.
TEST(Simulation, SinglePrecisionHoldsTheRatesTheShiftAndTheGradientsInFloat) {
  using PS = ParticleSet<2>;
  auto bytes = [](const std::string& precision, const std::string& loop = "cells", const std::string& mass = "rho0") {
    const Scene sc =
        builtin("dam-break", {"particles.dp=0.0146", "scheme.name=delta-plus", "scheme.integrator=leap-frog",
                              "scheme.pair_precision=" + precision, "run.loop=" + loop, "particles.mass=" + mass});
    SerialDomain dom;
    Simulation sim(sc, dom, Threading::serial);
    sim.step();
    const auto& ps = sim.state().particles;
    EXPECT_EQ(ps.narrow_rates(), precision == "single");
    EXPECT_EQ(ps.narrow_gradients(), precision == "single" && loop == "cells");
    EXPECT_EQ(ps.in_use(PS::kM), mass != "rho0" || !ps.narrow_gradients());
    EXPECT_EQ(ps.narrow(PS::kM), ps.narrow_gradients());
    EXPECT_EQ(ps.in_use(PS::kP), !ps.narrow_gradients());
    EXPECT_EQ(ps.columns_in_use(), 19 - (ps.in_use(PS::kM) ? 0 : 1) - (ps.in_use(PS::kP) ? 0 : 1));
    return ps.column_bytes();
  };
  EXPECT_EQ(bytes("double"), 19u * 8u);
  EXPECT_EQ(bytes("double", "cells", "initial-density"), 19u * 8u);
  EXPECT_EQ(bytes("single"), 8u * 8u + 9u * 4u);
  EXPECT_EQ(bytes("single", "cells", "initial-density"), 8u * 8u + 10u * 4u);
  EXPECT_EQ(bytes("single", "reference"), 14u * 8u + 5u * 4u);
}

// Without the columns, the mass and the pressure a particle reports are the
// ones the columns would hold, to the bit: rho0 dp^2 (as the lattice weighs
// a particle) and eq. (10) of the density (as equation_of_state() works it
// out), after steps that moved every density.
TEST(Simulation, ParticlesWithoutMassAndPressureColumnsReportTheirValues) {
  using PS = ParticleSet<2>;
  const Scene sc = builtin("dam-break", {"particles.dp=0.0146", "scheme.name=delta-plus", "particles.mass=rho0"});
  SerialDomain dom;
  Simulation sim(sc, dom, Threading::serial);
  for (int i = 0; i < 3; ++i) sim.step();
  const auto& ps = sim.state().particles;
  ASSERT_FALSE(ps.in_use(PS::kM));
  ASSERT_FALSE(ps.in_use(PS::kP));
  const double dp = sc.particles.dp, c2 = sc.fluid.c0 * sc.fluid.c0;
  std::size_t moved = 0;
  for (std::size_t i = 0; i < ps.owned(); ++i) {
    ASSERT_EQ(ps.mass(i), sc.fluid.rho0 * dp * dp);
    ASSERT_EQ(ps.pressure(i), c2 * (ps.rho()[i] - sc.fluid.rho0));
    moved += ps.rho()[i] != sc.fluid.rho0 ? 1 : 0;
  }
  EXPECT_GT(moved, ps.owned() / 2);
}

// The permutation borrows a step-local column of doubles as its scratch;
// with every step-local column in float it permutes in place, a cycle at a
// time, as it does the float carried columns. Either way every carried
// column and the id follow the particles (through a permutation of one long
// cycle and one of fixed points and short cycles, on one thread and on
// several), and the float columns store the rounded value they report.
TEST(Simulation, PermutationKeepsTheStateWhateverItsScratch) {
  using PS = ParticleSet<2>;
  struct Case {
    bool regularisation, narrow_gradients;
    std::size_t bytes;
  };
  // 12 carried columns; step-local: the acceleration and the density rate
  // (float), with regularisation the gradient and the shift (4).
  const Case cases[] = {{true, false, 12 * 8 + 2 * 8 + 5 * 4},  // the gradient: a double scratch
                        {false, false, 12 * 8 + 3 * 4},         // in place
                        {true, true, 10 * 8 + 9 * 4}};          // in place, two carried columns float
  const std::size_t n = 211;
  std::vector<std::uint32_t> affine(n), local(n);
  for (std::size_t i = 0; i < n; ++i) {
    affine[i] = static_cast<std::uint32_t>((i * 11 + 5) % n);  // 11 and 211 coprime: one cycle
    local[i] = static_cast<std::uint32_t>(i % 5 == 0 ? i : i % 5 == 1 ? i + 1 : i % 5 == 2 ? i - 1 : i);
  }
  local[n - 1] = static_cast<std::uint32_t>(n - 1);
  for (const Case& k : cases)
    for (const auto* perm : {&affine, &local})
      for (const Threading th : {Threading::serial, Threading::openmp}) {
        PS ps;
        ColumnUse use;
        use.scratch = false;
        use.correction = false;
        use.regularisation = k.regularisation;
        use.narrow_rates = true;
        use.narrow_gradients = k.narrow_gradients;
        ps.use_columns(use);
        ps.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
          ps.id()[i] = static_cast<ParticleId>(1000 + i);
          for (int c = 0; c < PS::kNumCarried; ++c) ps.set_value(c, i, 1000.0 * c + static_cast<double>(i));
        }
        EXPECT_EQ(ps.narrow(PS::kGradLag), k.narrow_gradients);
        EXPECT_EQ(ps.column_bytes(), k.bytes);
        ps.permute(*perm, th);
        for (std::size_t i = 0; i < n; ++i) {
          ASSERT_EQ(ps.id()[i], 1000 + (*perm)[i]);
          for (int c = 0; c < PS::kNumCarried; ++c)
            ASSERT_EQ(ps.value(c, i), 1000.0 * c + (*perm)[i]) << "column " << c;
        }
      }
  {
    PS ps;
    ColumnUse use;
    use.narrow_rates = true;
    ps.use_columns(use);
    ps.resize(8);
    const RateColumn ax = ps.rate(PS::kAcc);
    const double stored = ax.set(3, 0.1);
    EXPECT_EQ(stored, static_cast<double>(0.1f));
    EXPECT_EQ(ps.value(PS::kAcc, 3), stored);
  }
}

// Two steps of delta-plus on the leap-frog in single precision against the
// same steps in double: the rates, read through their float columns, within
// the single-precision pair loop's rounding, so that a rate stored in the
// wrong place, not stored, or read as the wrong type (each an error of the
// rate's own size) fails.
// - Acceleration: test_pair_loop_single bounds |single - double| by 1e-4 of
//   the sum of the shares' magnitudes; about 30 shares of the pressure
//   gradient, each of the order of g, make that 1e-4 * 30 g = 0.03 m/s^2
//   (measured: 1.6e-4).
// - Density rate: the diffusion's share takes rho_b - rho_a, whose float
//   inputs round by up to ulp(rho0) = 2^-14 kg/m^3 together; its share
//   delta h c0 2 (rho_b - rho_a) / r |grad W| V_b, summed with
//   sum V_b |grad W| r = d = 2 and r of the order of h, errs by up to
//   4 delta c0 ulp(rho0) / h (0.042 kg/m^3/s here; measured: 0.029).
// - Shift: a sum that nearly cancels in the bulk, so only its storage is
//   held: within 1e-2 of the largest shift (measured: 6e-5 of it).
TEST(Simulation, SinglePrecisionRatesWithinFloatRoundingOfDouble) {
  const std::vector<std::string> sets{"particles.dp=0.0146", "scheme.name=delta-plus", "scheme.integrator=leap-frog"};
  auto rates = [&](const std::string& precision) {
    std::vector<std::string> all = sets;
    all.push_back("scheme.pair_precision=" + precision);
    SerialDomain dom;
    Simulation sim(builtin("dam-break", all), dom, Threading::serial);
    sim.step();
    sim.step();
    std::map<std::uint64_t, std::array<double, 5>> out;
    const auto& ps = sim.state().particles;
    using PS = ParticleSet<2>;
    for (std::size_t i = 0; i < ps.owned(); ++i)
      out[ps.id()[i]] = {ps.value(PS::kAcc, i), ps.value(PS::kAcc + 1, i), ps.value(PS::kDrho, i),
                         ps.value(PS::kShift, i), ps.value(PS::kShift + 1, i)};
    return out;
  };
  const auto single = rates("single"), dbl = rates("double");
  ASSERT_EQ(single.size(), dbl.size());
  const Scene sc = builtin("dam-break", sets);
  const double ulp = std::ldexp(1.0, -14);  // float's spacing at 1000
  ASSERT_EQ(std::nextafter(static_cast<float>(sc.fluid.rho0), 2000.0f) - static_cast<float>(sc.fluid.rho0), ulp);
  const double acc_tol = 1e-4 * 30.0 * sc.fluid.g;
  const double drho_tol = 4.0 * sc.scheme.diffusion_delta * sc.fluid.c0 * ulp / sc.h();
  double shift_max = 0.0;
  for (const auto& [id, r] : dbl) shift_max = std::max({shift_max, std::abs(r[3]), std::abs(r[4])});
  ASSERT_GT(shift_max, 0.0);
  for (const auto& [id, s] : single) {
    const auto& d = dbl.at(id);
    EXPECT_NEAR(s[0], d[0], acc_tol) << id;
    EXPECT_NEAR(s[1], d[1], acc_tol) << id;
    EXPECT_NEAR(s[2], d[2], drho_tol) << id;
    EXPECT_NEAR(s[3], d[3], 1e-2 * shift_max) << id;
    EXPECT_NEAR(s[4], d[4], 1e-2 * shift_max) << id;
  }
}
