// Particle regularisation terms (regularise.hpp, pair_terms.hpp): the
// renormalised gradient reproduces a linear field exactly, also where the
// kernel is cut; lambda tells the interior from the free surface; the shift
// moves a displaced particle back towards its lattice node and only along the
// surface on the surface row; delta-SPH diffusion vanishes on a linear
// density field with Antuono's correction and not without it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"
#include "core/physics/regularise.hpp"
#include "core/physics/wall_ghosts.hpp"
#include "core/scene/scene.hpp"

using namespace reefsph;

namespace {

constexpr double kRho0 = 1000.0, kC0 = 20.0, kDp = 0.01, kH = 1.5 * kDp;
constexpr int kNx = 30, kNy = 16;

// A square lattice block kNx x kNy with free edges on every side (an
// isolated block: the top rows stand for a free surface), and density
// rho0 + grad . x.
ParticleSet<2> block(double gx, double gy) {
  ParticleSet<2> ps;
  const std::size_t n = static_cast<std::size_t>(kNx * kNy);
  ps.resize(n);
  ps.set_owned(n);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * kNx + i);
      ps.x(0)[k] = (i + 0.5) * kDp;
      ps.x(1)[k] = (j + 0.5) * kDp;
      ps.rho()[k] = kRho0 + gx * ps.x(0)[k] + gy * ps.x(1)[k];
      ps.m()[k] = ps.rho()[k] * kDp * kDp;  // volumes dp^2
      ps.id()[k] = static_cast<ParticleId>(k);
    }
  return ps;
}

std::size_t at(int i, int j) { return static_cast<std::size_t>(j * kNx + i); }

struct Sums {
  std::vector<Accumulator<2>> acc;
};

Sums renormalisation_sums(const ParticleSet<2>& ps) {
  const WendlandC2<2> k(kH);
  Sums s;
  s.acc.resize(ps.size());
  const TermList<2, RenormalisationSums<2>, AntiClusteringSum<2>> t{{RenormalisationSums<2>{}, {1.0 / k.W(kDp)}}};
  reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, t,
                         [&](std::size_t a, const Accumulator<2>& acc) { s.acc[a] = acc; });
  return s;
}

}  // namespace

// Bonet & Lok's renormalisation makes the gradient of a linear field exact
// for any particle with an invertible M: the error is rounding only (1e-9
// relative to the gradient is a hundred thousand times the double-precision
// error of sums of ~30 terms of size rho dp / h).
TEST(Regularise, RenormalisedGradientOfALinearFieldIsExactAlsoAtTheEdges) {
  const double gx = 10.0, gy = -1000.0 * 9.81 / (kC0 * kC0);  // kg/m^4: hydrostatic, tilted
  const auto ps = block(gx, gy);
  const auto s = renormalisation_sums(ps);
  int checked = 0;
  for (std::size_t a = 0; a < ps.size(); ++a) {
    const Renormalised r = renormalise(s.acc[a].M);
    if (!r.invertible) continue;
    const Vec2 g = density_gradient(s.acc[a], r);
    EXPECT_NEAR(g.x(), gx, 1e-9 * std::abs(gy)) << "particle " << a;
    EXPECT_NEAR(g.y(), gy, 1e-9 * std::abs(gy)) << "particle " << a;
    ++checked;
  }
  // Every particle of the block has a support at least a quarter full.
  EXPECT_EQ(checked, static_cast<int>(ps.size()));
}

// lambda is 1 for a full, regular support (to the lattice sum's accuracy
// for 2h = 3 dp, measured 0.4%; 2% allowed), and the free-surface row, with
// half a support, reads about 0.5 (Marrone et al. 2010 use 0.2 for isolated
// particles and 0.75 to flag surface candidates).
TEST(Regularise, LambdaIsOneInsideAndAboutAHalfOnTheSurfaceRow) {
  const auto ps = block(0.0, 0.0);
  const auto s = renormalisation_sums(ps);
  const double inside = renormalise(s.acc[at(15, 8)].M).lambda;
  const double surface = renormalise(s.acc[at(15, kNy - 1)].M).lambda;
  const double second = renormalise(s.acc[at(15, kNy - 2)].M).lambda;
  EXPECT_NEAR(inside, 1.0, 0.02);
  EXPECT_GT(surface, 0.3);
  EXPECT_LT(surface, 0.6);
  EXPECT_GT(second, surface);
  EXPECT_LT(second, 1.0);
}

