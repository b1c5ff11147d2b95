/// \file run_driver.hpp
/// Runs a scene and writes its results: run.json, diagnostics.csv,
/// snapshots.h5 and snapshots.xdmf (with gauges.csv, paddle.csv and
/// waves.json for wave scenes), all in one output folder, and the
/// checkpoints a run resumes from (checkpoint.h5, checkpoint.prev.h5).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/record_files.hpp"
#include "core/run/domain.hpp"
#include "core/scene/scene.hpp"
#include "parallel/checkpoint.hpp"
#include "parallel/mpi_session.hpp"

namespace reefsph {

/// Exit codes of the reefsph program.
enum ExitCode : int { kSuccess = 0, kOtherError = 1, kBadInput = 2, kUnstable = 3, kStopped = 4 };

struct RunOptions {
  std::filesystem::path out;  // output folder
  int threads = 1;
  bool quiet = false;
  std::string command_line;
  /// What `reefsph resume` reopens: the scene as given (a file's absolute
  /// path, or a built-in name) and the --set overrides in order.
  std::string scene_argument;
  std::vector<std::string> sets;
  bool force = false;           // overwrite a previous run in `out`
  long stop_after_steps = 0;    // stop (with a checkpoint) after this many steps of this invocation; 0: none
  double max_wall_seconds = 0;  // stop (with a checkpoint) when this much wall time has passed; 0: none
};

/// A checkpoint to resume from, with the run driver's record parsed.
struct ResumePoint {
  Checkpoint checkpoint;
  nlohmann::json meta;
  std::string skipped;  // why the newer checkpoint could not be read, when the older one is resumed
};

/// The newest complete checkpoint in `dir` (every rank reads it);
/// InputError when there is none.
ResumePoint load_resume_point(const std::filesystem::path& dir);
/// Make `scene` the checkpoint's run again: when only time.end changed, the
/// output intervals that default from it keep the first run's values. Any
/// other difference in the resolved parameters (but for time.end, the
/// checkpoint intervals and the parallel layout) is an InputError naming the
/// keys, as is a time.end before the checkpoint. A key whose default has
/// changed since (scheme.pair_precision) takes the checkpoint's value unless
/// the scene or a --set gives it (`cfg`, the document `scene` was read from).
void match_resume_point(Scene& scene, Config& cfg, const ResumePoint& resume, const std::filesystem::path& dir);

/// The time now, UTC, as 2026-12-15T07:39:29Z.
std::string utc_now();

/// Run to scene.time.end on `domain` (every rank calls it), from the start
/// or from `resume`; returns an ExitCode. Rank 0 writes the files, all ranks
/// write snapshots.h5 and the checkpoints. An output folder that holds a
/// previous run is an InputError unless options.force (which removes its
/// files first) or a resume.
int run_scene(const Scene& scene, const RunOptions& options, Domain& domain, const MpiSession& session,
              ResumePoint* resume = nullptr);

}  // namespace reefsph
