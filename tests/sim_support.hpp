// Helpers shared by the physics regression tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/run/simulation.hpp"
#include "core/scene/scene.hpp"

namespace reefsph::testing {

inline Scene builtin(const std::string& name, const std::vector<std::string>& sets = {}) {
  Config c = open_scene(name, sets);
  return read_scene(c);
}

/// Two-column reference table (comment lines start with '#').
inline std::vector<std::pair<double, double>> read_table(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double a, b;
    if (s >> a >> b) rows.emplace_back(a, b);
  }
  return rows;
}

/// Linear interpolation in a table sorted by its first column.
inline double interpolate(const std::vector<std::pair<double, double>>& t, double x) {
  if (x <= t.front().first) return t.front().second;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (x <= t[i].first) {
      const double w = (x - t[i - 1].first) / (t[i].first - t[i - 1].first);
      return (1 - w) * t[i - 1].second + w * t[i].second;
    }
  return t.back().second;
}

/// Least-squares slope of y(x) over the points with x in [lo, hi].
inline double slope(const std::vector<std::pair<double, double>>& t, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : t)
    if (x >= lo && x <= hi) {
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace reefsph::testing
