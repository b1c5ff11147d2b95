#include "apps/record_files.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace reefsph {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
    if (!o) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  std::filesystem::rename(tmp, path);
}

namespace {

namespace fs = std::filesystem;

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) out.push_back(f);
  return out;
}

/// Where a phase stands in a run: settling comes first; -1 for no phase.
int phase_order(const std::string& phase) {
  if (phase == "settle") return 0;
  if (phase == "run") return 1;
  return -1;
}

/// The rows of `path` (its header equal to `header`) before (phase, step).
std::string rows_before(const fs::path& path, const std::string& header, const std::string& phase, long step) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line) || line != header) return {};
  const auto names = fields(header);
  std::size_t p = names.size(), s = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "phase") p = i;
    if (names[i] == "step") s = i;
  }
  if (p == names.size() || s == names.size()) return {};
  const int order = phase_order(phase);
  std::string kept;
  while (std::getline(in, line)) {
    const auto f = fields(line);
    if (f.size() != names.size()) break;  // a torn last line: nothing after it is read
    long row_step = 0;
    const auto [end, err] = std::from_chars(f[s].data(), f[s].data() + f[s].size(), row_step);
    const int row_order = phase_order(f[p]);
    if (err != std::errc() || end != f[s].data() + f[s].size() || row_order < 0) break;
    if (row_order > order || (row_order == order && row_step >= step)) break;
    kept += line + "\n";
  }
  return kept;
}

std::string header_of(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

RecordFiles::RecordFiles(const fs::path& dir, const Domain& domain, bool fresh, const std::string& phase, long step)
    : dir_(dir) {
  if (fresh) return;
  for (const auto& [name, text] : domain.records()) kept_[name] = rows_before(dir / name, header_of(text), phase, step);
}

void RecordFiles::write(const Domain& domain) const {
  for (const auto& [name, text] : domain.records()) {
    const auto cut = text.find('\n');
    const std::string header = text.substr(0, cut + 1), rows = cut == std::string::npos ? "" : text.substr(cut + 1);
    const auto k = kept_.find(name);
    write_atomically(dir_ / name, header + (k == kept_.end() ? "" : k->second) + rows);
  }
}

}  // namespace reefsph
