// Pair terms: momentum conservation of an isolated cloud for both schemes,
// artificial (and laminar) viscosity never adds kinetic energy, Shepard of a
// uniform lattice returns rho0, and the fast loop equals the reference loop.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/particles/cell_list.hpp"
#include "core/particles/neighbour_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"

using namespace reefsph;

namespace {

constexpr double kRho0 = 1000.0, kC0 = 20.0, kDp = 0.01, kH = 1.25 * kDp;

// A perturbed lattice block of water with random velocities and densities:
// an isolated cloud (no walls, no gravity).
ParticleSet<2> cloud(unsigned seed, int nx = 30, int ny = 20) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * kDp, 0.2 * kDp), vel(-1.0, 1.0), drho(-5.0, 5.0);
  ParticleSet<2> ps;
  const std::size_t n = static_cast<std::size_t>(nx * ny);
  ps.resize(n);
  ps.set_owned(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * nx + i);
      ps.x(0)[k] = (i + 0.5) * kDp + jitter(rng);
      ps.x(1)[k] = (j + 0.5) * kDp + jitter(rng);
      ps.v(0)[k] = vel(rng);
      ps.v(1)[k] = vel(rng);
      ps.rho()[k] = kRho0 + drho(rng);
      ps.p()[k] = kC0 * kC0 * (ps.rho()[k] - kRho0);
      ps.m()[k] = kRho0 * kDp * kDp * (1.0 + 0.1 * ((i + j) % 3));  // unequal masses
      ps.id()[k] = static_cast<ParticleId>(k);
    }
  return ps;
}

CellList<2> cells_for(ParticleSet<2>& ps) {
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(0.5, 0.4), 2 * kH), ps.size());
  cl.build(ps);
  return cl;
}

struct Result {
  std::vector<double> ax, ay, drho, num, den;
};

template <class Kernel, class Terms>
Result run(const ParticleSet<2>& ps, const CellList<2>* cl, const Kernel& k, const Terms& t, Threading th) {
  Result r;
  const std::size_t n = ps.size();
  r.ax.assign(n, 0);
  r.ay.assign(n, 0);
  r.drho.assign(n, 0);
  r.num.assign(n, 0);
  r.den.assign(n, 0);
  auto store = [&](std::size_t a, const Accumulator<2>& acc) {
    r.ax[a] = acc.a[0];
    r.ay[a] = acc.a[1];
    r.drho[a] = acc.drho;
    r.num[a] = acc.num;
    r.den[a] = acc.den;
  };
  if (cl)
    pair_loop<2>(*cl, field_view(ps), k, t, store, th);
  else
    reference_pair_loop<2>(n, n, field_view(ps), k, t, store);
  return r;
}

const double kEta2 = 0.01 * kH * kH;
using Improved = TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>>;
using Conventional = TermList<2, PressureSymmetric<2>, ArtificialViscosity<2>, LaminarViscosity<2>>;
const Improved kImproved{{PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2}}};
const Conventional kConventional{
    {PressureSymmetric<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2}, LaminarViscosity<2>{4.96333, 1e-3, kEta2}}};

// |sum m a| against sum |m a|: pairwise-antisymmetric forces cancel up to the
// rounding of N ~ 600 sums of ~20 terms each, ~1e-14 relative; 1e-12 leaves
// two orders of margin and is far below any asymmetry slip (O(1)).
template <class Kernel, class Terms>
void expect_momentum_conserved(const Kernel& k, const Terms& t) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    ParticleSet<2> ps = cloud(seed);
    CellList<2> cl = cells_for(ps);
    const Result r = run(ps, &cl, k, t, Threading::openmp);
    double px = 0, py = 0, scale = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      px += ps.m()[i] * r.ax[i];
      py += ps.m()[i] * r.ay[i];
      scale += ps.m()[i] * std::hypot(r.ax[i], r.ay[i]);
    }
    EXPECT_LT(std::abs(px) / scale, 1e-12) << "seed " << seed;
    EXPECT_LT(std::abs(py) / scale, 1e-12) << "seed " << seed;
  }
}

