// The single-precision pair loop (scheme.pair_precision = "single") against
// the plain double reference loop: the same pairs and terms, each pair's
// share rounded in float, so every sum within a bound of float rounding of
// the sum of its shares' magnitudes; the vector forms of the candidate test
// and of the records' transposition against their scalar references, bit
// for bit; and no dependence on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"
#include "core/physics/pair_loop_single.hpp"

using namespace reefsph;

namespace {

constexpr double kRho0 = 1000.0, kC0 = 20.0, kDp = 0.01, kH = 2.0 * kDp, kEta2 = 0.01 * kH * kH;

// A perturbed lattice of water far from the origin (x from 7 m: float
// coordinates there would hold r_a - r_b only to 5e-5 of dp) with random
// velocities, densities, density gradients and unequal masses; the last
// `halo` particles are a halo (sorted and listed as the other ranks' are).
ParticleSet<2> cloud(unsigned seed, std::size_t halo = 0, int nx = 30, int ny = 20) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * kDp, 0.2 * kDp), vel(-1.0, 1.0), drho(-5.0, 5.0),
      grad(-50.0, 50.0);
  ParticleSet<2> ps;
  const auto n = static_cast<std::size_t>(nx * ny);
  ps.resize(n);
  ps.set_owned(n - halo);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto k = static_cast<std::size_t>(j * nx + i);
      ps.x(0)[k] = 7.0 + (i + 0.5) * kDp + jitter(rng);
      ps.x(1)[k] = (j + 0.5) * kDp + jitter(rng);
      ps.v(0)[k] = vel(rng);
      ps.v(1)[k] = vel(rng);
      ps.rho()[k] = kRho0 + drho(rng);
      ps.p()[k] = kC0 * kC0 * (ps.rho()[k] - kRho0);
      ps.m()[k] = kRho0 * kDp * kDp * (1.0 + 0.1 * ((i + j) % 3));
      ps.grad_rho(0)[k] = grad(rng);
      ps.grad_rho(1)[k] = grad(rng);
      ps.id()[k] = static_cast<ParticleId>(k);
    }
  return ps;
}

CellList<2> cells_for(ParticleSet<2>& ps) {
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(6.9, -0.1), Vec2(7.4, 0.3), 2 * kH), ps.size());
  cl.build(ps);
  return cl;
}

// Every Accumulator output a term list can write, as a flat row.
constexpr int kFields = 17;
std::array<double, kFields> flat(const Accumulator<2>& a) {
  return {a.a[0],  a.a[1],  a.drho,  a.num,   a.den,   a.M[0], a.M[1], a.M[2], a.gc[0],
          a.gc[1], a.gr[0], a.gr[1], a.gt[0], a.gt[1], 0.0,    0.0,    0.0};
}
const char* kNames[kFields] = {"ax",  "ay",  "drho", "num", "den", "Mxx", "Mxy", "Myy", "gcx",
                               "gcy", "grx", "gry",  "gtx", "gty", "",    "",    ""};

// Terms whose every output is the magnitude of the inner terms' share: the
// reference loop over them gives each sum's scale, sum |share|.
template <class Terms>
struct Magnitudes {
  static constexpr bool needs_W = Terms::needs_W;
  static constexpr unsigned outputs = Terms::outputs;
  static constexpr unsigned inputs = Terms::inputs;
  Terms terms;
  template <class R>
  void operator()(const FieldView<2, R>& f, int a, int b, const PairGeom<2, R>& g, Accumulator<2, R>& acc) const {
    Accumulator<2, R> t;
    terms(f, a, b, g, t);
    auto add = [](R& to, R v) { to += std::abs(v); };
    for (int d = 0; d < 2; ++d) {
      add(acc.a[d], t.a[d]);
      add(acc.gc[d], t.gc[d]);
      add(acc.gr[d], t.gr[d]);
      add(acc.gt[d], t.gt[d]);
    }
    add(acc.drho, t.drho);
    add(acc.num, t.num);
    add(acc.den, t.den);
    for (int k = 0; k < 3; ++k) add(acc.M[k], t.M[k]);
  }
};

using Rows = std::vector<std::array<double, kFields>>;

template <class Kernel, class Terms>
Rows single(const ParticleSet<2>& ps, const CellList<2>& cl, const Kernel& k, const Terms& t, Threading th) {
  Rows r(ps.owned());
  pair_loop_single<2>(
      cl, field_view(ps), k, t, [&](std::size_t a, const Accumulator<2>& acc) { r[a] = flat(acc); }, th);
  return r;
}

template <class Kernel, class Terms>
Rows reference(const ParticleSet<2>& ps, const Kernel& k, const Terms& t) {
  Rows r(ps.owned());
  reference_pair_loop<2>(ps.owned(), ps.size(), field_view(ps), k, t,
                         [&](std::size_t a, const Accumulator<2>& acc) { r[a] = flat(acc); });
  return r;
}

