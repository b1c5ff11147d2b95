// Cell lists: neighbour sets equal brute force (random clouds, particles on
// cell edges and at the support radius); the Morton permutation keeps every
// field of a particle together.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"

using namespace reefsph;

namespace {

using Pairs = std::set<std::pair<std::uint64_t, std::uint64_t>>;

// A pair "term" that records (id_a, id_b) for every pair the loop visits.
struct Recorder {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;  // writes nothing; the loops add zeros
  const ParticleId* id;
  Pairs* out;
  void operator()(const FieldView<2>&, int a, int b, const PairGeom<2>&, Accumulator<2>&) const {
    out->insert({id[a], id[b]});
  }
};

ParticleSet<2> cloud(std::size_t n, double lo, double hi, double cell, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::uniform_int_distribution<int> k(0, static_cast<int>((hi - lo) / cell));
  ParticleSet<2> ps;
  ps.resize(n);
  ps.set_owned(n);
  for (std::size_t i = 0; i < n; ++i) {
    // A third of the particles sit exactly on cell edges in x, y or both.
    double x = u(rng), y = u(rng);
    if (i % 3 == 1) x = lo + k(rng) * cell;
    if (i % 3 == 2) y = lo + k(rng) * cell;
    if (i % 9 == 2) x = lo + k(rng) * cell;
    ps.x(0)[i] = x;
    ps.x(1)[i] = y;
    ps.id()[i] = static_cast<ParticleId>(1000 + (i * 7919) % n);  // ids not in storage order
    ps.m()[i] = 1.0;
    ps.rho()[i] = 1.0;
  }
  return ps;
}

Pairs brute_force(const ParticleSet<2>& ps, double support) {
  Pairs p;
  for (std::size_t a = 0; a < ps.size(); ++a)
    for (std::size_t b = 0; b < ps.size(); ++b) {
      const double dx = ps.x(0)[a] - ps.x(0)[b], dy = ps.x(1)[a] - ps.x(1)[b];
      if (dx * dx + dy * dy < support * support) p.insert({ps.id()[a], ps.id()[b]});
    }
  return p;
}

}  // namespace

TEST(CellList, NeighbourSetsEqualBruteForce) {
  const WendlandC2<2> k{0.05};
  const double cell = k.support();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    ParticleSet<2> ps = cloud(1500, 0.0, 1.0, cell, seed);
    // Add pairs exactly at the support radius and just inside it.
    const std::size_t n0 = ps.size();
    ps.resize(n0 + 4);
    ps.set_owned(n0 + 4);
    const double xs[4] = {0.3, 0.3 + cell, 0.6, 0.6 + cell * (1 - 1e-12)};
    for (int i = 0; i < 4; ++i) {
      ps.x(0)[n0 + i] = xs[i];
      ps.x(1)[n0 + i] = 0.5;
      ps.id()[n0 + i] = static_cast<ParticleId>(9000 + i);
      ps.m()[n0 + i] = ps.rho()[n0 + i] = 1.0;
    }
    const Pairs expected = brute_force(ps, k.support());
    CellList<2> cl;
    cl.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(1.1, 1.1), cell), ps.size());
    cl.build(ps);
    Pairs got;
    pair_loop<2>(
        cl, field_view(ps), k, Recorder{ps.id().data(), &got}, [](std::size_t, const Accumulator<2>&) {},
        Threading::serial);
    EXPECT_EQ(got, expected) << "seed " << seed;
    EXPECT_EQ(got.count({9000, 9001}), 0u) << "a pair at exactly 2h is outside the support";
    EXPECT_EQ(got.count({9002, 9003}), 1u) << "a pair just inside 2h is a neighbour pair";
  }
}

// The stencil is worked out at each call: the 3x3 cells around a cell, x
// fastest, -1 where a neighbour falls outside the grid. That order is the
// pair loops' summation order, so it is checked entry by entry on a grid
// that is not square (n = 5 x 3, every cell an edge or a corner but one).
TEST(CellList, StencilListsTheNeighbourCellsXFastest) {
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(0.0, 0.0), Vec2(0.5, 0.3), 0.1), 16);
  ASSERT_EQ(cl.cells(), 15u);
  std::set<std::size_t> seen;
  for (int cy = 0; cy < 3; ++cy)
    for (int cx = 0; cx < 5; ++cx) {
      const std::size_t r = cl.rank_of({cx, cy});
      seen.insert(r);
      EXPECT_EQ(cl.cell_coords(r), (std::array<int, 2>{cx, cy}));
      const auto st = cl.stencil(r);
      int k = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx, ++k) {
          const int nx = cx + dx, ny = cy + dy;
          const bool inside = nx >= 0 && nx < 5 && ny >= 0 && ny < 3;
          const std::int32_t want = inside ? static_cast<std::int32_t>(cl.rank_of({nx, ny})) : -1;
          EXPECT_EQ(st[static_cast<std::size_t>(k)], want) << "cell (" << cx << ", " << cy << "), entry " << k;
        }
    }
  EXPECT_EQ(seen.size(), 15u);
}

