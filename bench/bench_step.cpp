// Whole time steps of each scheme, and the machine's own limits for scale.
//
// BM_Step/<scheme>/<particles>/<threads>: the built-in hydrostatic tank
// (0.5 m x 0.25 m of water in a walled tank) at the dp that gives the asked
// particle count, one Simulation::step() per iteration, after a few steps
// that let the neighbour list find its size. The tank is full, so every
// cell holds water: a dense case, the reef tank's interior. Schemes: 0
// improved, 1 conventional, 2 delta-plus (walls that complete the kernel,
// diffusion and shifting).
//
// BM_PeakFlops and BM_Triad measure what the core can do at best: independent
// multiply-add chains on registers (FLOP/s) and the STREAM triad
// a = b + s c over arrays far larger than the caches (bytes/s). perf/bench.sh
// records them with the steps so the steps can be read as a fraction of them.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/run/simulation.hpp"
#include "core/scene/config.hpp"
#include "core/scene/scene.hpp"

using namespace reefsph;

namespace {

const char* const kSchemes[] = {"improved", "conventional", "delta-plus"};

// The tank holds 0.125 m^2 of water: N = 0.125 / dp^2 particles.
Scene tank(const std::string& scheme, long n) {
  const double dp = std::sqrt(0.125 / static_cast<double>(n));
  Config c = open_scene("hydrostatic", {"scheme.name=" + scheme, "particles.dp=" + std::to_string(dp)});
  return read_scene(c);
}

void BM_Step(benchmark::State& state) {
  const std::string scheme = kSchemes[state.range(0)];
  const int threads = static_cast<int>(state.range(2));
  omp_set_num_threads(threads);
  const Scene scene = tank(scheme, state.range(1));
  SerialDomain dom;
  Simulation sim(scene, dom, threads > 1 ? Threading::openmp : Threading::serial);
  for (int s = 0; s < 3; ++s) sim.step();  // the neighbour list grows to its size
  for (auto _ : state) sim.step();
  const auto n = static_cast<double>(sim.state().particles.size());
  state.counters["particles"] = n;
  state.counters["particle_steps_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(scheme + " N=" + std::to_string(static_cast<long>(n)) + " threads=" + std::to_string(threads));
}
BENCHMARK(BM_Step)
    ->ArgsProduct({{0, 1, 2}, {10000, 100000, 290000, 1000000}, {1, 2}})
    ->ArgNames({"scheme", "n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Eight independent chains of 4-wide multiply-adds (AVX2 registers when the
// compiler has them): 2 flops per lane per operation.
void BM_PeakFlops(benchmark::State& state) {
  constexpr int kChains = 8, kLanes = 4, kOps = 1 << 12;
  alignas(64) double acc[kChains][kLanes];
  for (int c = 0; c < kChains; ++c)
    for (int l = 0; l < kLanes; ++l) acc[c][l] = 1.0 + 1e-3 * (c * kLanes + l);
  const double m = 0.999999, a = 1e-7;
  for (auto _ : state) {
    for (int k = 0; k < kOps; ++k)
      for (int c = 0; c < kChains; ++c)
        for (int l = 0; l < kLanes; ++l) acc[c][l] = acc[c][l] * m + a;
    benchmark::DoNotOptimize(acc);
  }
  state.counters["flops_per_s"] =
      benchmark::Counter(2.0 * kOps * kChains * kLanes, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PeakFlops);

void BM_Triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  const long ln = static_cast<long>(n);
  for (auto _ : state) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long i = 0; i < ln; ++i)
      a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] + s * c[static_cast<std::size_t>(i)];
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_s"] =
      benchmark::Counter(24.0 * static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Triad)->ArgsProduct({{1 << 24}, {1, 2}})->ArgNames({"n", "threads"})->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
