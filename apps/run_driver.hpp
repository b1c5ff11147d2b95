/// \file run_driver.hpp
/// Runs a scene and writes its results: run.json, diagnostics.csv,
/// snapshots.h5 and snapshots.xdmf, all in one output folder.
#pragma once

#include <filesystem>
#include <string>

#include "core/run/domain.hpp"
#include "core/scene/scene.hpp"
#include "parallel/mpi_session.hpp"

namespace reefsph {

/// Exit codes of the reefsph program.
enum ExitCode : int { kSuccess = 0, kOtherError = 1, kBadInput = 2, kUnstable = 3 };

struct RunOptions {
  std::filesystem::path out;  // output folder
  int threads = 1;
  bool quiet = false;
  std::string command_line;
};

/// The time now, UTC, as 2026-12-15T07:39:29Z.
std::string utc_now();
/// Write through a temporary file and a rename: never a half-written file
/// (the temporary is removed when the write fails); std::runtime_error then.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// Run to scene.time.end on `domain` (every rank calls it); returns an
/// ExitCode. Rank 0 writes the files, all ranks write snapshots.h5.
int run_scene(const Scene& scene, const RunOptions& options, Domain& domain, const MpiSession& session);

}  // namespace reefsph
