/// \file record_files.hpp
/// Files a run rewrites whole: write_atomically(), and the decomposition's
/// record files (balance.csv) over every invocation of one run. Each
/// invocation's domain logs only its own events; a resumed run keeps the
/// rows an earlier invocation wrote before the checkpoint it resumes from and
/// writes its own after them, so that the file tells the whole run, phase by
/// phase (settling, then the run proper). Rows of an earlier invocation after
/// that checkpoint are dropped: the resumed run goes over those steps again.
/// The files are rewritten whole (through a temporary file and a rename) at
/// every checkpoint and at the end, so that a run killed without warning
/// leaves the rows up to its last checkpoint.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "core/run/domain.hpp"

namespace reefsph {

/// Write through a temporary file and a rename: never a half-written file
/// (the temporary is removed when the write fails); std::runtime_error then.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// The record files (balance.csv) of one run over its invocations.
class RecordFiles {
 public:
  /// A fresh run keeps nothing. A run resumed at (phase, step) keeps, of each
  /// of `dir`'s record files that `domain` writes, the rows before that
  /// point: rows of an earlier phase, and rows of the same phase at an
  /// earlier step. A file whose header is not this version's (or a missing
  /// file) keeps no rows.
  RecordFiles(const std::filesystem::path& dir, const Domain& domain, bool fresh, const std::string& phase, long step);
  /// Write each of domain.records(): the kept rows, then this invocation's.
  void write(const Domain& domain) const;

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::string> kept_;  // file name -> kept rows (without the header)
};

}  // namespace reefsph