TEST(CellList, SortKeepsFieldsTogetherAndOrdersByCellThenId) {
  const double cell = 0.1;
  ParticleSet<2> ps = cloud(3000, 0.0, 2.0, cell, 42);
  auto tag = [](std::uint64_t id, int c) { return static_cast<double>(id) * 10.0 + c; };
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (int c = ParticleSet<2>::kV; c < ParticleSet<2>::kNumCarried; ++c) ps.col(c)[i] = tag(ps.id()[i], c);
  // The carried columns follow the sort; the step-local ones (after
  // kNumCarried) are recomputed after it, every step.
  // Remember each id's position to check the positions moved with it.
  std::map<std::uint64_t, std::pair<double, double>> where;
  for (std::size_t i = 0; i < ps.size(); ++i) where[ps.id()[i]] = {ps.x(0)[i], ps.x(1)[i]};

  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(0, 0), Vec2(2, 2), cell), ps.size());
  cl.build(ps);
  std::size_t visited = 0;
  for (std::size_t r = 0; r < cl.cells(); ++r) {
    for (auto i = cl.begin(r); i < cl.end(r); ++i) {
      ++visited;
      const auto id = ps.id()[i];
      for (int c = ParticleSet<2>::kV; c < ParticleSet<2>::kNumCarried; ++c) ASSERT_EQ(ps.col(c)[i], tag(id, c));
      ASSERT_EQ(ps.x(0)[i], where[id].first);
      ASSERT_EQ(ps.x(1)[i], where[id].second);
      ASSERT_EQ(cl.rank_of_point(Vec2(ps.x(0)[i], ps.x(1)[i])), r) << "particle stored in the wrong cell";
      if (i > cl.begin(r)) {
        ASSERT_LT(ps.id()[i - 1], id) << "cell not ordered by id";
      }
    }
    if (r > 0) {
      ASSERT_EQ(cl.begin(r), cl.end(r - 1)) << "cells are not contiguous in Morton order";
    }
  }
  EXPECT_EQ(visited, ps.size());
}

TEST(CellList, SharesCoverEveryCellOnceWithEqualParticles) {
  // The pair loop's thread shares: contiguous, covering every cell once, and
  // each within one cell's particles of an n-th of them (the cloud's
  // cells hold at most a few dozen).
  const double cell = 0.1;
  ParticleSet<2> ps = cloud(3000, 0.0, 2.0, cell, 7);
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(0, 0), Vec2(2, 2), cell), ps.size());
  cl.build(ps);
  std::uint32_t most = 0;
  for (std::size_t r = 0; r < cl.cells(); ++r) most = std::max(most, cl.end(r) - cl.begin(r));
  for (const int n : {1, 2, 3, 7}) {
    std::size_t next = 0;
    for (int k = 0; k < n; ++k) {
      const auto [first, last] = cl.share(k, n);
      ASSERT_EQ(first, next) << n << " shares, share " << k;
      ASSERT_LE(first, last);
      next = last;
      const double held =
          last > first ? cl.begin(last - 1) + (cl.end(last - 1) - cl.begin(last - 1)) - cl.begin(first) : 0.0;
      EXPECT_NEAR(held, 3000.0 / n, most) << n << " shares, share " << k;
    }
    EXPECT_EQ(next, cl.cells()) << n << " shares";
  }
}

TEST(CellList, MortonKeyInterleavesBits) {
  EXPECT_EQ(morton_key<2>({0, 0}), 0u);
  EXPECT_EQ(morton_key<2>({1, 0}), 1u);
  EXPECT_EQ(morton_key<2>({0, 1}), 2u);
  EXPECT_EQ(morton_key<2>({3, 3}), 15u);
  EXPECT_EQ(morton_key<2>({4, 0}), 16u);
  EXPECT_EQ(morton_key<3>({1, 1, 1}), 7u);
}

