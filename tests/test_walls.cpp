// Walls (core/geometry/walls.hpp): the repulsive layer of eq. (13), the
// radial push at convex vertices, loss detection behind a wall, the per-cell
// feature lists against the all-features reference, and a moving line.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/walls.hpp"
#include "core/particles/cell_list.hpp"

using namespace reefsph;

namespace {

// d = 1 mm, beta = 1, c0 = 20 m/s: stiffness (beta c0)^2 / d^2 = 4e8 1/s^2.
const WallLayer kLayer{1.0e-3, 1.0, 20.0};

Walls floor_only() { return Walls({{"floor", {Vec2(-1.0, 0.0), Vec2(1.0, 0.0)}}}, kLayer); }

// Relative tolerance of a force built from a handful of products: a few ulps.
constexpr double kRel = 1e-12;

}  // namespace

TEST(Walls, LayerForceIsEquationThirteen) {
  const Walls w = floor_only();
  const double d = kLayer.d, k = kLayer.stiffness();
  EXPECT_DOUBLE_EQ(k, 4.0e8);
  for (const double y : {0.1 * d, 0.5 * d, 0.9 * d}) {
    const auto c = w.contact_all(Vec2(0.2, y));
    // a_n = (beta c0)^2 / d^2 * s, s = d - distance, along the left normal
    // of the floor drawn left to right (up, into the water).
    EXPECT_NEAR(c.acc.y(), k * (d - y), kRel * k * d) << y;
    EXPECT_EQ(c.acc.x(), 0.0);  // free slip: no tangential force
    EXPECT_NEAR(c.energy, 0.5 * k * (d - y) * (d - y), kRel * k * d * d);
    EXPECT_FALSE(c.lost);
  }
  // Outside the layer, and past the segment's ends, nothing acts.
  EXPECT_EQ(w.contact_all(Vec2(0.2, 1.01 * d)).acc.norm(), 0.0);
  EXPECT_EQ(w.contact_all(Vec2(1.0 + 0.5 * d, 0.5 * d)).acc.norm(), 0.0);
}

TEST(Walls, ConvexVertexPushesRadially) {
  // A step down to the right: along the top, then down its face. Beyond the
  // corner (x > 0, y > 0) neither segment's layer reaches: the vertex pushes
  // radially with the same law, so no particle slips round the corner.
  const Walls w({{"step", {Vec2(-1.0, 0.0), Vec2(0.0, 0.0), Vec2(0.0, -1.0)}}}, kLayer);
  const double d = kLayer.d, k = kLayer.stiffness();
  const Vec2 x(0.3 * d, 0.4 * d);  // r = 0.5 d
  const auto c = w.contact_all(x);
  const double r = x.norm();
  EXPECT_NEAR(c.acc.norm(), k * (d - r), kRel * k * d);
  EXPECT_NEAR(c.acc.normalized().dot(x.normalized()), 1.0, 1e-12);
  EXPECT_NEAR(c.energy, 0.5 * k * (d - r) * (d - r), kRel * k * d * d);
  // Over the top, left of the corner, only the top segment acts.
  const auto top = w.contact_all(Vec2(-0.5 * d, 0.25 * d));
  EXPECT_NEAR(top.acc.y(), k * 0.75 * d, kRel * k * d);
  EXPECT_EQ(top.acc.x(), 0.0);
}

TEST(Walls, ConcaveCornerPushesFromBothWalls) {
  // The corner of a tank (down the left wall, along the floor): both layers
  // overlap there and both push, out of the corner.
  const Walls w({{"tank", {Vec2(0.0, 1.0), Vec2(0.0, 0.0), Vec2(1.0, 0.0)}}}, kLayer);
  const double d = kLayer.d, k = kLayer.stiffness();
  const auto c = w.contact_all(Vec2(0.25 * d, 0.5 * d));
  EXPECT_NEAR(c.acc.x(), k * 0.75 * d, kRel * k * d);
  EXPECT_NEAR(c.acc.y(), k * 0.5 * d, kRel * k * d);
}

TEST(Walls, ParticleMoreThanALayerBehindIsLost) {
  const Walls w = floor_only();
  const double d = kLayer.d, k = kLayer.stiffness();
  // Inside the wall but within d of its face: pushed back out, not lost.
  const auto in = w.contact_all(Vec2(0.0, -0.5 * d));
  EXPECT_FALSE(in.lost);
  EXPECT_NEAR(in.acc.y(), k * 1.5 * d, kRel * k * d);
  // Between d and 2d behind the face: gone through the wall.
  EXPECT_TRUE(w.contact_all(Vec2(0.0, -1.5 * d)).lost);
  // Beyond 2d the particle is taken to be on the far side of a solid at least
  // 2d thick (walls.hpp), out of this wall's reach.
  const auto far = w.contact_all(Vec2(0.0, -2.5 * d));
  EXPECT_FALSE(far.lost);
  EXPECT_EQ(far.acc.norm(), 0.0);
}

