/// \file snapshot_writer.hpp
/// snapshots.h5 and snapshots.xdmf: one group per output time,
/// /snapshots/NNNNNN with attribute `time` (s) and datasets `id` (N),
/// `position` (N x 2, m), `velocity` (N x 2, m/s), `density` (N, kg/m^3) and
/// `pressure` (N, Pa). Rows are in storage (cell) order, in a parallel run
/// rank by rank: match particles by id.
/// `/vertices_N` holds 0..N-1, the vertex cells the XDMF index points to.
///
/// Safety: the HDF5 file is closed after every snapshot, and the XDMF index is
/// rewritten through a temporary file and a rename, so a later failure never
/// leaves earlier snapshots unreadable.
///
/// In a parallel run (an MpiDomain) every rank writes its rows of the same
/// datasets collectively through MPI-IO: one file, the same layout; rank 0
/// writes the XDMF index.
#pragma once

#include <mpi.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/run/state.hpp"
#include "parallel/h5_handle.hpp"

namespace reefsph {

class SnapshotWriter {
 public:
  /// Creates DIR/snapshots.h5: collective over `comm`, or by this process
  /// alone with MPI_COMM_NULL. With `resume_from` (a resumed run): opens the
  /// existing file instead, keeps its first `*resume_from` snapshots, removes
  /// any later ones (written after the checkpoint the run resumes from) and
  /// appends after them.
  /// `stem` names the two files (STEM.h5, STEM.xdmf): "unstable" for the
  /// state a run stopped in.
  SnapshotWriter(const std::filesystem::path& dir, MPI_Comm comm, std::optional<std::size_t> resume_from = {},
                 std::string stem = "snapshots");
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  /// Append the state's owned particles as the next snapshot (collective).
  void write(const SimState& state);
  std::size_t count() const { return entries_.size(); }

 private:
  void write_xdmf() const;
  /// Read the first `keep` snapshots' entries and unlink the later groups.
  void reopen(std::size_t keep);
  struct Entry {
    std::string group;
    double time;
    std::size_t n;
  };
  std::filesystem::path dir_;
  std::string stem_;
  H5Handle access_, transfer_;  // property lists (H5P_DEFAULT, not closed, in serial)
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace reefsph
