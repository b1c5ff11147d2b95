/// \file domain.hpp
/// The small interface through which the time loop talks to the process
/// layout. core/ implements it for one process (SerialDomain); parallel/
/// implements it with MPI (MpiDomain, a slab decomposition along x). Physics
/// code never calls MPI.
///
/// Vocabulary: "owned" particles are integrated by this process; "halo"
/// particles are read-only copies of other processes' particles within one
/// kernel support of this process's region, appended after the owned ones.
/// A "cell column" is the column of cells of the simulation's grid with one
/// x index: the unit in which a decomposition hands out space.
///
/// Sequence of calls in a step: rebalance() (every so many steps), then
/// exchange(), then the cell sort, then reordered() with the sort's
/// permutation; refresh_halo() as often as the passes need.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/particles/cell_list.hpp"
#include "core/particles/particles.hpp"
#include "core/scene/keys.hpp"

namespace reefsph {

class Domain {
 public:
  virtual ~Domain() = default;
  /// Choose the initial decomposition on `grid` and keep only this process's
  /// share of `ps`, which every process built identically.
  virtual void decompose(const Grid<2>& grid, ParticleSet<2>& ps) = 0;
  /// Hand over owned particles that left this process's region, take in the
  /// ones that arrived, and rebuild the halo (every field copied).
  virtual void exchange(ParticleSet<2>& ps) = 0;
  /// The particle set was permuted after exchange() (new[i] = old[perm[i]],
  /// owned and halo each within their own block): follow it.
  virtual void reordered(std::span<const std::uint32_t> perm) = 0;
  /// Refresh the halo copies of the given fields (ParticleSet::Column).
  virtual void refresh_halo(ParticleSet<2>& ps, std::span<const int> fields) = 0;
  /// Move the region boundaries if the load is out of balance (call before
  /// exchange(), which then migrates); true when they moved.
  virtual bool rebalance(const ParticleSet<2>& ps, long step) = 0;
  /// Whether this process owns the cell column with x index `column`.
  virtual bool owns_column(int column) const = 0;
  /// Element-wise global sum, in place. Exact (the same bits on every
  /// decomposition) when at most one process holds a non-zero per element.
  virtual void sum(std::span<double> values) = 0;
  /// Global reductions of one value.
  virtual double sum(double local) = 0;
  virtual double max(double local) = 0;
  virtual long sum(long local) = 0;
  /// The text of the lowest-numbered process whose text is not empty.
  virtual std::string first_text(const std::string& local) = 0;
  /// Every process waits for the others.
  virtual void barrier() = 0;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  /// What run.json records of the decomposition (collective): for slabs,
  /// the load-balance summary; empty for one process.
  virtual Report summary() { return {}; }
  /// Files the decomposition keeps beside the results, as (name, text), e.g.
  /// balance.csv; none for one process. Each is a CSV with a header and
  /// `phase` and `step` columns, one row per event of this invocation.
  virtual std::vector<std::pair<std::string, std::string>> records() const { return {}; }
  /// The phase of the run ("settle" or "run") and its step count that the
  /// records from now on belong to: called before the first decompose() (a
  /// resumed run's phase and step) and when the settling phase ends.
  virtual void set_phase(const std::string& /*phase*/, long /*step*/) {}
};

/// One process owns everything; no halo.
class SerialDomain final : public Domain {
 public:
  void decompose(const Grid<2>&, ParticleSet<2>& ps) override { ps.set_owned(ps.size()); }
  void exchange(ParticleSet<2>& ps) override { ps.set_owned(ps.size()); }
  void reordered(std::span<const std::uint32_t>) override {}
  void refresh_halo(ParticleSet<2>&, std::span<const int>) override {}
  bool rebalance(const ParticleSet<2>&, long) override { return false; }
  bool owns_column(int) const override { return true; }
  void sum(std::span<double>) override {}
  double sum(double local) override { return local; }
  double max(double local) override { return local; }
  long sum(long local) override { return local; }
  std::string first_text(const std::string& local) override { return local; }
  void barrier() override {}
  int rank() const override { return 0; }
  int ranks() const override { return 1; }
};

}  // namespace reefsph