// The scene's default threshold for the tangential-only shift takes the
// two rows under the free surface (lambda 0.50 and 0.84 here) and leaves the
// full support (0.997) alone: with a threshold between the two rows the
// second row shifted up towards the sparse surface and the water body rose.
TEST(Regularise, DefaultSurfaceThresholdTakesTheTwoRowsUnderTheSurface) {
  Config c = Config::from_string(
      "[time]\nend = 0.1\n[particles]\ndp = 0.01\n[scheme]\nname = \"delta-plus\"\n"
      "[[water]]\npolygon = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]\n",
      "t.toml");
  const double threshold = read_scene(c).scheme.shifting_surface_lambda;
  const auto s = renormalisation_sums(block(0.0, 0.0));
  EXPECT_LT(renormalise(s.acc[at(15, kNy - 1)].M).lambda, threshold);
  EXPECT_LT(renormalise(s.acc[at(15, kNy - 2)].M).lambda, threshold);
  EXPECT_GT(renormalise(s.acc[at(15, kNy - 4)].M).lambda, threshold);
  EXPECT_GT(renormalise(s.acc[at(15, 8)].M).lambda, threshold);
}

// A particle displaced from its node by 0.2 dp is shifted back towards it:
// the shift is within 10 degrees of the way back and smaller than the
// displacement (shifting diffuses, it must not overshoot).
TEST(Regularise, ShiftMovesADisplacedParticleBackTowardsItsNode) {
  auto ps = block(0.0, 0.0);
  const std::size_t a = at(15, 8);
  const Vec2 offset(0.15 * kDp, -0.1 * kDp);
  ps.x(0)[a] += offset.x();
  ps.x(1)[a] += offset.y();
  const auto s = renormalisation_sums(ps);
  for (const double tensile : {0.0, 0.2}) {
    const ShiftRule rule{4.0, tensile, kH, 0.75, 0.05 * kDp};
    const double speed_dt = 0.5 * 1e-4;  // U dt of a wave: 0.5 m/s over 0.1 ms
    const Vec2 dr = particle_shift(rule, s.acc[a], renormalise(s.acc[a].M), speed_dt);
    const double cosine = dr.dot(-offset) / (dr.norm() * offset.norm());
    EXPECT_GT(cosine, std::cos(10.0 * M_PI / 180.0)) << "R = " << tensile;
    EXPECT_LT(dr.norm(), offset.norm()) << "R = " << tensile;
  }
}

// On the surface row the concentration gradient points down into the water
// and the plain shift would lift the particle off the surface; with lambda
// under the threshold only the part along the surface is kept. The surface
// normal is estimated from the same sums, so the particle's own displacement
// tilts it (by about 7 degrees for 0.2 dp here): what is asserted is that the
// outward motion drops to a tenth of the plain shift's while the particle
// still moves back along the surface.
TEST(Regularise, SurfaceRowShiftsOnlyAlongTheSurface) {
  auto ps = block(0.0, 0.0);
  const std::size_t a = at(15, kNy - 1);
  ps.x(0)[a] += 0.2 * kDp;
  const auto s = renormalisation_sums(ps);
  const Renormalised r = renormalise(s.acc[a].M);
  ASSERT_LT(r.lambda, 0.75);
  const ShiftRule free{4.0, 0.2, kH, 0.0, 1.0};
  const ShiftRule surface{4.0, 0.2, kH, 0.75, 1.0};
  const Vec2 plain = particle_shift(free, s.acc[a], r, 1e-4);
  const Vec2 along = particle_shift(surface, s.acc[a], r, 1e-4);
  EXPECT_GT(plain.y(), 0.0);  // off the surface, outwards
  EXPECT_LT(std::abs(along.y()), 0.1 * plain.y());
  EXPECT_LT(along.x(), 0.0);  // back towards the node
  // Undisplaced, the estimated normal is y to rounding: no outward shift.
  const auto s0 = renormalisation_sums(block(0.0, 0.0));
  const Vec2 still = particle_shift(surface, s0.acc[a], renormalise(s0.acc[a].M), 1e-4);
  EXPECT_LT(std::abs(still.y()), 1e-12);
}

// The step's cap holds.
TEST(Regularise, ShiftIsCapped) {
  auto ps = block(0.0, 0.0);
  const std::size_t a = at(15, 8);
  ps.x(0)[a] += 0.3 * kDp;
  const auto s = renormalisation_sums(ps);
  const ShiftRule rule{4.0, 0.2, kH, 0.75, 0.01 * kDp};
  const Vec2 dr = particle_shift(rule, s.acc[a], renormalise(s.acc[a].M), 10.0);
  EXPECT_NEAR(dr.norm(), 0.01 * kDp, 1e-15);
}