// d(KE)/dt from one term alone: sum_a m_a v_a . a_a.
template <class Kernel, class Terms>
double power(const ParticleSet<2>& ps, const CellList<2>& cl, const Kernel& k, const Terms& t) {
  const Result r = run(ps, &cl, k, t, Threading::serial);
  double w = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) w += ps.m()[i] * (ps.v(0)[i] * r.ax[i] + ps.v(1)[i] * r.ay[i]);
  return w;
}

}  // namespace

TEST(PairTerms, MomentumConservedImproved) { expect_momentum_conserved(WendlandC2<2>{kH}, kImproved); }
TEST(PairTerms, MomentumConservedConventional) { expect_momentum_conserved(CubicSpline<2>{kH}, kConventional); }

TEST(PairTerms, ArtificialViscosityNeverAddsKineticEnergy) {
  // The pair sum of m_a v_a . a_a equals 1/2 sum m_a m_b Pi F (v_ab . r_ab),
  // which is <= 0 term by term; round-off can make an exactly-zero total
  // slightly positive, hence the 1e-12 relative allowance.
  const TermList<2, ArtificialViscosity<2>> av{{ArtificialViscosity<2>{0.1, kH, kEta2}}};
  const TermList<2, LaminarViscosity<2>> lv{{LaminarViscosity<2>{4.96333, 1e-3, kEta2}}};
  for (unsigned seed = 1; seed <= 20; ++seed) {
    ParticleSet<2> ps = cloud(seed);
    CellList<2> cl = cells_for(ps);
    for (const double w : {power(ps, cl, WendlandC2<2>{kH}, av), power(ps, cl, CubicSpline<2>{kH}, av)})
      EXPECT_LT(w, 0.0) << "seed " << seed;
    EXPECT_LT(power(ps, cl, CubicSpline<2>{kH}, lv), 0.0) << "laminar viscosity, seed " << seed;
  }
  // A cloud whose pairs all separate (uniform expansion) feels no artificial
  // viscosity at all.
  ParticleSet<2> ps = cloud(7);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.v(0)[i] = ps.x(0)[i];
    ps.v(1)[i] = ps.x(1)[i];
  }
  CellList<2> cl = cells_for(ps);
  const Result r = run(ps, &cl, WendlandC2<2>{kH}, av, Threading::serial);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(r.ax[i], 0.0);
}

TEST(PairTerms, ShepardOfUniformLatticeReturnsRho0) {
  // Eq. (12) is a normalised average of neighbour densities: on a field of
  // constant rho0 it returns rho0 everywhere, the free edges included, up to
  // rounding (1e-13 relative).
  ParticleSet<2> ps = cloud(3);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.x(0)[i] = (static_cast<double>(i % 30) + 0.5) * kDp;
    ps.x(1)[i] = (static_cast<double>(i / 30) + 0.5) * kDp;
    ps.rho()[i] = kRho0;
    ps.m()[i] = kRho0 * kDp * kDp;
  }
  CellList<2> cl = cells_for(ps);
  for (const bool wendland : {true, false}) {
    const Result r = wendland ? run(ps, &cl, WendlandC2<2>{kH}, TermList<2, ShepardSums<2>>{}, Threading::openmp)
                              : run(ps, &cl, CubicSpline<2>{kH}, TermList<2, ShepardSums<2>>{}, Threading::openmp);
    for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_NEAR(r.num[i] / r.den[i], kRho0, 1e-13 * kRho0);
  }
}

