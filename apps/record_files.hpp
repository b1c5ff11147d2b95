/// \file record_files.hpp
/// Files a run rewrites whole: write_atomically(), and the decomposition's
/// record files (balance.csv) over every invocation of one run. Each
/// invocation's domain logs only its own events; the files are rewritten
/// whole (through a temporary file and a rename) at every checkpoint, whose
/// record keeps their sizes as it keeps the row files' (run_outputs.hpp),
/// and at the end. A resumed run keeps the bytes its checkpoint counted (the
/// rows written before it) and writes its own rows after them, so that the
/// file tells the whole run, phase by phase (settling, then the run proper);
/// a run killed without warning leaves the rows up to its last checkpoint.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "apps/run_outputs.hpp"
#include "core/run/domain.hpp"

namespace reefsph {

/// Write through a temporary file and a rename: never a half-written file
/// (the temporary is removed when the write fails); std::runtime_error then.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// The record files (balance.csv) of one run over its invocations.
class RecordFiles {
 public:
  /// A fresh run (no `sizes`) keeps nothing; a resumed one keeps, of each of
  /// `dir`'s record files that `domain` writes, the bytes `sizes` (the
  /// checkpoint's) counted. A file shorter than that, or whose header is not
  /// this version's, keeps no rows.
  RecordFiles(const std::filesystem::path& dir, const Domain& domain, const FileSizes* sizes);
  /// Write each of domain.records(): the kept rows, then this invocation's;
  /// with `sizes`, each file's bytes as written (a checkpoint's record).
  void write(const Domain& domain, FileSizes* sizes = nullptr) const;

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::string> kept_;  // file name -> kept rows (without the header)
};

}  // namespace reefsph
