/// \file lattice.cpp
#include "core/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace reefsph {

ParticleSet<2> fill_water(const Scene& scene, const Walls& walls, std::vector<std::string>* warnings) {
  const double dp = scene.particles.dp;
  const double min_dist = scene.particles.min_wall_distance_over_dp * dp * (1.0 - 1e-9);
  const auto& fl = scene.fluid;
  std::vector<Vec2> pos;
  std::vector<double> surface;
  for (const auto& w : scene.water) {
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& q : w.polygon) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const long nx = static_cast<long>(std::floor((hi.x() - lo.x()) / dp + 1e-9));
    const long ny = static_cast<long>(std::floor((hi.y() - lo.y()) / dp + 1e-9));
    const double filled = lo.y() + static_cast<double>(ny) * dp;
    if (warnings && filled < w.surface - 1e-6 * dp) {
      std::ostringstream m;
      m << w.name << ": the lattice fills to y = " << filled << " m, below surface = " << w.surface
        << " m (the region's height is not a multiple of dp = " << dp << " m); gauges read from still_level";
      warnings->push_back(m.str());
    }
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const Vec2 x = lo + dp * Vec2(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5);
        if (!point_in_polygon(w.polygon, x)) continue;
        if (!walls.empty() && walls.distance(x) < min_dist) continue;
        pos.push_back(x);
        surface.push_back(w.surface);
      }
  }
  ParticleSet<2> ps;
  ps.resize(pos.size());
  ps.set_owned(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    ps.x(0)[i] = pos[i].x();
    ps.x(1)[i] = pos[i].y();
    const double p = fl.rho0 * fl.g * std::max(0.0, surface[i] - pos[i].y());
    ps.p()[i] = p;
    ps.rho()[i] = fl.rho0 + p / (fl.c0 * fl.c0);
    ps.rho_half()[i] = ps.rho()[i];
    ps.m()[i] = fl.rho0 * dp * dp;
    ps.id()[i] = i;
  }
  return ps;
}

}  // namespace reefsph
