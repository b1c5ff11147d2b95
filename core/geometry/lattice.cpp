/// \file lattice.cpp
#include "core/geometry/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>

#include "core/scene/config.hpp"
#include "core/scene/keys.hpp"

namespace reefsph {

namespace {

/// Moves each node in `nodes` along the wall normal (the gradient of the
/// wall distance, by central differences) out to `min_dist` from the walls,
/// and keeps it if it is then inside the polygon, at least min_dist from every
/// wall and at least `spacing` from every particle already in `pos`. Nodes
/// are taken in order, so the result is deterministic.
void fill_gaps(const Walls& walls, const std::vector<Vec2>& polygon, const std::vector<Vec2>& nodes, double min_dist,
               double spacing, double dp, std::vector<Vec2>& pos) {
  // Particles hashed by cell of side `spacing`: a 3x3 block holds every
  // particle closer than `spacing`.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [&](long i, long j) {
    return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::int64_t>(j & 0xffffffff);
  };
  auto cell = [&](const Vec2& x) {
    return std::pair<long, long>{static_cast<long>(std::floor(x.x() / spacing)),
                                 static_cast<long>(std::floor(x.y() / spacing))};
  };
  for (std::size_t k = 0; k < pos.size(); ++k) {
    const auto [i, j] = cell(pos[k]);
    grid[key(i, j)].push_back(k);
  }
  const double eps = 1e-3 * dp;
  for (Vec2 x : nodes) {
    for (int iter = 0; iter < 4; ++iter) {
      const double d0 = walls.distance(x);
      if (d0 >= min_dist) break;
      const Vec2 n((walls.distance(x + Vec2(eps, 0.0)) - walls.distance(x - Vec2(eps, 0.0))) / (2 * eps),
                   (walls.distance(x + Vec2(0.0, eps)) - walls.distance(x - Vec2(0.0, eps))) / (2 * eps));
      if (n.norm() < 0.5) break;  // on a ridge of the distance field: no single normal
      x += (min_dist - d0) / n.norm() * n.normalized();
    }
    if (walls.distance(x) < min_dist || !point_in_polygon(polygon, x)) continue;
    const auto [ci, cj] = cell(x);
    bool room = true;
    for (long i = ci - 1; i <= ci + 1 && room; ++i)
      for (long j = cj - 1; j <= cj + 1 && room; ++j) {
        const auto it = grid.find(key(i, j));
        if (it == grid.end()) continue;
        for (const auto k : it->second)
          if ((pos[k] - x).norm() < spacing) {
            room = false;
            break;
          }
      }
    if (!room) continue;
    grid[key(ci, cj)].push_back(pos.size());
    pos.push_back(x);
  }
}

/// The y of the polygon's boundary directly above x (the lowest edge crossing
/// above it), or `fallback` when no edge lies above. Exact for a horizontal
/// edge: its y is returned as stored.
double top_above(const std::vector<Vec2>& poly, const Vec2& x, double fallback) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[j];
    const Vec2& b = poly[i];
    if ((a.x() > x.x()) == (b.x() > x.x())) continue;  // does not span x (half-open, as point_in_polygon)
    const double y = a.y() == b.y() ? a.y() : a.y() + (x.x() - a.x()) * (b.y() - a.y()) / (b.x() - a.x());
    if (y >= x.y() && y < best) best = y;
  }
  return std::isfinite(best) ? best : fallback;
}

}  // namespace

ParticleSet<2> fill_water(const Scene& scene, const Walls& walls, std::vector<std::string>* warnings,
                          const ColumnUse& use) {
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
    std::vector<Vec2> too_close;  // lattice nodes inside the water but within min_dist of a wall
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const Vec2 x = lo + dp * Vec2(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5);
        if (!point_in_polygon(w.polygon, x)) continue;
        if (!walls.empty() && walls.distance(x) < min_dist) {
          too_close.push_back(x);
          continue;
        }
        pos.push_back(x);
      }
    if (scene.particles.fill_wall_gaps && min_dist > 0.0)
      fill_gaps(walls, w.polygon, too_close, min_dist, 0.75 * dp, dp, pos);
    // The level each new particle's pressure is measured from.
    for (std::size_t i = surface.size(); i < pos.size(); ++i)
      surface.push_back(w.pressure == InitialPressure::still_level ? w.surface
                                                                   : top_above(w.polygon, pos[i], w.surface));
  }
  if (pos.size() > std::numeric_limits<ParticleId>::max())
    throw InputError(scene.source + ": particles.dp = " + toml_text(Value(scene.particles.dp)) + " m fills " +
                     std::to_string(pos.size()) + " particles, more than the " +
                     std::to_string(std::numeric_limits<ParticleId>::max()) + " a run can number");
  if (!use.mass && scene.particles.mass != ParticleMass::rho0)
    throw std::logic_error("fill_water: initial-density masses differ, a mass column is needed");
  ParticleSet<2> ps;
  ColumnUse carried = use;
  carried.scratch = carried.regularisation = carried.correction = false;
  ps.use_columns(carried);
  ps.set_uniform_mass(fl.rho0 * dp * dp);
  const double c2 = fl.c0 * fl.c0;
  ps.set_equation_of_state(c2, fl.rho0);
  ps.resize(pos.size());
  ps.set_owned(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    ps.x(0)[i] = pos[i].x();
    ps.x(1)[i] = pos[i].y();
    // The density of the hydrostatic pressure at the particle's depth, and
    // the pressure eq. (10) gives of that density, as every step then works
    // it out (equation_of_state): so p is eq. (10) of rho from the first
    // step on, and a set without a pressure column loses nothing.
    ps.rho()[i] = fl.rho0 + fl.rho0 * fl.g * std::max(0.0, surface[i] - pos[i].y()) / c2;
    if (ps.in_use(ParticleSet<2>::kP)) ps.p()[i] = eq10_pressure(ps.rho()[i], c2, fl.rho0);
    if (use.half_step) ps.rho_half()[i] = ps.rho()[i];
    if (ps.in_use(ParticleSet<2>::kM))
      ps.set_value(ParticleSet<2>::kM, i,
                   (scene.particles.mass == ParticleMass::initial_density ? ps.rho()[i] : fl.rho0) * dp * dp);
    ps.id()[i] = static_cast<ParticleId>(i);
  }
  // The lattice's lists freed, then the step-local columns taken into use.
  std::vector<Vec2>().swap(pos);
  std::vector<double>().swap(surface);
  ps.use_columns(use);
  return ps;
}

}  // namespace reefsph
