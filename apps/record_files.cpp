#include "apps/record_files.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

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

/// A record file's text split after its header line.
std::pair<std::string, std::string> split_header(const std::string& text) {
  const auto cut = text.find('\n');
  if (cut == std::string::npos) return {text + "\n", ""};
  return {text.substr(0, cut + 1), text.substr(cut + 1)};
}

/// The rows among the first `size` bytes of `path`, when they start with `header`.
std::string kept_rows(const fs::path& path, const std::string& header, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string head(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(head.data(), static_cast<std::streamsize>(size)) || head.rfind(header, 0) != 0) return {};
  return head.substr(header.size());
}

}  // namespace

RecordFiles::RecordFiles(const fs::path& dir, const Domain& domain, const FileSizes* sizes) : dir_(dir) {
  if (!sizes) return;
  for (const auto& [name, text] : domain.records())
    if (const auto s = sizes->find(name); s != sizes->end())
      kept_[name] = kept_rows(dir / name, split_header(text).first, s->second);
}

void RecordFiles::write(const Domain& domain, FileSizes* sizes) const {
  for (const auto& [name, text] : domain.records()) {
    const auto [header, rows] = split_header(text);
    const auto k = kept_.find(name);
    const std::string all = header + (k == kept_.end() ? "" : k->second) + rows;
    write_atomically(dir_ / name, all);
    if (sizes) (*sizes)[name] = all.size();
  }
}

}  // namespace reefsph
