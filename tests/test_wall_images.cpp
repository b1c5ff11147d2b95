// The wall images' scan (wall_ghosts.hpp): its screen, which tests each
// candidate against the particle's own image instead of imaging every
// candidate, must find the images the plain scan finds, in the same order,
// so the same sums to the bit, also in a corner whose walls meet at 75
// degrees (where the two reflections do not commute, so the screen's point
// must be a's image through the walls in the reverse order).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/geometry/walls.hpp"
#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_terms.hpp"
#include "core/physics/wall_ghosts.hpp"

using namespace reefsph;

namespace {
constexpr double kRho0 = 1000.0, kC0 = 20.0, kDp = 0.01, kH = 2.0 * kDp;
}  // namespace

TEST(WallImages, ScreenedScanGivesThePlainScansSumsBitwise) {
  // A floor and a side wall leaning out at 75 degrees from it; the water a
  // jittered lattice in front of both, at least half a dp from them.
  const double lean = 75.0 * M_PI / 180.0;
  const Vec2 top(-0.4 * std::cos(lean), 0.4 * std::sin(lean));
  const Walls walls({{"tank", {top, Vec2(0.0, 0.0), Vec2(1.0, 0.0)}}}, WallLayer{0.5 * kDp, 1.0, kC0});
  const Vec2 side_n = Vec2(-top.y(), top.x()).normalized() * -1.0;  // into the water
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.2 * kDp, 0.2 * kDp), unit(-1.0, 1.0);
  ParticleSet<2> ps;
  std::vector<Vec2> xs;
  for (int j = 0; j < 15; ++j)
    for (int i = -10; i < 40; ++i) {
      const Vec2 x((i + 0.5) * kDp + jitter(rng), (j + 0.5) * kDp + jitter(rng));
      if (x.y() < 0.5 * kDp || x.dot(side_n) < 0.5 * kDp) continue;
      xs.push_back(x);
    }
  const std::size_t n = xs.size();
  ps.resize(n);
  ps.set_owned(n);
  for (std::size_t k = 0; k < n; ++k) {
    ps.x(0)[k] = xs[k].x();
    ps.x(1)[k] = xs[k].y();
    ps.v(0)[k] = 0.05 * unit(rng);
    ps.v(1)[k] = 0.05 * unit(rng);
    ps.p()[k] = kRho0 * 9.81 * (0.15 - xs[k].y()) * (1.0 + 0.1 * unit(rng));
    ps.rho()[k] = kRho0 + ps.p()[k] / (kC0 * kC0);
    ps.m()[k] = kRho0 * kDp * kDp;
    ps.id()[k] = static_cast<ParticleId>(k);
  }
  CellList<2> cells;
  cells.setup(Grid<2>::cover(Vec2(-0.2, -0.1), Vec2(0.5, 0.3), 2 * kH), n);
  cells.build(ps);
  Walls bound = walls;
  bound.bind(cells, 2 * kH);
  const GhostFluid fluid{kRho0, kC0, Vec2(0.0, -9.81)};
  const WendlandC2<2> k(kH);
  const TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>, Continuity<2>, RenormalisationSums<2>> terms{
      {PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, 0.01 * kH * kH}, {}, {}}};
  const auto f = field_view(ps);
  int with_images = 0, corners = 0, images = 0;
  for (std::size_t a = 0; a < ps.size(); ++a) {
    const Vec2 x(ps.x(0)[a], ps.x(1)[a]);
    const auto mir = bound.mirrors(x, cells.cell_of(a));
    if (mir.count == 0) continue;
    ++with_images;
    corners += mir.count == 2 ? 1 : 0;
    std::uint32_t e1[256], e2[256];
    detail::ImageRecord r1{e1, 256}, r2{e2, 256};
    const Accumulator<2> s = ghost_sums(cells, f, k, terms, a, mir, fluid, &r1);
    const Accumulator<2> p = ghost_sums<false>(cells, f, k, terms, a, mir, fluid, &r2);
    ASSERT_EQ(r1.n, r2.n) << "particle at " << x.transpose();
    images += r1.n;
    for (int i = 0; i < r1.n; ++i) ASSERT_EQ(e1[i], e2[i]);
    for (int d = 0; d < 2; ++d) {
      ASSERT_EQ(s.a[d], p.a[d]);
      ASSERT_EQ(s.gc[d], p.gc[d]);
      ASSERT_EQ(s.gr[d], p.gr[d]);
    }
    ASSERT_EQ(s.drho, p.drho);
    for (int c = 0; c < kSym<2>; ++c) ASSERT_EQ(s.M[c], p.M[c]);
  }
  // The sample has particles along both walls (the four rows within the
  // kernel's reach of the floor, about 180) and in the corner's wedge, with
  // about six images each (from about 20 at the wall to none at 2h).
  EXPECT_GT(with_images, 150);
  EXPECT_GT(corners, 10);
  EXPECT_GT(images, 3 * with_images);
}