TEST(PairTerms, ContinuityVanishesForUniformMotion) {
  // Eq. (9) depends on velocity differences only: a translating cloud has
  // d rho/dt = 0 exactly (each term is m_b F (0 . dx)).
  ParticleSet<2> ps = cloud(5);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.v(0)[i] = 1.5;
    ps.v(1)[i] = -0.5;
  }
  CellList<2> cl = cells_for(ps);
  const Result r = run(ps, &cl, WendlandC2<2>{kH}, TermList<2, Continuity<2>>{}, Threading::serial);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(r.drho[i], 0.0);
}

TEST(PairTerms, DensityDiffusionVanishesOnHydrostaticField) {
  // The Fourtakas term subtracts the hydrostatic density difference, so a
  // hydrostatic density field (rho = rho0 + rho0 g (H - y)/c0^2) gives zero
  // up to rounding of the differences (~1e-16 rho0 per term).
  ParticleSet<2> ps = cloud(9);
  const double g = 9.81, H = 0.25;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.rho()[i] = kRho0 + kRho0 * g * (H - ps.x(1)[i]) / (kC0 * kC0);
    ps.m()[i] = kRho0 * kDp * kDp;
  }
  CellList<2> cl = cells_for(ps);
  const DensityDiffusion<2> dd{0.1, kH, kC0, kRho0, Vec2(0.0, -g)};
  const Result r = run(ps, &cl, WendlandC2<2>{kH}, TermList<2, DensityDiffusion<2>>{{dd}}, Threading::serial);
  // Scale: one term of a density jump of 1 kg/m^3 across a neighbour pair.
  const double scale = 0.1 * kH * kC0 * 2.0 * kDp * kDp * std::abs(WendlandC2<2>{kH}.F(kDp));
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_LT(std::abs(r.drho[i]), 1e-9 * scale);
}

TEST(PairTerms, FastLoopEqualsReferenceLoop) {
  // Same pairs, same terms, different summation order (cells vs all pairs):
  // the sums agree to rounding. Tolerance 1e-12 of the field's largest value.
  ParticleSet<2> ps = cloud(11);
  CellList<2> cl = cells_for(ps);
  using All =
      TermList<2, PressureSymmetric<2>, ArtificialViscosity<2>, LaminarViscosity<2>, Continuity<2>, ShepardSums<2>>;
  const All all{{PressureSymmetric<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2},
                 LaminarViscosity<2>{4.96333, 1e-3, kEta2}, Continuity<2>{}, ShepardSums<2>{}}};
  const WendlandC2<2> k{kH};
  const Result fast = run(ps, &cl, k, all, Threading::openmp);
  const Result ref = run(ps, nullptr, k, all, Threading::serial);
  auto cmp = [](const std::vector<double>& a, const std::vector<double>& b, const char* what) {
    double scale = 0;
    for (double v : b) scale = std::max(scale, std::abs(v));
    ASSERT_GT(scale, 0.0) << what;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-12 * scale) << what << " at " << i;
  };
  cmp(fast.ax, ref.ax, "ax");
  cmp(fast.ay, ref.ay, "ay");
  cmp(fast.drho, ref.drho, "drho");
  cmp(fast.num, ref.num, "shepard numerator");
  cmp(fast.den, ref.den, "shepard denominator");
  // Thread count does not change a single bit: each particle sums its own
  // neighbours in the same order.
  const Result serial = run(ps, &cl, k, all, Threading::serial);
  EXPECT_EQ(serial.ax, fast.ax);
  EXPECT_EQ(serial.drho, fast.drho);
}

