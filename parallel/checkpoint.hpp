/// \file checkpoint.hpp
/// checkpoint.h5: everything a run needs to continue exactly where it was.
///
/// - /particles/<column>: every carried column the scheme uses, of every
///   particle (x, y, vx, vy, rho, p, m, and the leap-frog's vx_half,
///   vy_half, rho_half), rows in storage order, rank by rank; /particles/id
///   the global ids. The rates are not kept: a step derives them before it
///   reads them.
/// - /state: attributes time (s), step, paddle (x, v, eta_d, eta_0) and
///   eta0_zero; dataset gauge_zero.
/// - /gauges/times and /gauges/elevation (samples x gauges): the gauge
///   records the run's end analysis (waves.json) reads, at full precision.
/// - /meta: the run driver's own record as JSON text (output counters and
///   file sizes, phase, parameters, wall time so far).
///
/// Written every so often and at the end, to checkpoint.h5.tmp, then the
/// last checkpoint becomes checkpoint.prev.h5 and the temporary
/// checkpoint.h5: a kill at any moment leaves at least one complete
/// checkpoint. Collective in a parallel run (one file through MPI-IO).
/// A restart reads every particle on every rank and lets the decomposition
/// keep its share, so a run can resume on any number of ranks.
#pragma once

#include <mpi.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/run/state.hpp"
#include "parallel/h5_handle.hpp"

namespace reefsph {

struct Checkpoint {
  /// On reading: every particle of the run, all owned, in file order.
  SimState state;
  std::string meta;  // JSON text
  std::vector<double> gauge_times;
  std::vector<std::vector<double>> gauge_records;  // one per gauge, a value per time
  std::filesystem::path file;                      // where it was read from
};

class CheckpointWriter {
 public:
  /// Checkpoints of the run in `dir`: collective over `comm`, or by this
  /// process alone with MPI_COMM_NULL.
  CheckpointWriter(const std::filesystem::path& dir, MPI_Comm comm);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  /// Write one (collective). `times` and `records` are the same on every
  /// rank; rank 0 writes them, and its `meta`.
  void write(const SimState& state, const std::string& meta, const std::vector<double>& times,
             const std::vector<std::vector<double>>& records);

 private:
  std::filesystem::path dir_;
  H5Handle access_, transfer_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
};

/// The newest complete checkpoint in `dir`: checkpoint.h5, else
/// checkpoint.prev.h5 (a kill between the two renames). None: `why` says
/// what was found wrong with each.
std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& dir, std::string& why);

}  // namespace reefsph
