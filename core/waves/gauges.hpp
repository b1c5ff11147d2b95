/// \file gauges.hpp
/// Wave gauges: the free-surface elevation at a fixed x, measured from the
/// particles. The surface is the highest point on the vertical line x where
/// the fluid fraction sum_b (m_b/rho_b) W(|p - r_b|) (Wendland C2, the
/// scheme's h) reaches 1/2; the elevation is that height minus the still-water
/// level. The same measurement serves both schemes.
#pragma once

#include <cmath>

#include "core/particles/cell_list.hpp"
#include "core/particles/particles.hpp"
#include "core/physics/kernels.hpp"

namespace reefsph {

/// Height (m) of the free surface above y = 0 at x; NaN where no particle is
/// within one kernel support of the line (a dry gauge).
double surface_height(const ParticleSet<2>& ps, const CellList<2>& cells, const WendlandC2<2>& k, double x);

/// Fluid fraction at point p (1 inside the water, 1/2 at a flat surface).
double fluid_fraction(const ParticleSet<2>& ps, const CellList<2>& cells, const WendlandC2<2>& k, const Vec2& p);

}  // namespace reefsph
