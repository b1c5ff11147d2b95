// Micro-benchmarks of the core loops: kernel evaluation, cell-list build
// (Morton sort) and each pair pass of the schemes (the force pass with and
// without recording its pairs, continuity over the cells and replayed,
// continuity with delta-SPH diffusion, the renormalisation sums, the
// conventional fused pass) at N = 1e4, 1e5, 2.9e5 and 1e6, 1 and 2 threads.
// Particles sit on a jittered lattice block at water density, so the density
// (neighbours per particle) is fixed as N grows. Counters report particles
// and pairs within the support per second.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "core/particles/cell_list.hpp"
#include "core/particles/neighbour_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/pair_loop.hpp"
#include "core/physics/pair_loop_single.hpp"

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
      b.ps.id()[i] = static_cast<ParticleId>(i);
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

// Pairs within the support of the block (a itself included), per pass: a
// recording counts them all, also when its pool was too small to hold them.
double pairs_of(const Block& b, const WendlandC2<2>& k) {
  NeighbourList<2> list;
  list.prepare(b.ps.size());
  pair_loop_recording<2>(
      b.cells, field_view(b.ps), k, TermList<2, Continuity<2>>{}, [](std::size_t, const Accumulator<2>&) {},
      Threading::serial, list);
  return static_cast<double>(list.pairs());
}

void rates(benchmark::State& state, const Block& b, double pairs) {
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(b.ps.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs_per_s"] = benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs_per_particle"] = pairs / static_cast<double>(b.ps.size());
  state.SetLabel("N=" + std::to_string(b.ps.size()) + " threads=" + std::to_string(state.range(1)));
}

// What a pass benchmark works on: the block at the benchmark's N, its
// threading, the kernel, somewhere to store, and a pair list.
struct Setup {
  Block b;
  Threading th;
  WendlandC2<2> k{kH};
  std::vector<double> out;
  FieldView<2> f;
  NeighbourList<2> list;
  explicit Setup(const benchmark::State& state)
      : b(make_block(state.range(0))),
        th(threading_for(static_cast<int>(state.range(1)))),
        out(b.ps.size()),
        f(field_view(b.ps)) {}
  Setup(const Setup&) = delete;
  Setup& operator=(const Setup&) = delete;
};

// A pass over the cell lists (the force pass searches the cells; with
// `record`, it also records the pairs, as the symplectic step's first pass).
template <class Terms>
void pass(benchmark::State& state, const Terms& terms, bool record = false) {
  Setup s(state);
  auto store = [&](std::size_t a, const Accumulator<2>& acc) { s.out[a] = acc.a[0] + acc.drho + acc.M[0]; };
  for (auto _ : state) {
    if (record) {
      s.list.prepare(s.b.ps.size());
      pair_loop_recording<2>(s.b.cells, s.f, s.k, terms, store, s.th, s.list);
    } else {
      pair_loop<2>(s.b.cells, s.f, s.k, terms, store, s.th);
    }
    benchmark::ClobberMemory();
  }
  rates(state, s.b, pairs_of(s.b, s.k));
}

// A pass replayed from the recorded pairs (the continuity and renormalisation
// passes of the symplectic step).
template <class Terms>
void replay(benchmark::State& state, const Terms& terms) {
  Setup s(state);
  for (int i = 0; i < 2; ++i) {  // the second recording has the slots the first found it needs
    s.list.prepare(s.b.ps.size());
    pair_loop_recording<2>(
        s.b.cells, s.f, s.k, TermList<2, Continuity<2>>{}, [](std::size_t, const Accumulator<2>&) {}, s.th, s.list);
  }
  for (auto _ : state) {
    list_pair_loop<2>(
        s.list, s.b.ps.size(), s.f, s.k, terms,
        [&](std::size_t a, const Accumulator<2>& acc) { s.out[a] = acc.drho + acc.M[0]; }, s.th);
    benchmark::ClobberMemory();
  }
  rates(state, s.b, pairs_of(s.b, s.k));
}

const std::vector<std::vector<int64_t>> kSizes = {{10000, 100000, 290000, 1000000}, {1, 2}};

const double kEta2 = 0.01 * kH * kH;
using Improved = TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>>;
const Improved kImproved{{PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2}}};

void BM_ForcePassImproved(benchmark::State& state) { pass(state, kImproved, true); }
BENCHMARK(BM_ForcePassImproved)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ForcePassImprovedNoRecord(benchmark::State& state) { pass(state, kImproved); }
BENCHMARK(BM_ForcePassImprovedNoRecord)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ContinuityPass(benchmark::State& state) { pass(state, TermList<2, Continuity<2>>{}); }
BENCHMARK(BM_ContinuityPass)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ContinuityReplay(benchmark::State& state) { replay(state, TermList<2, Continuity<2>>{}); }
BENCHMARK(BM_ContinuityReplay)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ContinuityDiffusionReplay(benchmark::State& state) {
  replay(state,
         TermList<2, Continuity<2>, DeltaDiffusion<2, true>>{{Continuity<2>{}, DeltaDiffusion<2, true>{0.1, kH, kC0}}});
}
BENCHMARK(BM_ContinuityDiffusionReplay)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenormalisationReplay(benchmark::State& state) { replay(state, TermList<2, RenormalisationSums<2>>{}); }
BENCHMARK(BM_RenormalisationReplay)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FusedPassConventional(benchmark::State& state) {
  // The conventional scheme's one pass (its kernel is the cubic spline; the
  // Wendland kernel here keeps the pair count comparable).
  pass(state, TermList<2, PressureSymmetric<2>, ArtificialViscosity<2>, LaminarViscosity<2>, Continuity<2>>{
                  {PressureSymmetric<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2},
                   LaminarViscosity<2>{4.96333, 1e-3, kEta2}, Continuity<2>{}}});
}
BENCHMARK(BM_FusedPassConventional)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

// The leap-frog's one delta-plus pass (eq. (5), the viscosity, continuity,
// Antuono's diffusion, the renormalisation sums), in double and with its
// pair terms in single precision (scheme.pair_precision).
using DeltaPlusFused = TermList<2, PressureEnergyConsistent<2>, ArtificialViscosity<2>, Continuity<2>,
                                DeltaDiffusion<2, true>, RenormalisationSums<2>>;
const DeltaPlusFused kDeltaPlusFused{{PressureEnergyConsistent<2>{}, ArtificialViscosity<2>{0.1, kH, kEta2},
                                      Continuity<2>{}, DeltaDiffusion<2, true>{0.1, kH, kC0},
                                      RenormalisationSums<2>{}}};

void BM_FusedPassDeltaPlus(benchmark::State& state) { pass(state, kDeltaPlusFused); }
BENCHMARK(BM_FusedPassDeltaPlus)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FusedPassDeltaPlusSingle(benchmark::State& state) {
  Setup s(state);
  auto store = [&](std::size_t a, const Accumulator<2>& acc) { s.out[a] = acc.a[0] + acc.drho + acc.M[0]; };
  for (auto _ : state) {
    pair_loop_single<2>(s.b.cells, s.f, s.k, kDeltaPlusFused, store, s.th);
    benchmark::ClobberMemory();
  }
  rates(state, s.b, pairs_of(s.b, s.k));
}
BENCHMARK(BM_FusedPassDeltaPlusSingle)->ArgsProduct(kSizes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