// Antuono's corrected diffusion is zero on a linear density field (to
// rounding: 1e-9 of the plain term's largest value), where the plain
// Molteni-Colagrossi term is not zero at the cut rows (it diffuses the
// hydrostatic profile, by the largest plain value here).
TEST(Regularise, AntuonoDiffusionVanishesOnALinearFieldAndMolteniDoesNot) {
  const double gy = -1000.0 * 9.81 / (kC0 * kC0);  // hydrostatic rho0 g / c0^2, kg/m^4
  auto ps = block(0.0, gy);
  const auto s = renormalisation_sums(ps);
  for (std::size_t a = 0; a < ps.size(); ++a) {
    const Vec2 g = density_gradient(s.acc[a], renormalise(s.acc[a].M));
    ps.grad_rho(0)[a] = g.x();
    ps.grad_rho(1)[a] = g.y();
  }
  const WendlandC2<2> k(kH);
  auto drho = [&](auto term) {
    std::vector<double> out(ps.size());
    const TermList<2, decltype(term)> t{{term}};
    reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, t,
                           [&](std::size_t a, const Accumulator<2>& acc) { out[a] = acc.drho; });
    return out;
  };
  const auto plain = drho(DeltaDiffusion<2, false>{0.1, kH, kC0});
  const auto corrected = drho(DeltaDiffusion<2, true>{0.1, kH, kC0});
  double plain_max = 0.0;
  for (double v : plain) plain_max = std::max(plain_max, std::abs(v));
  ASSERT_GT(plain_max, 0.0);
  EXPECT_GT(std::abs(plain[at(15, kNy - 1)]), 0.1 * plain_max);  // the surface row
  for (std::size_t a = 0; a < ps.size(); ++a) EXPECT_NEAR(corrected[a], 0.0, 1e-9 * plain_max) << "particle " << a;
}

namespace {
// The block's pressure and density hydrostatic under gravity g below a
// surface half a dp above its top row (g = 0: at rest, p = 0), masses rho0 dp^2.
void set_hydrostatic(ParticleSet<2>& ps, double g = 9.81) {
  const double H = kNy * kDp;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.p()[i] = kRho0 * g * (H - ps.x(1)[i]);
    ps.rho()[i] = kRho0 + ps.p()[i] / (kC0 * kC0);
    ps.m()[i] = kRho0 * kDp * kDp;
  }
}

// The block standing on a floor at y = 0 (its bottom row at dp/2) against a
// side wall at x = 0, with hydrostatic pressure below y = kNy dp.
struct Tank {
  ParticleSet<2> ps = block(0.0, 0.0);
  Walls walls{{{"tank", {Vec2(0.0, 1.0), Vec2(0.0, 0.0), Vec2(1.0, 0.0)}}}, WallLayer{0.5 * kDp, 1.0, kC0}};
  CellList<2> cells;
  GhostFluid fluid{kRho0, kC0, Vec2(0.0, -9.81)};
  explicit Tank(bool hydrostatic) {
    if (!hydrostatic) fluid.g = Vec2::Zero();  // images then carry their originals' density exactly
    set_hydrostatic(ps, hydrostatic ? 9.81 : 0.0);
    cells.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(0.5, 0.3), 2 * kH), ps.size());
    cells.build(ps);
    walls.bind(cells, 2 * kH);
  }
  // Pair sums of `terms` plus those of the wall images, per particle id.
  template <class Terms>
  std::vector<Accumulator<2>> sums(const Terms& terms, bool images) const {
    const WendlandC2<2> k(kH);
    std::vector<Accumulator<2>> out(ps.size());
    const auto f = field_view(ps);
    pair_loop<2>(
        cells, f, k, terms,
        [&](std::size_t a, const Accumulator<2>& acc) {
          const Vec2 x(ps.x(0)[a], ps.x(1)[a]);
          const auto mir = walls.mirrors(x, cells.rank_of_point(x));
          out[ps.id()[a]] = images ? plus(acc, ghost_sums(cells, f, k, terms, a, mir, fluid)) : acc;
        },
        Threading::serial);
    return out;
  }
};
}  // namespace

