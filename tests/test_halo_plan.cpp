// The halo plan (parallel/halo_plan.hpp) on two plain particle sets standing
// for two neighbouring slabs, no MPI: exports packed on one side fill the
// other's halo slots exactly; after both sets are permuted (the cell sort)
// the plan still sends the right particles to the right slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "parallel/halo_plan.hpp"

using namespace reefsph;

namespace {

using PS = ParticleSet<2>;

// A slab of n particles with x in [x0, x0 + 1), every column distinct.
PS slab(std::size_t n, double x0, std::uint64_t first_id, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PS ps;
  ps.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps.id()[i] = static_cast<ParticleId>(first_id + i);
    ps.x(0)[i] = x0 + u(rng);
    ps.x(1)[i] = u(rng);
    ps.v(0)[i] = u(rng);
    ps.v(1)[i] = u(rng);
    ps.rho()[i] = 1000.0 + u(rng);
  }
  ps.set_owned(n);
  return ps;
}

// A random permutation that keeps owned and halo particles in their blocks.
std::vector<std::uint32_t> block_permutation(std::size_t owned, std::size_t total, std::mt19937& rng) {
  std::vector<std::uint32_t> p(total);
  std::iota(p.begin(), p.end(), 0u);
  std::shuffle(p.begin(), p.begin() + static_cast<long>(owned), rng);
  std::shuffle(p.begin() + static_cast<long>(owned), p.end(), rng);
  return p;
}

}  // namespace

TEST(HaloPlan, ExportsFillTheNeighboursSlotsAndFollowTheSort) {
  std::mt19937 rng(3);
  // Lower slab x in [0, 1), upper slab [1, 2); the lower one exports its
  // particles with x > 0.8 to side 1 (its upper neighbour).
  PS lower = slab(200, 0.0, 0, rng), upper = slab(150, 1.0, 1000, rng);
  HaloPlan send, recv;
  for (std::uint32_t i = 0; i < lower.owned(); ++i)
    if (lower.x(0)[i] > 0.8) send.add_export(1, i);
  ASSERT_GT(send.exports(1), 10u);
  std::vector<double> buf;
  send.gather_packed(lower, 1, buf);
  // The upper slab receives them from its side 0, after its owned particles.
  const std::size_t n = upper.owned();
  const int k = static_cast<int>(send.exports(1));
  recv.set_imports(n, k, 0);
  upper.resize(n + recv.halo());
  recv.scatter_packed(upper, 0, buf);
  upper.set_owned(n);
  auto same_particle = [](const PS& a, std::size_t i, const PS& b, std::size_t j) {
    return a.id()[i] == b.id()[j] && a.x(0)[i] == b.x(0)[j] && a.x(1)[i] == b.x(1)[j] && a.v(0)[i] == b.v(0)[j] &&
           a.rho()[i] == b.rho()[j];
  };
  for (int q = 0; q < k; ++q)
    EXPECT_TRUE(same_particle(upper, n + static_cast<std::size_t>(q), lower,
                              send.export_indices(1)[static_cast<std::size_t>(q)]));

  // Both sets are sorted anew (a permutation each) and the plans follow.
  const auto pl = block_permutation(lower.owned(), lower.size(), rng);
  const auto pu = block_permutation(upper.owned(), upper.size(), rng);
  lower.permute(pl);
  send.reorder(pl);
  upper.permute(pu);
  recv.reorder(pu);
  // A refresh of one field after the owned particles changed.
  for (std::size_t i = 0; i < lower.owned(); ++i) lower.rho()[i] = 2000.0 + static_cast<double>(lower.id()[i]);
  static constexpr int fields[] = {PS::kRho};
  send.gather(lower, fields, 1, buf);
  recv.scatter(upper, fields, 0, buf);
  std::size_t refreshed = 0;
  for (std::size_t j = upper.owned(); j < upper.size(); ++j) {
    EXPECT_EQ(upper.rho()[j], 2000.0 + static_cast<double>(upper.id()[j])) << j;
    refreshed += upper.rho()[j] >= 2000.0 ? 1 : 0;
  }
  EXPECT_EQ(refreshed, static_cast<std::size_t>(k));
  // The upper slab's own particles are untouched.
  for (std::size_t j = 0; j < upper.owned(); ++j) EXPECT_LT(upper.rho()[j], 2000.0);
}

TEST(HaloPlan, ClearForgetsEverything) {
  HaloPlan p;
  p.add_export(0, 3);
  p.set_imports(10, 2, 1);
  EXPECT_EQ(p.halo(), 3u);
  p.clear();
  EXPECT_EQ(p.exports(0), 0u);
  EXPECT_EQ(p.halo(), 0u);
  EXPECT_EQ(p.imports(1), 0);
}