TEST(Walls, CellListsFindWhatTheReferenceFinds) {
  // A reef-like bed with slopes and convex and concave vertices; every point
  // near it gets the same force from the per-cell feature lists as from
  // testing every feature (the same terms in the same order: equal bits).
  const double d = 0.005;
  const WallLayer layer{d, 1.0, 20.0};
  Walls w({{"bed",
            {Vec2(0.0, 0.5), Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(1.3, 0.1), Vec2(1.6, 0.1), Vec2(1.8, 0.0),
             Vec2(2.5, 0.0), Vec2(2.5, 0.5)}}},
          layer);
  const double cell = 0.02;
  const auto grid = Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(2.6, 0.6), cell);
  CellList<2> cells;
  cells.setup(grid, 16);
  w.bind(cells);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.02, 2.52), uy(-0.02, 0.15);
  int touched = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 x(ux(rng), uy(rng));
    const auto a = w.contact(x, cells.rank_of_point(x));
    const auto b = w.contact_all(x);
    ASSERT_EQ(a.acc.x(), b.acc.x()) << x.transpose();
    ASSERT_EQ(a.acc.y(), b.acc.y()) << x.transpose();
    ASSERT_EQ(a.energy, b.energy);
    ASSERT_EQ(a.lost, b.lost);
    touched += b.acc.norm() > 0.0 ? 1 : 0;
  }
  EXPECT_GT(touched, 100);  // the sample does reach into the layers
}

TEST(Walls, NearListsFindWhatOneCellOfEverythingFinds) {
  // keep_off() and mirrors() read the lists of features within `near` of
  // each cell (segments, then vertices, in stored order); bound to a grid of
  // one cell, whose list is every feature, they must give the same bits at
  // every point (a feature left out of a cell's list, or listed out of
  // order, changes a shift or a mirror).
  const double d = 0.005, near = 0.03;
  const WallLayer layer{d, 1.0, 20.0};
  const std::vector<Polyline> lines{{"bed",
                                     {Vec2(0.0, 0.5), Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(1.3, 0.1), Vec2(1.6, 0.1),
                                      Vec2(1.8, 0.0), Vec2(2.5, 0.0), Vec2(2.5, 0.5)}}};
  Walls fine(lines, layer), one(lines, layer);
  CellList<2> cells, single;
  cells.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(2.6, 0.6), 0.02), 16);
  single.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(2.6, 0.6), 3.0), 16);
  ASSERT_EQ(single.cells(), 1u);
  fine.bind(cells, near);
  one.bind(single, near);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.02, 2.52), uy(-0.02, 0.15), ud(-1e-3, 1e-3);
  int kept_off = 0, mirrored = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 x(ux(rng), uy(rng)), dr(ud(rng), ud(rng));
    const Vec2 a = fine.keep_off(x, cells.rank_of_point(x), dr), b = one.keep_off(x, 0, dr);
    ASSERT_EQ(a.x(), b.x()) << x.transpose();
    ASSERT_EQ(a.y(), b.y()) << x.transpose();
    kept_off += a != dr ? 1 : 0;
    const auto ma = fine.mirrors(x, cells.rank_of_point(x)), mb = one.mirrors(x, 0);
    ASSERT_EQ(ma.count, mb.count) << x.transpose();
    for (int k = 0; k < ma.count; ++k) {
      ASSERT_EQ(ma.m[k].p0, mb.m[k].p0) << x.transpose();
      ASSERT_EQ(ma.m[k].n, mb.m[k].n) << x.transpose();
    }
    mirrored += ma.count > 0 ? 1 : 0;
  }
  EXPECT_GT(kept_off, 100);  // the sample does reach the walls, their segments and their vertices
  EXPECT_GT(mirrored, 100);
}

TEST(Walls, MovedLineActsWhereItWasMoved) {
  // A paddle moved by an offset pushes exactly like a paddle built there.
  const double d = kLayer.d;
  Walls moving({{"paddle", {Vec2(0.0, 1.0), Vec2(0.0, 0.0)}}}, kLayer);
  moving.make_moving(0);
  moving.move(0, Vec2(0.01, 0.0));
  const Walls built({{"paddle", {Vec2(0.01, 1.0), Vec2(0.01, 0.0)}}}, kLayer);
  for (const double x : {0.01 + 0.2 * d, 0.01 + 0.7 * d, 0.01 - 1.5 * d}) {
    const Vec2 p(x, 0.5);
    const auto a = moving.contact_all(p), b = built.contact_all(p);
    EXPECT_NEAR(a.acc.x(), b.acc.x(), kRel * kLayer.stiffness() * d) << x;
    EXPECT_EQ(a.lost, b.lost);
  }
  EXPECT_GT(moving.contact_all(Vec2(0.01 + 0.5 * d, 0.5)).acc.x(), 0.0);  // water on the right of a downward line
  EXPECT_EQ(moving.find("paddle"), 0);
  EXPECT_EQ(moving.find("no-such-line"), -1);
}