// |single - double| <= tol * sum |share| for every particle and output.
// Float rounds each input and each operation to within 2^-24 = 6e-8 of
// itself; a share is some fifteen operations, so its error is about 1e-6 of
// its size, except where it takes a difference of nearly equal inputs: the
// density differences of the diffusion and of the density gradient's sum,
// (rho_a - rho_b) with rho ~ 1000 and differences of ~ 5 here, lose the
// ratio, about 200: 1e-5 of the share (measured: at most 2.5e-5 of the
// scale with delta-plus's terms, 4e-7 with the conventional scheme's).
// tol = 1e-4 leaves a margin of four; a pair missed or counted twice moves
// a sum by a whole share, about 1/45 of the scale at h = 2 dp, 200 times the
// tolerance, and positions staged as absolute coordinates (7 m here) fail it.
template <class Kernel, class Terms>
void expect_within_float_rounding(const ParticleSet<2>& ps, const CellList<2>& cl, const Kernel& k, const Terms& t) {
  const Rows got = single(ps, cl, k, t, Threading::serial);
  const Rows ref = reference(ps, k, t);
  const Rows scale = reference(ps, k, Magnitudes<Terms>{t});
  double worst = 0.0;
  for (std::size_t a = 0; a < ps.owned(); ++a)
    for (int c = 0; c < kFields; ++c) {
      if (scale[a][c] == 0.0) {
        ASSERT_EQ(got[a][c], 0.0) << kNames[c] << " of particle " << a;
        continue;
      }
      const double e = std::abs(got[a][c] - ref[a][c]) / scale[a][c];
      worst = std::max(worst, e);
      ASSERT_LE(e, 1e-4) << kNames[c] << " of particle " << a << ": " << got[a][c] << " against " << ref[a][c];
    }
  // The loop does round in float: identical sums would mean the double loop ran.
  EXPECT_GT(worst, 1e-9);
}

using DeltaPlusTerms = TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>, Continuity<2>,
                                DeltaDiffusion<2, true>, RenormalisationSums<2>, AntiClusteringSum<2>>;
DeltaPlusTerms delta_plus_terms() {
  return {{PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2}, Continuity<2>{},
           DeltaDiffusion<2, true>{0.1, kH, kC0}, RenormalisationSums<2>{},
           AntiClusteringSum<2>{1.0 / WendlandC2<2>{kH}.W(kDp)}}};
}
using ConventionalTerms = TermList<2, PressureSymmetric<2>, ArtificialViscosity<2>, LaminarViscosity<2>, Continuity<2>,
                                   DensityDiffusion<2>, ShepardSums<2>>;
ConventionalTerms conventional_terms() {
  return {{PressureSymmetric<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2}, LaminarViscosity<2>{4.96333, 1e-3, kEta2},
           Continuity<2>{}, DensityDiffusion<2>{0.1, kH, kC0, kRho0, Vec2(0.0, -9.81)}, ShepardSums<2>{}}};
}

}  // namespace

TEST(PairLoopSingle, DeltaPlusPassWithinFloatRoundingOfTheDoubleReference) {
  for (unsigned seed = 1; seed <= 2; ++seed) {
    ParticleSet<2> ps = cloud(seed);
    const CellList<2> cl = cells_for(ps);
    expect_within_float_rounding(ps, cl, WendlandC2<2>{kH}, delta_plus_terms());
  }
}

TEST(PairLoopSingle, ConventionalPassWithinFloatRoundingOfTheDoubleReference) {
  ParticleSet<2> ps = cloud(3);
  const CellList<2> cl = cells_for(ps);
  expect_within_float_rounding(ps, cl, CubicSpline<2>{kH}, conventional_terms());
}

TEST(PairLoopSingle, HaloNeighboursAreStagedLikeOwnedOnes) {
  ParticleSet<2> ps = cloud(4, 150);
  const CellList<2> cl = cells_for(ps);
  expect_within_float_rounding(ps, cl, WendlandC2<2>{kH}, delta_plus_terms());
}

