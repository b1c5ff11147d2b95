/// \file config.hpp
/// Scene-file access: TOML documents with typed, range-checked reads, dotted
/// overrides from the command line, and unknown-key detection.
///
/// Every error names the source (file path, built-in scene or --set), the line,
/// the dotted key and the offending value, and is thrown as InputError.
#pragma once

#include <toml++/toml.h>

#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry/vec.hpp"

namespace reefsph {

/// Bad input: the program reports it and exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An allowed interval for a number; open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range between(double a, double b) { return {a, b, false, false}; }
  static Range at_least(double a) { return {a, std::numeric_limits<double>::infinity(), false, false}; }
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  /// "must be > 0", for messages.
  std::string describe() const;
  /// "> 0", "in [0.5, 3]", for the reference; empty when unbounded.
  std::string text() const;
};

class Config;

/// One table of the scene (e.g. [particles] or one [[water]] entry).
class Section {
 public:
  Section(Config& cfg, const toml::table* table, std::string path);

  bool present() const { return table_ != nullptr; }
  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }

  double real(const std::string& key, std::optional<double> def, Range range = {});
  /// A number, or the string "auto" (nullopt: the caller derives it).
  std::optional<double> real_or_auto(const std::string& key, std::optional<double> def, Range range = {});
  long integer(const std::string& key, std::optional<long> def, Range range = {});
  bool boolean(const std::string& key, std::optional<bool> def);
  std::string text(const std::string& key, std::optional<std::string> def,
                   const std::vector<std::string>& choices = {});
  /// A list of [x, y] points, required, at least min_points of them.
  std::vector<Vec2> points(const std::string& key, std::size_t min_points);
  /// A list of strings; empty when absent.
  std::vector<std::string> strings(const std::string& key);
  /// An [x, y] point; nullopt when absent.
  std::optional<Vec2> point(const std::string& key);

  /// Sub-table (may be absent) and array of tables.
  Section table(const std::string& key);
  std::vector<Section> tables(const std::string& key);

  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

 private:
  const toml::node* node(const std::string& key) const;
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  Config& cfg_;
  const toml::table* table_;
  std::string path_;
};

/// A parsed scene document.
class Config {
 public:
  static Config from_file(const std::string& path);
  static Config from_string(const std::string& text, const std::string& source);

  /// Apply "dotted.key=VALUE"; VALUE is read as TOML, and as a plain string
  /// when it is not valid TOML (so --set scheme.name=conventional works).
  void set(const std::string& assignment);

  Section root() { return Section(*this, &root_, ""); }
  /// Error for every key that no module read (unknown keys).
  void check_all_used() const;

  const std::string& source() const { return source_; }
  const toml::table& table() const { return root_; }
  /// Where a key came from: "file:line" or "--set key=value".
  std::string where(const std::string& dotted, const toml::node* n) const;
  void mark_used(const std::string& dotted) { used_.insert(dotted); }

 private:
  toml::table root_;
  std::string source_;
  std::set<std::string> used_;
  std::map<std::string, std::string> overrides_;  // dotted key -> "--set ..." text
};

/// TOML rendering of a node, for messages.
std::string to_text(const toml::node& n);

}  // namespace reefsph
