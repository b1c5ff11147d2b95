// Micro-benchmarks of the core loops: kernel evaluation, cell-list build
// (Morton sort) and the force and continuity passes of the improved scheme.
// Particles sit on a jittered lattice block at water density, so the density
// (neighbours per particle) is fixed as N grows. Counters report particles
// (or pair evaluations) per second.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"

using namespace reefsph;

namespace {

constexpr double kDp = 0.0025, kH = 1.25 * kDp, kRho0 = 1000.0, kC0 = 50.0;

struct Block {
  ParticleSet<2> ps;
  CellList<2> cells;
};

Block make_block(long n) {
  const long nx = static_cast<long>(std::sqrt(2.0 * static_cast<double>(n)));  // 2:1 block
  const long ny = std::max(1L, n / nx);
  Block b;
  const std::size_t count = static_cast<std::size_t>(nx * ny);
  b.ps.resize(count);
  b.ps.set_owned(count);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> j(-0.1 * kDp, 0.1 * kDp), v(-0.1, 0.1);
  for (long iy = 0; iy < ny; ++iy)
    for (long ix = 0; ix < nx; ++ix) {
      const auto i = static_cast<std::size_t>(iy * nx + ix);
      b.ps.x(0)[i] = (static_cast<double>(ix) + 0.5) * kDp + j(rng);
      b.ps.x(1)[i] = (static_cast<double>(iy) + 0.5) * kDp + j(rng);
      b.ps.v(0)[i] = v(rng);
      b.ps.v(1)[i] = v(rng);
      b.ps.rho()[i] = kRho0 + 0.1 * j(rng) / kDp;
      b.ps.p()[i] = kC0 * kC0 * (b.ps.rho()[i] - kRho0);
      b.ps.m()[i] = kRho0 * kDp * kDp;
      b.ps.id()[i] = i;
    }
  const Vec2 hi(static_cast<double>(nx) * kDp, static_cast<double>(ny) * kDp);
  b.cells.setup(Grid<2>::cover(Vec2(-2 * kH, -2 * kH), hi + Vec2(2 * kH, 2 * kH), 2 * kH), count);
  b.cells.build(b.ps);
  return b;
}

Threading threading_for(int threads) {
  omp_set_num_threads(threads);
  return threads > 1 ? Threading::openmp : Threading::serial;
}

void BM_KernelWendland(benchmark::State& state) {
  const WendlandC2<2> k{kH};
  double r = 0.0, s = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1024; ++i) {
      r += 1e-6;
      if (r > 2 * kH) r = 0.0;
      s += k.F(r);
    }
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_KernelWendland);

void BM_CellListBuild(benchmark::State& state) {
  Block b = make_block(state.range(0));
  std::mt19937 rng(2);
  for (auto _ : state) {
    state.PauseTiming();
    std::shuffle(b.ps.id().begin(), b.ps.id().end(), rng);  // worst case: ids out of order
    state.ResumeTiming();
    b.cells.build(b.ps);
  }
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(b.ps.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel("N=" + std::to_string(b.ps.size()));
}
BENCHMARK(BM_CellListBuild)->RangeMultiplier(4)->Range(1 << 12, 1 << 18)->Unit(benchmark::kMillisecond);

template <class Terms>
void pass(benchmark::State& state, const Terms& terms) {
  Block b = make_block(state.range(0));
  const Threading th = threading_for(static_cast<int>(state.range(1)));
  const WendlandC2<2> k{kH};
  std::vector<double> out(b.ps.size());
  const auto f = field_view(b.ps);
  for (auto _ : state) {
    pair_loop<2>(
        b.cells, f, k, terms, [&](std::size_t a, const Accumulator<2>& acc) { out[a] = acc.a[0] + acc.drho; }, th);
    benchmark::ClobberMemory();
  }
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(b.ps.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel("N=" + std::to_string(b.ps.size()) + " threads=" + std::to_string(state.range(1)));
}

void BM_ForcePassImproved(benchmark::State& state) {
  const double eta2 = 0.01 * kH * kH;
  pass(state, TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>>{
                  {PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, eta2}}});
}
BENCHMARK(BM_ForcePassImproved)
    ->ArgsProduct({{1 << 14, 1 << 16, 1 << 18}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ContinuityPass(benchmark::State& state) { pass(state, TermList<2, Continuity<2>>{}); }
BENCHMARK(BM_ContinuityPass)
    ->ArgsProduct({{1 << 14, 1 << 16, 1 << 18}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