// Mirror images of a lattice in a floor and a side wall are the lattice's
// continuation: the bottom rows and the corner see the renormalisation
// matrix and concentration gradient of the interior, to rounding (1e-9 of
// the uncompleted values); without them the bottom row's M_yy is about 0.6.
TEST(WallGhosts, ImagesCompleteTheKernelOfALatticeInACorner) {
  const Tank t(false);
  const TermList<2, RenormalisationSums<2>> terms{};
  const auto plain = t.sums(terms, false), done = t.sums(terms, true);
  const auto& inside = done[at(15, 8)];
  EXPECT_LT(plain[at(15, 0)].M[2], 0.8);
  for (const auto& [i, j] : {std::pair{15, 0}, {15, 1}, {15, 2}, {0, 5}, {1, 5}, {0, 0}, {1, 1}, {2, 0}}) {
    const auto& s = done[at(i, j)];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.M[k], inside.M[k], 1e-9) << i << "," << j << " M" << k;
    EXPECT_NEAR(s.gc[0], 0.0, 1e-9 * std::abs(plain[at(0, 5)].gc[0])) << i << "," << j;
    EXPECT_NEAR(s.gc[1], 0.0, 1e-9 * std::abs(plain[at(15, 0)].gc[1])) << i << "," << j;
  }
}

// A hydrostatic column in the tank: next to the walls, with the images, the
// pressure term (5) plus gravity leaves what it leaves in the interior at the
// same depth (a residual of about 1% of g that grows with depth: the lattice
// starts with m = rho0 dp^2 at densities raised by the pressure, so volumes
// shrink by rho0 g depth / c0^2), within 0.2% of g, ten times the scatter of
// the interior column about its linear trend. Without the images the cut
// kernel leaves most of g unbalanced in the bottom row.
TEST(WallGhosts, HydrostaticColumnInATankIsInEquilibrium) {
  const Tank t(true);
  const TermList<2, PressureEnergyConsistent<2>> terms{};
  const auto plain = t.sums(terms, false), done = t.sums(terms, true);
  const double g = 9.81;
  EXPECT_GT(std::abs(plain[at(15, 0)].a[1] - g), 0.5 * g);
  // The interior column's residual, linear in the row.
  const double r4 = done[at(15, 4)].a[1] - g, r8 = done[at(15, 8)].a[1] - g;
  auto trend = [&](int j) { return r4 + (r8 - r4) * (j - 4) / 4.0; };
  for (int j = 4; j <= 10; ++j) ASSERT_NEAR(done[at(15, j)].a[1] - g, trend(j), 0.02 * 0.1 * g) << "interior row " << j;
  for (const auto& [i, j] : {std::pair{15, 0}, {15, 1}, {15, 2}, {0, 5}, {1, 5}, {0, 0}, {1, 1}}) {
    EXPECT_NEAR(done[at(i, j)].a[1] - g, trend(j), 0.002 * g) << i << "," << j;
    EXPECT_NEAR(done[at(i, j)].a[0], 0.0, 0.002 * g) << i << "," << j;
  }
}

// The step's later passes replay the images the first one recorded: their
// sums must be bitwise those of a new scan (same images, order and blocks),
// here with velocities changed between the passes as the kick changes them,
// also when the slots overflow (then every pass scans) and after they grow.
TEST(WallGhosts, ReplayedImagesGiveTheScansSumsBitwise) {
  Tank t(true);
  const WendlandC2<2> k(kH);
  const TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>> force{
      {PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, 0.01 * kH * kH}}};
  const TermList<2, Continuity<2>> continuity{};
  WallImages images(2);  // too few slots for the corner: the first step overflows
  for (int step = 0; step < 2; ++step) {
    for (std::size_t a = 0; a < t.ps.size(); ++a) {
      t.ps.v(0)[a] = 0.01 * std::sin(3.0 * static_cast<double>(a + step));
      t.ps.v(1)[a] = 0.01 * std::cos(5.0 * static_cast<double>(a));
    }
    const auto f = field_view(t.ps);
    images.begin_step(t.walls, t.cells, f, t.ps.size(), t.ps.size(), Threading::serial);
    int with_images = 0, replayed = 0;
    for (std::size_t a = 0; a < t.ps.size(); ++a) {
      const int s = images.slot(a);
      const Vec2 x(t.ps.x(0)[a], t.ps.x(1)[a]);
      ASSERT_EQ(s >= 0, t.walls.mirrors(x, t.cells.rank_of_point(x)).count > 0) << "particle " << a;
      if (s < 0) continue;
      ++with_images;
      detail::ImageRecord rec{};
      detail::ImageRecord* r = images.record(s, rec);
      ASSERT_NE(r, nullptr);
      ghost_sums(t.cells, f, k, force, a, images.mirrors(s), t.fluid, r);
      images.recorded(s, rec);
    }
    for (std::size_t a = 0; a < t.ps.size(); ++a) t.ps.v(0)[a] += 0.003;  // the kick
    for (std::size_t a = 0; a < t.ps.size(); ++a) {
      const int s = images.slot(a);
      if (s < 0) continue;
      const Accumulator<2> scan = ghost_sums(t.cells, f, k, continuity, a, images.mirrors(s), t.fluid);
      int count = 0;
      const std::uint32_t* e = images.replay(s, count);
      if (!e) continue;  // overflowed: this step scans
      ++replayed;
      const Accumulator<2> rep = ghost_sums_replay(f, k, continuity, a, images.mirrors(s), t.fluid, e, count);
      ASSERT_EQ(rep.drho, scan.drho) << "particle " << a << ", step " << step;
      const Accumulator<2> fs = ghost_sums(t.cells, f, k, force, a, images.mirrors(s), t.fluid);
      const Accumulator<2> fr = ghost_sums_replay(f, k, force, a, images.mirrors(s), t.fluid, e, count);
      ASSERT_EQ(fr.a[0], fs.a[0]) << "particle " << a;
      ASSERT_EQ(fr.a[1], fs.a[1]) << "particle " << a;
    }
    EXPECT_GT(with_images, 100);
    if (step == 0) {
      EXPECT_LT(replayed, with_images) << "two slots should overflow somewhere";
    } else {
      EXPECT_EQ(replayed, with_images) << "the slots should have grown";
    }
  }
  EXPECT_GT(images.slots(), 2);
}