TEST(CellList, ThreadedBuildGivesTheSerialOrder) {
  // The threaded sort cuts the particles into chunks and lays the chunks'
  // counts out cell by cell; the result must be the serial sort's exactly
  // (owned and halo blocks, every column, every cell range), or runs would
  // depend on the thread count. 20,000 particles: above the size at which
  // the build threads; ids out of storage order, a quarter as halo.
  omp_set_num_threads(3);
  ParticleSet<2> serial = cloud(20000, 0.0, 1.0, 0.05, 7);
  serial.set_owned(15000);
  for (std::size_t i = 0; i < serial.size(); ++i) serial.v(0)[i] = static_cast<double>(i);  // a carried column
  ParticleSet<2> threaded = serial;
  CellList<2> a, b;
  for (CellList<2>* cl : {&a, &b}) cl->setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(1.1, 1.1), 0.05), 20000);
  a.build(serial, Threading::serial);
  b.build(threaded, Threading::openmp);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    ASSERT_EQ(threaded.id()[i], serial.id()[i]) << "at " << i;
    ASSERT_EQ(threaded.v(0)[i], serial.v(0)[i]) << "at " << i;
  }
  for (std::size_t r = 0; r < a.cells(); ++r) {
    ASSERT_EQ(a.begin(r), b.begin(r)) << "cell " << r;
    ASSERT_EQ(a.halo_begin(r), b.halo_begin(r)) << "cell " << r;
  }
  ASSERT_EQ(a.end(a.cells() - 1), b.end(b.cells() - 1));
}

namespace {
// Every block a gatherer hands on, in order: which pairs, F and W.
struct BlockLog {
  std::vector<std::vector<std::uint32_t>> b;
  std::vector<std::vector<double>> F, W;
  void begin(std::size_t) const {}
  void block(std::size_t, const detail::PairBlock& blk) {
    b.emplace_back(blk.b, blk.b + blk.n);
    F.emplace_back(blk.F, blk.F + blk.n);
    W.emplace_back(blk.W, blk.W + blk.n);
  }
};
struct WSum {  // a term that needs W, so that the blocks carry it
  static constexpr bool needs_W = true;
  static constexpr unsigned outputs = kOutShepard;
  void operator()(const FieldView<2>&, int, int, const PairGeom<2>& g, Accumulator<2>& acc) const {
    acc.num += g.W;
    acc.den += g.F;
  }
};
}  // namespace

// The candidate test four at a time (the build's vector form, where it has
// one) must form exactly the blocks of the scalar reference: the same pairs in
// the same order, flushed at the same counts, so that sums are bitwise equal.
// Ranges of every length 0 to 200 from every start residue, a dense cloud so
// that rows pass several full blocks, pairs at exactly 2h.
TEST(CellList, VectorCandidateTestFormsTheScalarBlocks) {
  const WendlandC2<2> k{0.05};
  const double s = k.support();
  ParticleSet<2> ps = cloud(400, 0.0, 0.12, s, 7);  // about 90 neighbours each
  ps.x(0)[1] = ps.x(0)[0] + s;                      // exactly at the support radius
  ps.x(1)[1] = ps.x(1)[0];
  const FieldView<2> f = field_view(ps);
  const WSum terms;
  std::size_t pairs = 0, most_blocks = 0;
  for (std::size_t a = 0; a < 40; ++a)
    for (std::uint32_t b0 = 0; b0 < 4; ++b0)
      for (std::uint32_t len = 0; len <= 200; len += len < 12 ? 1 : 47) {
        BlockLog vec, ref;
        detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> gv(f, k, terms, vec, s * s, a);
        detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> gr(f, k, terms, ref, s * s, a);
        // Two ranges per row, as a stencil gives several cells.
        gv.candidates(b0, b0 + len);
        gv.candidates(b0 + 100, b0 + 100 + len / 2);
        gv.flush();
        gr.candidates_scalar(b0, b0 + len);
        gr.candidates_scalar(b0 + 100, b0 + 100 + len / 2);
        gr.flush();
        ASSERT_EQ(vec.b, ref.b) << "a " << a << " start " << b0 << " length " << len;
        ASSERT_EQ(vec.F, ref.F);
        ASSERT_EQ(vec.W, ref.W);
        const auto v = gv.sum.total(), r = gr.sum.total();
        ASSERT_EQ(v.num, r.num);
        ASSERT_EQ(v.den, r.den);
        for (const auto& blk : ref.b) pairs += blk.size();
        most_blocks = std::max(most_blocks, ref.b.size());
      }
  EXPECT_GE(most_blocks, 4u) << "rows must pass several full blocks";
  // About 52 candidates per row on average (17 lengths, two ranges): most
  // must be pairs for the test to exercise packing rather than rejection.
  EXPECT_GT(pairs, 40u * 4 * 17 * 26) << "the cloud is dense: most candidates are pairs";
  BlockLog at_radius;
  detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> g(f, k, terms, at_radius, s * s, 0);
  g.candidates(1, 2);
  g.flush();
  EXPECT_TRUE(at_radius.b.empty() || at_radius.b[0].empty()) << "a pair at exactly 2h is outside the support";
}