TEST(PairTerms, NeighbourListReplayEqualsCellLoopBitwise) {
  // The continuity pass replays the force pass's pairs in the cell-loop
  // order with the same F: every sum is the same sequence of the same
  // floating-point operations, so the results are equal to the bit.
  ParticleSet<2> ps = cloud(13);
  CellList<2> cl = cells_for(ps);
  const WendlandC2<2> k{kH};
  NeighbourList<2> list{2};  // 2 pairs per particle assumed: the first recording overflows
  for (int attempt = 0; attempt < 2; ++attempt) {
    list.prepare(ps.size());
    Result force;
    force.ax.assign(ps.size(), 0);
    pair_loop_recording<2>(
        cl, field_view(ps), k, kImproved, [&](std::size_t a, const Accumulator<2>& acc) { force.ax[a] = acc.a[0]; },
        Threading::openmp, list);
    if (attempt == 0) {
      EXPECT_FALSE(list.valid()) << "a pool sized for 2 pairs per particle cannot hold ~20";
      continue;
    }
    ASSERT_TRUE(list.valid()) << "prepare() must grow the list after an overflow";
    EXPECT_EQ(force.ax, run(ps, &cl, k, kImproved, Threading::serial).ax) << "recording changed the force sums";
    std::vector<double> replay(ps.size());
    list_pair_loop<2>(
        list, ps.size(), field_view(ps), k, TermList<2, Continuity<2>>{},
        [&](std::size_t a, const Accumulator<2>& acc) { replay[a] = acc.drho; }, Threading::openmp);
    EXPECT_EQ(replay, run(ps, &cl, k, TermList<2, Continuity<2>>{}, Threading::serial).drho);
  }
}

TEST(PairTerms, NeighbourListHoldsHaloAndFarNeighbours) {
  // A pair is stored as b - a in 16 bits, or, in a row with a neighbour
  // farther than that, as the whole index. With a third of the cloud as
  // halo, the replay must name the neighbours the cell loop finds, halo
  // ones included, and sum them to the bit.
  const WendlandC2<2> k{kH};
  const TermList<2, Continuity<2>> terms{};
  {
    ParticleSet<2> ps = cloud(5);
    ps.set_owned(ps.size() * 2 / 3);
    CellList<2> cl = cells_for(ps);
    NeighbourList<2> list;
    list.prepare(ps.owned());
    pair_loop_recording<2>(
        cl, field_view(ps), k, terms, [](std::size_t, const Accumulator<2>&) {}, Threading::serial, list);
    ASSERT_TRUE(list.valid());
    std::vector<double> replay(ps.size(), 0.0);
    list_pair_loop<2>(
        list, ps.owned(), field_view(ps), k, terms,
        [&](std::size_t a, const Accumulator<2>& acc) { replay[a] = acc.drho; }, Threading::serial);
    EXPECT_EQ(replay, run(ps, &cl, k, terms, Threading::serial).drho);
    std::size_t halo_pairs = 0;
    for (std::size_t a = 0; a < ps.owned(); ++a)
      for (int j = 0; j < list.count(a); ++j) halo_pairs += list.neighbour(a, j) >= ps.owned() ? 1 : 0;
    // The halo is the top six of the cloud's 20 rows; within the support
    // (2.5 dp) of it lie the two owned rows below, 30 particles each, the
    // upper one with about eight halo neighbours and the lower about four.
    EXPECT_GT(halo_pairs, 150u) << "the owned particles next to the halo must have halo neighbours";
  }
  // A square of 90,000 particles (120 x 120 cells) in Morton order: where
  // the order jumps between blocks of more than 32,767 particles (across
  // the middle row of cells, between the lower and the upper quadrants),
  // neighbours lie farther apart in memory than 16 bits can say, and those
  // rows hold whole indices. Sized for 2 pairs a particle, the first recording overflows;
  // in the second, rows that widen part way (their first blocks narrow)
  // must replay as the cell loop sums, to the bit, at 1 and 3 threads.
  ParticleSet<2> ps = cloud(11, 300, 300);
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(0.0, 0.0), Vec2(3.0, 3.0), 2 * kH), ps.size());
  cl.build(ps);
  const std::vector<double> want = run(ps, &cl, k, terms, Threading::serial).drho;
  const int threads_before = max_threads();
  for (int threads : {1, 3}) {
    omp_set_num_threads(threads);
    NeighbourList<2> list{2};
    for (int attempt = 0; attempt < 2; ++attempt) {
      list.prepare(ps.owned());
      pair_loop_recording<2>(
          cl, field_view(ps), k, terms, [](std::size_t, const Accumulator<2>&) {}, Threading::openmp, list);
    }
    ASSERT_TRUE(list.valid()) << threads << " threads";
    EXPECT_GT(list.wide_rows(), 0u) << "the Morton order's large jumps must give wide rows (18 here)";
    EXPECT_LT(list.wide_rows(), ps.size() / 4) << "most rows must be narrow";
    std::vector<double> replay(ps.size(), 0.0);
    list_pair_loop<2>(
        list, ps.owned(), field_view(ps), k, terms,
        [&](std::size_t a, const Accumulator<2>& acc) { replay[a] = acc.drho; }, Threading::openmp);
    EXPECT_EQ(replay, want) << threads << " threads";
    // Equal sums alone would not catch a neighbour named wrongly outside
    // the support (its terms are zero): every named neighbour must lie
    // within it, and the rows must not repeat one.
    const double s2 = k.support() * k.support();
    std::size_t outside = 0, repeated = 0;
    for (std::size_t a = 0; a < ps.owned(); ++a) {
      std::vector<std::uint32_t> row(static_cast<std::size_t>(list.count(a) + NeighbourList<2>::kDecodeGroup));
      list.neighbours(a, 0, list.count(a), row.data());
      row.resize(static_cast<std::size_t>(list.count(a)));
      for (const std::uint32_t b : row) {
        const double dx = ps.x(0)[a] - ps.x(0)[b], dy = ps.x(1)[a] - ps.x(1)[b];
        outside += dx * dx + dy * dy < s2 ? 0 : 1;
      }
      std::sort(row.begin(), row.end());
      repeated += static_cast<std::size_t>(row.end() - std::unique(row.begin(), row.end()));
    }
    EXPECT_EQ(outside, 0u) << threads << " threads";
    EXPECT_EQ(repeated, 0u) << threads << " threads";
  }
  omp_set_num_threads(threads_before);
}

