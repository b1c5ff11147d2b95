/// \file scheme.hpp
/// A scheme is a kernel, a set of pair terms and an integrator, chosen by name
/// at run time:
///
/// | scheme         | kernel          | momentum        | time stepping     |
/// |----------------|-----------------|-----------------|-------------------|
/// | "improved"     | Wendland C2 (3) | (5)             | symplectic Euler  |
/// | "conventional" | cubic spline (4)| (7) + (8)       | leap-frog         |
/// | "delta-plus"   | Wendland C2 (3) | (5)             | symplectic Euler  |
///
/// "delta-plus" is the improved scheme with other defaults: no Shepard
/// smoothing, Antuono's density diffusion and particle shifting
/// (regularise.hpp), as in delta-plus SPH; not in the paper. Both also run
/// with the leap-frog (scheme.integrator): one fused pass a step, no pairs
/// recorded, Fourtakas' diffusion in place of Antuono's.
/// Both use continuity (9), the equation of state (10), the time step (11),
/// optional Shepard smoothing (12) and the wall layer (13).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>

#include "core/geometry/walls.hpp"
#include "core/particles/cell_list.hpp"
#include "core/physics/pair_loop.hpp"
#include "core/run/domain.hpp"
#include "core/run/state.hpp"
#include "core/scene/scene.hpp"

namespace reefsph {

class WallImages;

/// What a scheme's step works on. Owned by the Simulation.
struct StepContext {
  SimState& state;
  CellList<2>& cells;
  const Walls& walls;
  Domain& domain;
  const Scene& scene;
  Threading threading;
  bool reference_loop;  // all-pairs loop instead of cell lists (testing)
  double dt;
  Vec2 gravity;
  long lost = 0;  // particles found behind a wall in this step
  // The one of them with the smallest id, and where it was (for the message).
  std::uint64_t lost_id = std::numeric_limits<std::uint64_t>::max();
  Vec2 lost_at = Vec2::Zero();
  // This step's wall images, when the scheme keeps them for its passes
  // (wall_ghosts.hpp); null: every pass scans for them.
  WallImages* images = nullptr;
};

class Scheme {
 public:
  virtual ~Scheme() = default;
  virtual const char* name() const = 0;
  virtual const char* kernel_name() const = 0;
  virtual const char* integrator_name() const = 0;
  /// Whether the integrator keeps the half-step velocity and density from
  /// one step to the next (the leap-frog does; ParticleSet::kVHalf).
  virtual bool carries_half_step() const { return false; }
  /// Radius of the kernel's support, m: the reach of every pair pass, and so
  /// the side of the neighbour-search cells.
  virtual double support() const = 0;
  /// Advance the state by one time step of ctx.dt. On entry the particles
  /// are sorted into ctx.cells at the current positions and the halo is
  /// complete (Simulation::step does that).
  virtual void step(StepContext& ctx) = 0;
};

std::unique_ptr<Scheme> make_scheme(const Scene& scene);

}  // namespace reefsph