TEST(PairLoopSingle, VectorFormsGiveTheScalarFormsRecordsAndBlocksBitForBit) {
  ParticleSet<2> ps = cloud(5, 100);
  const CellList<2> cl = cells_for(ps);
  const WendlandC2<2> k{kH};
  const auto terms = delta_plus_terms();
  const auto s2 = static_cast<float>(k.support() * k.support());
  int particles = 0;
  for (std::size_t r = 0; r < cl.cells(); ++r) {
    if (cl.begin(r) == cl.end(r)) continue;
    detail::StagedCandidates<2> staged, reference;
    ASSERT_TRUE(staged.gather<DeltaPlusTerms::inputs>(cl, field_view(ps), r));
    ASSERT_TRUE(reference.gather<DeltaPlusTerms::inputs>(cl, field_view(ps), r, true));
    ASSERT_EQ(staged.n, reference.n);
    ASSERT_EQ(staged.self, reference.self);
    for (int c = 0; c < staged.n; ++c)
      for (int e = 0; e < detail::kSFields; ++e)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(staged.rec[c][e]), std::bit_cast<std::uint32_t>(reference.rec[c][e]))
            << "cell " << r << ", candidate " << c << ", field " << e;
    for (auto a = cl.begin(r); a < cl.end(r); ++a, ++particles) {
      const int sa = staged.self + static_cast<int>(a - cl.begin(r));
      detail::SingleGatherer<2, WendlandC2<2>, DeltaPlusTerms> vec(staged, k, terms, s2, sa);
      detail::SingleGatherer<2, WendlandC2<2>, DeltaPlusTerms> ref(staged, k, terms, s2, sa, true);
      vec.candidates();
      vec.flush();
      ref.candidates();
      ref.flush();
      ASSERT_EQ(flat(vec.sum.total()), flat(ref.sum.total())) << "particle " << a;
    }
  }
  EXPECT_EQ(particles, static_cast<int>(ps.owned()));
}

TEST(PairLoopSingle, ThreadCountChangesNoBit) {
  ParticleSet<2> ps = cloud(6, 80);
  const CellList<2> cl = cells_for(ps);
  const WendlandC2<2> k{kH};
  EXPECT_EQ(single(ps, cl, k, delta_plus_terms(), Threading::serial),
            single(ps, cl, k, delta_plus_terms(), Threading::openmp));
}

namespace {
// 120 x 80 particles 2.5 mm apart under cells of 2h = 4 cm: 256 a cell,
// 2,304 a full stencil, past the staging's 1,024.
ParticleSet<2> crowded_cloud() {
  ParticleSet<2> ps = cloud(7, 0, 120, 80);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.x(0)[i] = 7.0 + (ps.x(0)[i] - 7.0) / 4.0;
    ps.x(1)[i] /= 4.0;
  }
  return ps;
}
}  // namespace

TEST(PairLoopSingle, CrowdedStencilRunsTheDoubleLoop) {
  // Crowded cells take the double loop, whose sums are the reference's to
  // double rounding (1e-13 of a sum's shares here; 1e-9 of the sum plus 1 is
  // far from both that and a float sum's 1e-6).
  ParticleSet<2> ps = crowded_cloud();
  const CellList<2> cl = cells_for(ps);
  const WendlandC2<2> k{kH};
  const auto terms = delta_plus_terms();
  detail::StagedCandidates<2> staged;
  std::size_t busiest = 0;
  for (std::size_t r = 0; r < cl.cells(); ++r)
    if (cl.end(r) - cl.begin(r) > cl.end(busiest) - cl.begin(busiest)) busiest = r;
  ASSERT_FALSE(staged.gather<DeltaPlusTerms::inputs>(cl, field_view(ps), busiest));
  const Rows got = single(ps, cl, k, terms, Threading::serial);
  const Rows ref = reference(ps, k, terms);
  for (auto a = cl.begin(busiest); a < cl.end(busiest); ++a)
    for (int c = 0; c < kFields; ++c)
      ASSERT_NEAR(got[a][c], ref[a][c], 1e-9 * (std::abs(ref[a][c]) + 1.0)) << kNames[c] << " of particle " << a;
}