TEST(PairTerms, NeighbourListRowsDoNotDependOnThreads) {
  // The pool's pages go to whichever thread asks first, so where a row lies
  // changes from run to run; what it holds must not: every particle's pairs,
  // in the cell loop's order, at 1 and 3 threads. Sized
  // first for 2 pairs per particle, each list overflows once (the recording
  // going on without room), then holds its ~11,000 pairs in pages of 256 pairs
  // at 3 threads (about 13 rows), so many rows move to a fresh page part way
  // (the copy that keeps a row whole).
  ParticleSet<2> ps = cloud(17);
  CellList<2> cl = cells_for(ps);
  const WendlandC2<2> k{kH};
  auto record = [&](int threads, NeighbourList<2>& list) {
    omp_set_num_threads(threads);
    for (int attempt = 0; attempt < 2; ++attempt) {
      list.prepare(ps.size());
      pair_loop_recording<2>(
          cl, field_view(ps), k, TermList<2, Continuity<2>>{}, [](std::size_t, const Accumulator<2>&) {},
          Threading::openmp, list);
    }
  };
  const int threads_before = max_threads();
  NeighbourList<2> one{2}, three{2};
  record(1, one);
  record(3, three);
  omp_set_num_threads(threads_before);
  ASSERT_TRUE(one.valid()) << "the second recording must fit";
  ASSERT_TRUE(three.valid()) << "the second recording must fit";
  EXPECT_GT(three.pairs(), 10 * ps.size()) << "the cloud's particles have about 19 neighbours";
  EXPECT_EQ(three.pairs(), one.pairs());
  for (std::size_t a = 0; a < ps.size(); ++a) {
    ASSERT_EQ(three.count(a), one.count(a)) << "particle " << a;
    for (int j = 0; j < one.count(a); ++j) {
      ASSERT_EQ(three.neighbour(a, j), one.neighbour(a, j)) << "particle " << a << ", pair " << j;
    }
  }
}
