/// \file snapshot_writer.hpp
/// snapshots.h5 and snapshots.xdmf: one group per output time,
/// /snapshots/NNNNNN with attribute `time` (s) and datasets `id` (N),
/// `position` (N x 2, m), `velocity` (N x 2, m/s), `density` (N, kg/m^3) and
/// `pressure` (N, Pa). Rows are in storage (cell) order: match particles by id.
/// `/vertices_N` holds 0..N-1, the vertex cells the XDMF index points to.
///
/// Safety: the HDF5 file is closed after every snapshot, and the XDMF index is
/// rewritten through a temporary file and a rename, so a later failure never
/// leaves earlier snapshots unreadable.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/state.hpp"

namespace reefsph {

class SnapshotWriter {
 public:
  explicit SnapshotWriter(const std::filesystem::path& dir);
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  void write(const SimState& state);
  std::size_t count() const { return entries_.size(); }

 private:
  void write_xdmf() const;
  struct Entry {
    std::string group;
    double time;
    std::size_t n;
  };
  std::filesystem::path dir_;
  std::int64_t file_ = -1;  // hid_t
  std::vector<Entry> entries_;
  std::vector<double> buf_;
  std::vector<std::uint64_t> ids_;
};

}  // namespace reefsph
