/// \file domain.hpp
/// The small interface through which the time loop talks to the process
/// layout. core/ implements it for one process (SerialDomain); parallel/
/// implements it with MPI. Physics code never calls MPI.
///
/// Vocabulary: "owned" particles are integrated by this process; "halo"
/// particles are read-only copies of other processes' particles within one
/// kernel support of this process's region, appended after the owned ones.
#pragma once

#include <algorithm>
#include <span>

#include "core/particles.hpp"

namespace reefsph {

class Domain {
 public:
  virtual ~Domain() = default;
  /// Hand over owned particles that left this process's region, take in the
  /// ones that arrived, and rebuild the halo (every column copied).
  virtual void exchange(ParticleSet<2>& ps) = 0;
  /// Refresh the halo copies of the given columns (ParticleSet::Column).
  virtual void refresh_halo(ParticleSet<2>& ps, std::span<const int> columns) = 0;
  /// Global reductions.
  virtual double sum(double local) = 0;
  virtual double max(double local) = 0;
  virtual long sum(long local) = 0;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
};

/// One process owns everything; no halo.
class SerialDomain final : public Domain {
 public:
  void exchange(ParticleSet<2>& ps) override { ps.set_owned(ps.size()); }
  void refresh_halo(ParticleSet<2>&, std::span<const int>) override {}
  double sum(double local) override { return local; }
  double max(double local) override { return local; }
  long sum(long local) override { return local; }
  int rank() const override { return 0; }
  int ranks() const override { return 1; }
};

}  // namespace reefsph