namespace {
// Every particle's corrected-gradient matrix: the identity, or the blended
// matrix of its sums.
void set_correction(ParticleSet<2>& ps, bool identity) {
  const WendlandC2<2> k(kH);
  const TermList<2, RenormalisationSums<2>, ShepardSums<2>> t{};
  std::vector<std::array<double, 3>> L(ps.size());
  reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, t,
                         [&](std::size_t a, const Accumulator<2>& acc) { L[a] = corrected_matrix(acc); });
  for (std::size_t a = 0; a < ps.size(); ++a)
    for (int c = 0; c < 3; ++c) ps.corr(c)[a] = identity ? (c == 1 ? 0.0 : 1.0) : L[a][c];
}
template <class Term>
std::vector<Vec2> accelerations(const ParticleSet<2>& ps) {
  const WendlandC2<2> k(kH);
  std::vector<Vec2> out(ps.size());
  reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, TermList<2, Term>{},
                         [&](std::size_t a, const Accumulator<2>& acc) { out[a] = Vec2(acc.a[0], acc.a[1]); });
  return out;
}
}  // namespace

// With L = I for every particle the corrected pressure and continuity terms
// are eq. (5) and (9) themselves, bit for bit (their factors 1/2 and 2 are
// exact in binary).
TEST(GradientCorrection, IdentityMatrixGivesEquationFiveExactly) {
  auto ps = block(0.0, 0.0);
  set_hydrostatic(ps);
  ps.x(0)[at(15, 8)] += 0.17 * kDp;  // an irregular neighbourhood somewhere
  set_correction(ps, true);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v(0)[i] = 0.1 * std::sin(3.1 * static_cast<double>(i));
  const auto plain = accelerations<PressureEnergyConsistent<2>>(ps);
  const auto corrected = accelerations<PressureCorrected<2>>(ps);
  const WendlandC2<2> k(kH);
  std::vector<double> drho_plain(ps.size()), drho_corrected(ps.size());
  reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, TermList<2, Continuity<2>>{},
                         [&](std::size_t a, const Accumulator<2>& acc) { drho_plain[a] = acc.drho; });
  reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, TermList<2, ContinuityCorrected<2>>{},
                         [&](std::size_t a, const Accumulator<2>& acc) { drho_corrected[a] = acc.drho; });
  for (std::size_t a = 0; a < ps.size(); ++a) {
    EXPECT_EQ(plain[a].x(), corrected[a].x()) << "particle " << a;
    EXPECT_EQ(plain[a].y(), corrected[a].y()) << "particle " << a;
    EXPECT_EQ(drho_plain[a], drho_corrected[a]) << "particle " << a;
  }
}

