/// \file run_outputs.hpp
/// The row files of a run: diagnostics.csv, gauges.csv and paddle.csv, and
/// the gauge records kept for the end analysis (waves.json). Each can start
/// afresh or continue a run resumed from a checkpoint: the file is cut back
/// to the size it had at the checkpoint (rows written after it would be
/// written again) and appended to.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/run/simulation.hpp"

namespace reefsph {

/// The file's bytes at a checkpoint, by file name (diagnostics.csv, ...).
using FileSizes = std::map<std::string, std::uintmax_t>;

/// Open `path` for appending after cutting it back to `size` bytes; a file
/// shorter than that (or missing) is not this run's: std::runtime_error.
std::ofstream reopen_for_append(const std::filesystem::path& path, std::uintmax_t size);

class DiagnosticsCsv {
 public:
  /// A new file with its header, or (resume_size) the existing one continued.
  DiagnosticsCsv(const std::filesystem::path& path, std::optional<std::uintmax_t> resume_size);
  void write(const Diagnostics& d);
  /// Bytes in the file (everything written is flushed).
  std::uintmax_t size() const { return std::filesystem::file_size(path_); }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

/// gauges.csv and paddle.csv, one row per gauge interval; the records are
/// kept for the wave analysis at the end (waves.json).
class WaveRecorder {
 public:
  /// Every rank records (the gauges are collective); `writer` writes the
  /// files. With `resume` (a checkpoint's file sizes), the files are
  /// continued and restore() must give the records.
  WaveRecorder(const std::filesystem::path& dir, const Scene& sc, bool paddle, bool writer,
               const FileSizes* resume = nullptr);
  /// The records up to the checkpoint.
  void restore(std::vector<double> times, std::vector<std::vector<double>> records);
  /// One row (collective).
  void write(Simulation& sim);
  /// waves.json: the target wave and the analysis of every record.
  nlohmann::ordered_json analysis(const Simulation& sim) const;
  /// Sizes of the files this recorder writes (on the writing rank).
  void sizes(FileSizes& out);
  const std::vector<double>& times() const { return times_; }
  const std::vector<std::vector<double>>& records() const { return records_; }

 private:
  const Scene& sc_;
  std::filesystem::path dir_;
  bool has_gauges_ = false;
  std::ofstream gauges_, paddle_;
  std::vector<double> eta_, times_;
  std::vector<std::vector<double>> records_;
};

/// A duration for the progress line: 42s, 3m07s, 2h05m.
std::string duration(double seconds);

/// The run's progress on one terminal line (stderr), redrawn at most twice
/// a second and at the last step; nothing when not enabled.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), start_(Clock::now()), last_(start_) {}
  /// After a step: `done` of `total` steps of this invocation; the run at
  /// time t, step `step` of `steps`.
  void update(long done, long total, double t, long step, long steps);
  /// End the line (before a message or at the end).
  void end() const;

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  Clock::time_point start_, last_;
};

}  // namespace reefsph
