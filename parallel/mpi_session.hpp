/// \file mpi_session.hpp
/// MPI for the whole process, when an MPI launcher started it (mpirun,
/// mpiexec, srun): MPI_Init_thread on construction (MPI_THREAD_FUNNELED:
/// only the main thread calls MPI, outside OpenMP regions) and MPI_Finalize
/// on destruction. Started without a launcher, the program runs as one
/// process without initialising MPI at all.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/run/domain.hpp"
#include "core/scene/scene.hpp"

namespace reefsph {

class SnapshotWriter;
class CheckpointWriter;

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  /// Whether MPI was initialised (the process was started by a launcher).
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks of this launch on this node (sharing its memory); 1 when inactive.
  int local_size() const { return local_size_; }
  /// The run's domain: a slab decomposition over every process of the
  /// launch when active (even one), else the one-process SerialDomain.
  std::unique_ptr<Domain> make_domain(const Scene& scene) const;
  /// The run's snapshots.h5 in `dir`: written collectively by every process
  /// of the launch when active, else by this process alone.
  /// With `resume_from`, the existing file continued after its first
  /// *resume_from snapshots.
  /// `stem` names the files (snapshot_writer.hpp).
  std::unique_ptr<SnapshotWriter> make_snapshot_writer(const std::filesystem::path& dir,
                                                       std::optional<std::size_t> resume_from = {},
                                                       const std::string& stem = "snapshots") const;
  /// The run's checkpoints in `dir`, written like its snapshots.
  std::unique_ptr<CheckpointWriter> make_checkpoint_writer(const std::filesystem::path& dir) const;
  /// End every process of the launch (an error on some processes only).
  [[noreturn]] void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

/// Whether the environment shows an MPI launcher (Open MPI, PMIx, PMI, Slurm).
bool launched_by_mpi();

}  // namespace reefsph
