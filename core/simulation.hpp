/// \file simulation.hpp
/// The time loop: owns the state, the neighbour structure, the walls and the
/// scheme; asks the Domain for halo refreshes and migration.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "core/cell_list.hpp"
#include "core/domain.hpp"
#include "core/scene.hpp"
#include "core/scheme.hpp"
#include "core/state.hpp"
#include "core/walls.hpp"

namespace reefsph {

/// A run stopped by a detected instability: exit code 3.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Global sums and extremes over the fluid (diagnostics.csv).
struct Diagnostics {
  double time = 0.0;
  long step = 0;
  double mass = 0.0;              // kg (per unit depth in 2D)
  Vec2 momentum = Vec2::Zero();   // kg m/s
  double kinetic_energy = 0.0;    // J
  double potential_energy = 0.0;  // J, m g y
  double internal_energy = 0.0;   // J, sum m c0^2 (ln(rho/rho0) + rho0/rho - 1), the work of eq. (10)
  double wall_energy = 0.0;       // J, spring energy of the wall layer (13)
  double max_speed = 0.0;         // m/s
  double max_density_error = 0.0; // max |rho - rho0| / rho0
};

class Simulation {
 public:
  /// Builds the walls, the initial lattice and the cell grid from the scene.
  Simulation(const Scene& scene, Domain& domain, Threading threading);

  /// One time step; throws InstabilityError when a check fails.
  void step();
  /// Check NaN, density, speed, domain and wall loss; throws InstabilityError.
  void check_health();

  Diagnostics diagnostics();

  const Scene& scene() const { return scene_; }
  SimState& state() { return state_; }
  const SimState& state() const { return state_; }
  const Walls& walls() const { return walls_; }
  const Scheme& scheme() const { return *scheme_; }
  double dt() const { return dt_; }
  std::size_t global_particles();
  /// Domain box: particles leaving it are lost.
  Vec2 box_min() const { return box_lo_; }
  Vec2 box_max() const { return box_hi_; }
  /// Bytes of particle and cell storage (estimate).
  std::size_t memory_bytes() const;

 private:
  Scene scene_;
  Domain& domain_;
  Threading threading_;
  SimState state_;
  Walls walls_;
  CellList<2> cells_;
  std::unique_ptr<Scheme> scheme_;
  double dt_ = 0.0;
  Vec2 box_lo_, box_hi_;
  long lost_since_check_ = 0;
};


}  // namespace reefsph
