/// \file lattice.hpp
/// Initial state (docs/design.md, section 1): particles on a square lattice of
/// spacing dp filling each water polygon, none closer than
/// min_wall_distance_over_dp * dp to a wall (with fill_wall_gaps, a node too
/// close to a wall is moved out to that distance along the wall normal where
/// it then keeps 0.75 dp from every other particle, so that sloping walls
/// do not leave a gap of lost volume); mass rho0 dp^2 (per unit depth),
/// hydrostatic pressure p = rho0 g (surface - y) and rho = rho0 + p / c0^2,
/// the equation of state (10) inverted.
#pragma once

#include "core/geometry/walls.hpp"
#include "core/particles/particles.hpp"
#include "core/scene/scene.hpp"

namespace reefsph {

/// Particles of every [[water]] region, ids 0..N-1 in generation order.
/// Lattice nodes sit at (i + 1/2) dp from the lower-left corner of each
/// region's bounding box.
/// When a region's lattice does not reach its `surface` (the region's height
/// is not a multiple of dp) a message is appended to `warnings`. The set
/// holds the carried columns `use` names (ParticleSet::use_columns) from
/// the start, so that the set-up never touches columns the run then frees;
/// the step-local ones but the rates are taken into use once the lattice's
/// own lists are freed, which keeps them out of the set-up's peak.
ParticleSet<2> fill_water(const Scene& scene, const Walls& walls, std::vector<std::string>* warnings = nullptr,
                          const ColumnUse& use = {});

}  // namespace reefsph
