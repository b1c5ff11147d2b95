/// \file validate.cpp
/// Checks of a read scene that no single key can make: the geometry (water
/// polygons that cross themselves or lie outside the walls, a paddle that is
/// not a vertical piston, gauges off the flume) and the size of the run (more
/// particles than the machine's memory holds, more steps than a run can
/// take). Each names the file, the key and the value, before anything is
/// allocated or written.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/scene/scene.hpp"

namespace reefsph {

namespace {

std::string point_text(const Vec2& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << "]";
  return s.str();
}

/// Whether segments [a, b] and [c, d] cross or touch (orientation tests).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    return (v > 0.0) - (v < 0.0);
  };
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on segment pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& q = p[i];
    const Vec2& r = p[(i + 1) % p.size()];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return 0.5 * std::abs(a);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Bytes per particle at a run's peak: the particle columns, cells and
/// buffers (320, a margin over the conventional scheme's measured peak),
/// with the pairs and images on top. For the reef tank at 287,714
/// particles this gives 320, 384 and 448 bytes against the 294, 324 and
/// 403 measured for conventional, improved (h = 1.5 dp) and delta-plus
/// (h = 2 dp) on 2026-12-21 (perf/speed.md): an upper bound of what a
/// machine can run; `reefsph check` estimates a run's own peak more
/// closely.
double peak_bytes_per_particle(const Scene& sc) { return 320.0 + pair_and_image_bytes_per_particle(sc); }

}  // namespace

double pairs_per_particle(double h_over_dp) { return 0.9 * std::numbers::pi * 4.0 * h_over_dp * h_over_dp; }

double pair_and_image_bytes_per_particle(const Scene& sc) {
  double b = 0.0;
  // A pair's 2 bytes (neighbour_list.hpp; the rare rows with a neighbour
  // more than 32,767 indices away hold 4); a row's start, count and width.
  if (sc.scheme.records_pairs()) b += 2.0 * pairs_per_particle(sc.particles.h_over_dp) + 13.0;
  if (sc.walls.model == WallModel::ghosts) b += 25.0;
  return b;
}

void validate_scene(const Scene& sc, Section& root) {
  std::vector<Section> water = root.tables("water");
  // The walls' extent: water and gauges beyond it have nothing to hold them.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& l : sc.walls.lines)
    for (const auto& q : l.points) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  const bool walled = !sc.walls.lines.empty();
  double area = 0.0;
  for (std::size_t w = 0; w < sc.water.size(); ++w) {
    // A polygon may repeat its first point at the end: that closes it, it
    // is not an edge of its own.
    std::vector<Vec2> p = sc.water[w].polygon;
    if (p.size() > 3 && p.back() == p.front()) p.pop_back();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        if (j == i + 1 || (i == 0 && j == p.size() - 1)) continue;  // neighbouring edges share a point
        if (segments_meet(p[i], p[(i + 1) % p.size()], p[j], p[(j + 1) % p.size()]))
          water[w].fail("polygon", "crosses itself: edge " + std::to_string(i + 1) + " (" + point_text(p[i]) + " to " +
                                       point_text(p[(i + 1) % p.size()]) + ") meets edge " + std::to_string(j + 1) +
                                       " (" + point_text(p[j]) + " to " + point_text(p[(j + 1) % p.size()]) + ")");
      }
    if (walled)
      for (const auto& q : p)
        if ((q.array() < lo.array() - 1e-9).any() || (q.array() > hi.array() + 1e-9).any())
          water[w].fail("polygon", "point " + point_text(q) + " lies outside the walls, which span " + point_text(lo) +
                                       " to " + point_text(hi));
    area += polygon_area(p);
  }
  // Size: refused before the lattice is allocated.
  const double dp = sc.particles.dp;
  const double particles = area / (dp * dp);
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  // Under an MPI launcher each rank holds its share, and the ranks on one
  // node share its memory (Open MPI's and MPICH's launch sizes).
  auto env = [](const char* a, const char* b) {
    const char* v = std::getenv(a);
    if (!v) v = std::getenv(b);
    return v ? std::max(1.0, std::atof(v)) : 1.0;
  };
  const double node_share =
      env("OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS") / env("OMPI_COMM_WORLD_SIZE", "PMI_SIZE");
  const double bytes = particles * std::min(1.0, node_share) * peak_bytes_per_particle(sc);
  if (particles > 2e9 || (memory > 0.0 && bytes > memory)) {
    std::ostringstream m;
    m << "dp = " << dp << " m fills the water (" << area << " m^2) with about " << particles << " particles: about "
      << bytes / 1e9 << " GB at the peak, more than this machine's " << memory / 1e9 << " GB of memory";
    if (particles > 2e9) m << " (and more than the 2e9 particles one run can index)";
    root.table("particles").fail("dp", m.str());
  }
  if (static_cast<double>(sc.time.end) / sc.dt() > 1e10) {
    std::ostringstream m;
    m << "gives " << sc.time.end / sc.dt() << " steps of dt = " << sc.dt() << " s: more than the 1e10 steps a run "
      << "can take";
    root.table("time").fail("end", m.str());
  }
  if (sc.wave.enabled) {
    for (const auto& l : sc.walls.lines) {
      if (l.name != sc.wave.paddle) continue;
      for (const auto& q : l.points)
        if (std::abs(q.x() - l.points.front().x()) > 1e-9)
          root.table("wave").fail("paddle", "the paddle '" + l.name +
                                                "' must be a vertical line (a piston): its "
                                                "points " +
                                                point_text(l.points.front()) + " and " + point_text(q) +
                                                " differ in x");
    }
  }
  // Gauges read the surface at an x the flume has.
  if (walled) {
    std::vector<Section> points = root.table("gauges").tables("point");
    for (std::size_t i = 0; i < sc.gauges.points.size(); ++i) {
      const auto& g = sc.gauges.points[i];
      if (g.x >= lo.x() - 1e-9 && g.x <= hi.x() + 1e-9) continue;
      const std::string why = "gauge '" + g.name + "' at x = " + num(g.x) +
                              " m lies outside the walls, which span x = " + num(lo.x()) + " to " + num(hi.x()) + " m";
      if (i < points.size()) points[i].fail("x", why);
      root.table("gauges").fail("array_to", why);
    }
  }
}

}  // namespace reefsph