// A cell's gathered candidates (one run shared by all its particles, padded
// with candidates at infinity) must form exactly the blocks that the stencil's
// ranges form, in the vector form and the scalar reference alike: the same
// pairs in the same order, so bitwise the same sums. Owned and halo particles
// (the last 400 are halo), about 90 neighbours a particle so that rows pass
// several full blocks.
TEST(CellList, CellCandidatesFormTheBlocksOfTheStencilRanges) {
  const WendlandC2<2> k{0.05};
  const double s = k.support();
  ParticleSet<2> ps = cloud(3000, 0.0, 1.0, s, 11);
  ps.set_owned(2600);
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(-0.1, -0.1), Vec2(1.1, 1.1), s), ps.size());
  cl.build(ps);
  const FieldView<2> f = field_view(ps);
  const WSum terms;
  std::size_t particles = 0, most_blocks = 0;
  for (std::size_t r = 0; r < cl.cells(); ++r) {
    if (cl.begin(r) == cl.end(r)) continue;
    detail::CellCandidates<2> listed;
    ASSERT_TRUE(listed.gather(cl, f, cl.stencil(r))) << "cell " << r;
    ASSERT_EQ(listed.n % detail::kCandidateWidth, 0);
    for (auto a = cl.begin(r); a < cl.end(r); ++a) {
      BlockLog vec, lst, ref;
      detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> gv(f, k, terms, vec, s * s, a);
      detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> gl(f, k, terms, lst, s * s, a);
      detail::Gatherer<2, WendlandC2<2>, WSum, BlockLog> gr(f, k, terms, ref, s * s, a);
      gv.candidates(listed);
      gl.candidates_scalar(listed);
      for (const auto nb : cl.stencil(r)) {
        if (nb < 0) continue;
        const auto c = static_cast<std::size_t>(nb);
        gr.candidates_scalar(cl.begin(c), cl.end(c));
        gr.candidates_scalar(cl.halo_begin(c), cl.halo_end(c));
      }
      gv.flush();
      gl.flush();
      gr.flush();
      ASSERT_EQ(vec.b, ref.b) << "particle " << a;
      ASSERT_EQ(lst.b, ref.b) << "particle " << a;
      ASSERT_EQ(vec.F, ref.F);
      ASSERT_EQ(vec.W, ref.W);
      const auto v = gv.sum.total(), l = gl.sum.total(), e = gr.sum.total();
      ASSERT_EQ(v.num, e.num);
      ASSERT_EQ(l.num, e.num);
      ASSERT_EQ(v.den, e.den);
      ++particles;
      most_blocks = std::max(most_blocks, ref.b.size());
    }
  }
  EXPECT_EQ(particles, 2600u);
  EXPECT_GE(most_blocks, 2u) << "rows must pass a full block";
}

// Where the stencil holds more candidates than a cell's list has room for,
// gather() refuses, and the pair loop takes the stencil's ranges instead:
// its pairs still equal brute force.
TEST(CellList, CrowdedStencilFallsBackToTheRanges) {
  const WendlandC2<2> k{0.05};
  const double s = k.support();
  ParticleSet<2> ps = cloud(detail::CellCandidates<2>::kCapacity + 200, 0.2, 0.35, s, 5);
  CellList<2> cl;
  cl.setup(Grid<2>::cover(Vec2(0.0, 0.0), Vec2(0.6, 0.6), s), ps.size());
  cl.build(ps);
  const FieldView<2> f = field_view(ps);
  detail::CellCandidates<2> listed;
  EXPECT_FALSE(listed.gather(cl, f, cl.stencil(cl.rank_of_point(Vec2(0.27, 0.27)))));
  Pairs got;
  pair_loop<2>(
      cl, f, k, Recorder{ps.id().data(), &got}, [](std::size_t, const Accumulator<2>&) {}, Threading::serial);
  EXPECT_EQ(got, brute_force(ps, s));
}
