/// \file gauges.cpp
#include "core/waves/gauges.hpp"

#include <algorithm>
#include <limits>

namespace reefsph {

double fluid_fraction(const ParticleSet<2>& ps, const CellList<2>& cells, const WendlandC2<2>& k, const Vec2& p) {
  double f = 0.0;
  const double s2 = k.support() * k.support();
  for (const auto nb : cells.stencil(cells.rank_of_point(p))) {
    if (nb < 0) continue;
    cells.for_each_in(static_cast<std::size_t>(nb), [&](std::uint32_t b) {
      const double dx = p.x() - ps.x(0)[b], dy = p.y() - ps.x(1)[b];
      const double r2 = dx * dx + dy * dy;
      if (r2 < s2) f += ps.mass(b) / ps.rho()[b] * k.W(std::sqrt(r2));
    });
  }
  return f;
}

double surface_height(const ParticleSet<2>& ps, const CellList<2>& cells, const WendlandC2<2>& k, double x) {
  const auto& g = cells.grid();
  const double s = k.support();
  // Highest particle within one support of the line.
  double top = -std::numeric_limits<double>::infinity();
  const int cx = g.coord(0, x);
  for (int iy = 0; iy < g.n[1]; ++iy)
    for (int ix = std::max(0, cx - 1); ix <= std::min(g.n[0] - 1, cx + 1); ++ix) {
      cells.for_each_in(cells.rank_of({ix, iy}), [&](std::uint32_t b) {
        if (std::abs(ps.x(0)[b] - x) < s) top = std::max(top, ps.x(1)[b]);
      });
    }
  if (!std::isfinite(top)) return std::numeric_limits<double>::quiet_NaN();
  // Walk down from above the highest particle until the fraction reaches 1/2,
  // then interpolate between the last two samples.
  const double dy = 0.1 * k.h;
  double f_prev = 0.0;
  for (double y = top + s - dy; y > top - 4.0 * s; y -= dy) {
    const double f = fluid_fraction(ps, cells, k, Vec2(x, y));
    if (f >= 0.5) return y + dy * (f - 0.5) / (f - f_prev);
    f_prev = f;
  }
  return top;  // a thin sheet that never reaches 1/2: its top particle
}

}  // namespace reefsph