TEST(Walls, MovingLineSkippedOnlyBeyondItsReach) {
  // A moving line is tested for every particle, skipped where its bounding
  // box grown by the reach of each check shows none can act: its contact,
  // mirrors (and mirrored(), which tells whether there are any without
  // building them) and keep_off must be bit for bit those of the same line built
  // where it was moved to (static, found through the per-cell lists), for
  // points all around it, behind it (the loss check reaches 2d) and beyond
  // the kernel's reach. The points are binary fractions, so the moved line's
  // points equal the built one's exactly.
  const double d = 0.005, near = 0.04;
  const WallLayer layer{d, 1.0, 20.0};
  const Vec2 offset(0.25, 0.0);
  const std::vector<Vec2> pts{Vec2(0.0, 0.5), Vec2(0.0, 0.125), Vec2(0.0625, 0.0)};  // convex as seen from x > 0
  std::vector<Vec2> there;
  for (const auto& p : pts) there.push_back(p + offset);
  Walls moving({{"paddle", pts}}, layer);
  moving.make_moving(0);
  moving.move(0, offset);
  Walls built({{"paddle", there}}, layer);
  CellList<2> cells;
  cells.setup(Grid<2>::cover(Vec2(0.0, -0.2), Vec2(0.6, 0.7), near), 1);
  moving.bind(cells, near);
  built.bind(cells, near);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.1, 0.45), uy(-0.15, 0.65);
  int pushed = 0, lost = 0, mirrored = 0, kept = 0;
  for (int i = 0; i < 40000; ++i) {
    const Vec2 x(ux(rng), uy(rng));
    const std::size_t cell = cells.rank_of_point(x);
    const auto a = moving.contact(x, cell), b = built.contact(x, cell);
    ASSERT_EQ(a.acc, b.acc) << x.transpose();
    ASSERT_EQ(a.energy, b.energy);
    ASSERT_EQ(a.lost, b.lost);
    const auto ma = moving.mirrors(x, cell), mb = built.mirrors(x, cell);
    ASSERT_EQ(ma.count, mb.count) << x.transpose();
    ASSERT_EQ(moving.mirrored(x, cell), ma.count > 0) << x.transpose();
    ASSERT_EQ(built.mirrored(x, cell), mb.count > 0) << x.transpose();
    for (int k = 0; k < ma.count; ++k) {
      ASSERT_EQ(ma.m[k].p0, mb.m[k].p0);
      ASSERT_EQ(ma.m[k].n, mb.m[k].n);
    }
    const Vec2 dr(-1e-6, -2e-6);
    const Vec2 ka = moving.keep_off(x, cell, dr), kb = built.keep_off(x, cell, dr);
    ASSERT_EQ(ka, kb) << x.transpose();
    pushed += b.acc.norm() > 0.0 ? 1 : 0;
    lost += b.lost ? 1 : 0;
    mirrored += mb.count > 0 ? 1 : 0;
    kept += kb != dr ? 1 : 0;
  }
  // The sample reaches every check's band (40,000 points over 0.35 x 0.8 m:
  // about 140 a square centimetre).
  EXPECT_GT(pushed, 100);
  EXPECT_GT(lost, 100);
  EXPECT_GT(mirrored, 1000);
  EXPECT_GT(kept, 1000);
}

// keep_off: within `near` of a wall a shift loses its part into the wall and
// keeps the rest; beyond `near` it is untouched; in a concave corner (a box)
// both walls' parts go. Exact: one projection on an axis-aligned normal.
TEST(Walls, KeepOffDropsOnlyThePartIntoTheWall) {
  Walls w({{"box", {Vec2(0.0, 1.0), Vec2(0.0, 0.0), Vec2(2.0, 0.0)}}}, kLayer);
  const double near = 0.03;
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(2.1, 1.1), near), 1);
  w.bind(cl, near);
  auto at = [&](const Vec2& x, const Vec2& dr) { return w.keep_off(x, cl.rank_of_point(x), dr); };
  // Above the floor, away from the side wall: the downward part goes.
  EXPECT_EQ(at(Vec2(1.0, 0.02), Vec2(1e-6, -2e-6)), Vec2(1e-6, 0.0));
  EXPECT_EQ(at(Vec2(1.0, 0.02), Vec2(1e-6, 2e-6)), Vec2(1e-6, 2e-6));
  // Beyond `near` nothing changes.
  EXPECT_EQ(at(Vec2(1.0, 0.04), Vec2(1e-6, -2e-6)), Vec2(1e-6, -2e-6));
  // In the corner both the leftward and the downward parts go.
  EXPECT_EQ(at(Vec2(0.01, 0.01), Vec2(-1e-6, -2e-6)), Vec2(0.0, 0.0));
  // Without `near` in bind(), keep_off is the identity.
  Walls plain({{"box", {Vec2(0.0, 1.0), Vec2(0.0, 0.0), Vec2(2.0, 0.0)}}}, kLayer);
  plain.bind(cl);
  EXPECT_EQ(plain.keep_off(Vec2(1.0, 0.02), cl.rank_of_point(Vec2(1.0, 0.02)), Vec2(0, -1e-6)), Vec2(0, -1e-6));
}