// The blended matrix is Bonet & Lok's M^{-1} where the support is full
// (Gamma >= 1), halfway to the identity where it is half full, and the
// identity where M cannot be inverted.
TEST(GradientCorrection, MatrixIsBonetLokWhereTheSupportIsFullAndBlendsWhereItIsNot) {
  Accumulator<2> s;
  s.M[0] = 0.9;
  s.M[1] = 0.1;
  s.M[2] = 0.6;
  const Renormalised r = renormalise(s.M);
  s.den = 1.02;
  auto L = corrected_matrix(s);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(L[c], r.L[c]);
  s.den = 0.5;
  L = corrected_matrix(s);
  EXPECT_DOUBLE_EQ(L[0], 0.5 * r.L[0] + 0.5);
  EXPECT_DOUBLE_EQ(L[1], 0.5 * r.L[1]);
  EXPECT_DOUBLE_EQ(L[2], 0.5 * r.L[2] + 0.5);
  s.M[2] = 0.05;  // lambda under Renormalised::kMinLambda
  s.den = 1.0;
  L = corrected_matrix(s);
  EXPECT_EQ(L[0], 1.0);
  EXPECT_EQ(L[1], 0.0);
  EXPECT_EQ(L[2], 1.0);
}

// Each pair's matrix is the mean of both particles', so the pair forces are
// equal and opposite: the total pressure force of a disordered block sums to
// rounding (1e-12 of the sum of the magnitudes), though every particle has
// its own matrix.
TEST(GradientCorrection, ConservesMomentum) {
  auto ps = block(0.0, 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {  // a deterministic disorder of 0.2 dp
    ps.x(0)[i] += 0.2 * kDp * std::sin(12.9898 * static_cast<double>(i));
    ps.x(1)[i] += 0.2 * kDp * std::sin(78.233 * static_cast<double>(i));
  }
  set_hydrostatic(ps);
  set_correction(ps, false);
  const auto a = accelerations<PressureCorrected<2>>(ps);
  Vec2 total = Vec2::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    total += ps.m()[i] * a[i];
    scale += ps.m()[i] * a[i].norm();
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(total.norm(), 1e-12 * scale);
}

// The corrected pressure and continuity terms share one gradient, so the
// pressure forces' work is what the continuity equation stores as
// compression: with uniform density (where eq. (5)'s (p_a + p_b)/(rho_a
// rho_b) is p_a/rho_a^2 + p_b/rho_b^2) sum m_a v_a . a_a + sum m_a p_a /
// rho_a^2 drho_a/dt is zero to rounding (1e-12 of either sum), as it is for
// the plain pair (5) and (9). The corrected momentum term with the plain
// continuity term misses it by more than 1% of the work: a standing wave
// run that way gained 2.5 times its energy in five periods.
TEST(GradientCorrection, PressureWorkIsStoredAsCompression) {
  auto ps = block(0.0, 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double s = static_cast<double>(i);
    ps.x(0)[i] += 0.2 * kDp * std::sin(12.9898 * s);
    ps.x(1)[i] += 0.2 * kDp * std::sin(78.233 * s);
    ps.v(0)[i] = 0.1 * std::sin(3.1 * s);
    ps.v(1)[i] = 0.1 * std::cos(5.7 * s);
  }
  set_hydrostatic(ps);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.rho()[i] = kRho0;
  set_correction(ps, false);
  const WendlandC2<2> k(kH);
  auto rates = [&](auto pressure, auto continuity) {
    double work = 0.0, stored = 0.0;
    reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, TermList<2, decltype(pressure)>{},
                           [&](std::size_t a, const Accumulator<2>& acc) {
                             work += ps.m()[a] * (ps.v(0)[a] * acc.a[0] + ps.v(1)[a] * acc.a[1]);
                           });
    reference_pair_loop<2>(ps.size(), ps.size(), field_view(ps), k, TermList<2, decltype(continuity)>{},
                           [&](std::size_t a, const Accumulator<2>& acc) {
                             stored += ps.m()[a] * ps.p()[a] / (kRho0 * kRho0) * acc.drho;
                           });
    return std::pair{work, stored};
  };
  const auto [w0, s0] = rates(PressureEnergyConsistent<2>{}, Continuity<2>{});
  const auto [w1, s1] = rates(PressureCorrected<2>{}, ContinuityCorrected<2>{});
  const auto [w2, s2] = rates(PressureCorrected<2>{}, Continuity<2>{});
  ASSERT_GT(std::abs(w0), 0.0);
  EXPECT_LT(std::abs(w0 + s0), 1e-12 * std::abs(w0));
  EXPECT_LT(std::abs(w1 + s1), 1e-12 * std::abs(w1));
  EXPECT_GT(std::abs(w2 + s2), 1e-2 * std::abs(w2));
}