// Density gradients and masses held in float columns
// (ColumnUse::narrow_gradients, narrow_mass, as single-precision runs hold
// them) give the sums of the same values held in double, rounded to float,
// bit for bit: the staging rounds the double ones to the same floats, and a
// crowded cell's double loop reads the float columns (a gradient read from
// the wrong column or particle, or not at all, moves the density rate by its
// whole diffusion share; masses read as one, by a tenth).
TEST(PairLoopSingle, FloatGradientColumnsGiveTheSumsOfTheirValuesInDouble) {
  using PS = ParticleSet<2>;
  for (const bool crowded : {false, true}) {
    PS dbl = crowded ? crowded_cloud() : cloud(8, 60);
    for (std::size_t i = 0; i < dbl.size(); ++i) {
      for (int d = 0; d < 2; ++d) dbl.grad_rho(d)[i] = static_cast<float>(dbl.grad_rho(d)[i]);
      dbl.m()[i] = static_cast<float>(dbl.m()[i]);
    }
    PS nar = dbl;
    ColumnUse use;
    use.narrow_gradients = use.narrow_mass = true;
    nar.use_columns(use);  // the gradients and the masses kept, converted
    ASSERT_TRUE(nar.narrow(PS::kGradRho) && nar.narrow(PS::kGradLag + 1) && nar.narrow(PS::kM));
    for (std::size_t i = 0; i < dbl.size(); ++i) {
      ASSERT_EQ(nar.value(PS::kGradRho + 1, i), dbl.grad_rho(1)[i]);
      ASSERT_EQ(nar.mass(i), dbl.m()[i]);
    }
    const CellList<2> cd = cells_for(dbl), cn = cells_for(nar);
    const WendlandC2<2> k{kH};
    const Rows got = single(nar, cn, k, delta_plus_terms(), Threading::serial);
    EXPECT_EQ(got, single(dbl, cd, k, delta_plus_terms(), Threading::serial)) << (crowded ? "crowded" : "staged");
    EXPECT_EQ(single(nar, cn, k, conventional_terms(), Threading::serial),
              single(dbl, cd, k, conventional_terms(), Threading::serial))
        << (crowded ? "crowded" : "staged");
    // The diffusion's share is there to be lost: without the gradients the
    // sums differ; and so they do with the masses read as one.
    PS same_mass = dbl;
    for (std::size_t i = 0; i < dbl.size(); ++i) {
      for (int d = 0; d < 2; ++d) dbl.grad_rho(d)[i] = 0.0;
      same_mass.m()[i] = kRho0 * kDp * kDp;
    }
    EXPECT_NE(got, single(dbl, cd, k, delta_plus_terms(), Threading::serial));
    EXPECT_NE(got, single(same_mass, cells_for(same_mass), k, delta_plus_terms(), Threading::serial));
  }
}

// A set without mass and pressure columns (ColumnUse::mass, pressure: every
// particle weighs the same, the pressure is eq. (10) of the density) gives
// the sums of the set with the columns, bit for bit: in the staged records
// (the vector form works eq. (10) out four at a time, the scalar form one),
// in a crowded cell's double loop and on the reference loop. A uniform mass
// off by a part in a million (some twenty of float's ulps: the staging
// rounds the mass to float) moves the sums, and so does, in the double
// loops, a pressure worked out otherwise than eq. (10) is (c2 rho - c2 rho0
// rounds differently in double; the staged float of either is the same).
TEST(PairLoopSingle, UniformMassAndEquationTenPressureGiveTheColumnsSums) {
  using PS = ParticleSet<2>;
  const double m0 = kRho0 * kDp * kDp, c2 = kC0 * kC0;
  for (const bool crowded : {false, true}) {
    PS cols = crowded ? crowded_cloud() : cloud(9, 60);
    for (std::size_t i = 0; i < cols.size(); ++i) cols.m()[i] = m0;
    PS derived = cols;
    derived.set_uniform_mass(m0);
    derived.set_equation_of_state(c2, kRho0);
    ColumnUse use;
    use.mass = use.pressure = false;
    derived.use_columns(use);
    ASSERT_FALSE(derived.in_use(PS::kM) || derived.in_use(PS::kP));
    EXPECT_EQ(derived.column_bytes(), cols.column_bytes() - 16u);
    const CellList<2> cc = cells_for(cols), cd = cells_for(derived);
    const WendlandC2<2> k{kH};
    const char* where = crowded ? "crowded" : "staged";
    if (!crowded)
      for (std::size_t r = 0; r < cd.cells(); ++r) {
        if (cd.begin(r) == cd.end(r)) continue;
        for (const bool scalar : {false, true}) {
          detail::StagedCandidates<2> a, b;
          ASSERT_TRUE(a.gather<DeltaPlusTerms::inputs>(cc, field_view(cols), r, scalar));
          ASSERT_TRUE(b.gather<DeltaPlusTerms::inputs>(cd, field_view(derived), r, scalar));
          ASSERT_EQ(a.n, b.n);
          for (int c = 0; c < a.n; ++c)
            for (int e = 0; e < detail::kSFields; ++e)
              ASSERT_EQ(std::bit_cast<std::uint32_t>(a.rec[c][e]), std::bit_cast<std::uint32_t>(b.rec[c][e]))
                  << "cell " << r << ", candidate " << c << ", field " << e << (scalar ? ", scalar" : ", vector");
        }
      }
    const Rows got = single(derived, cd, k, delta_plus_terms(), Threading::serial);
    EXPECT_EQ(got, single(cols, cc, k, delta_plus_terms(), Threading::serial)) << where;
    EXPECT_EQ(single(derived, cd, k, conventional_terms(), Threading::serial),
              single(cols, cc, k, conventional_terms(), Threading::serial))
        << where;
    if (!crowded) {
      EXPECT_EQ(reference(derived, k, delta_plus_terms()), reference(cols, k, delta_plus_terms()));
    }
    // The columns' values are what the sums read: another mass moves them.
    derived.set_uniform_mass(m0 * (1.0 + 1e-6));
    EXPECT_NE(got, single(derived, cd, k, delta_plus_terms(), Threading::serial)) << where;
  }
}
