/// \file simulation.hpp
/// The time loop: owns the state, the neighbour structure, the walls and the
/// scheme; asks the Domain for halo refreshes and migration.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/geometry/walls.hpp"
#include "core/particles/cell_list.hpp"
#include "core/physics/kernels.hpp"
#include "core/physics/scheme.hpp"
#include "core/run/domain.hpp"
#include "core/run/state.hpp"
#include "core/scene/scene.hpp"
#include "core/waves/wave_maker.hpp"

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
  double mass = 0.0;               // kg (per unit depth in 2D)
  Vec2 momentum = Vec2::Zero();    // kg m/s
  double kinetic_energy = 0.0;     // J
  double potential_energy = 0.0;   // J, m g y
  double internal_energy = 0.0;    // J, sum m c0^2 (ln(rho/rho0) + rho0/rho - 1), the work of eq. (10)
  double wall_energy = 0.0;        // J, spring energy of the wall layer (13)
  double max_speed = 0.0;          // m/s
  double max_density_error = 0.0;  // max |rho - rho0| / rho0
};

class Simulation {
 public:
  /// Builds the walls, the initial lattice and the cell grid from the scene.
  /// With `restored` (a checkpoint's state, every particle of the run, in
  /// any order), starts from it instead of the lattice: the domain keeps its
  /// share and the cell sort restores the storage order, which depends only
  /// on the particles, so the run continues exactly as it would have.
  Simulation(const Scene& scene, Domain& domain, Threading threading, SimState* restored = nullptr);

  /// One time step; throws InstabilityError when a check fails.
  void step();
  /// Step until the step count reaches `end_step` (Scene::steps() for the
  /// run proper, Scene::settle_steps() for the settling phase: each length
  /// is decided there, once), calling after_step(done, total) after each;
  /// returns the steps taken. The settling phase and the run proper both go
  /// through it.
  template <class AfterStep>
  long run_until(long end_step, AfterStep&& after_step) {
    const long total = std::max(0L, end_step - state_.step);
    for (long s = 0; s < total; ++s) {
      step();
      after_step(s + 1, total);
    }
    return total;
  }
  /// The [settle] phase, when the scene has one: steps with the paddle held
  /// still and every velocity relaxed, for settle.time; then (zero_gauges)
  /// the gauges' and eta_0's readings become their zeros, and time, step and
  /// the paddle state start again from 0. Returns the steps taken.
  long settle() {
    return settle([] {});
  }
  /// The same, calling after_step() after each step (a checkpoint's chance);
  /// a state restored in the middle of the phase continues it.
  template <class AfterStep>
  long settle(AfterStep&& after_step) {
    if (!scene_.settle.enabled) return 0;
    settling_ = true;
    const double f = 1.0 / (1.0 + dt_ * scene_.settle.rate);
    const long steps = run_until(scene_.settle_steps(), [&](long, long) {
      relax_velocities([f](std::size_t) { return f; });
      after_step();
    });
    settling_ = false;
    end_settling();
    return steps;
  }
  /// Check NaN, density, speed, domain and wall loss; throws InstabilityError.
  void check_health();

  Diagnostics diagnostics();

  /// Free-surface elevation above the still-water level at every gauge of
  /// the scene, in scene order (NaN at a dry gauge), m.
  /// Collective: every rank calls it and gets every value.
  void gauge_elevations(std::vector<double>& out);
  /// Elevation at any x, m (NaN where dry). Collective.
  double elevation_at(double x);

  bool has_wave_maker() const { return wave_maker_.has_value(); }
  /// The wave maker (eqs. 14-16); only when has_wave_maker().
  const WaveMaker& wave_maker() const { return *wave_maker_; }
  /// Paddle position now (scene position + displacement), m.
  double paddle_position() const { return wave_maker_->position(state_.paddle); }
  /// Where eta_0 is read: eta0_offset_over_dp dp in front of the paddle face
  /// (also where an on_paddle gauge reads).
  double eta0_position() const { return wave_maker_->eta0_position(state_.paddle); }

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
  /// The part of memory_bytes() a process touches: its particles' slots and
  /// the cells; the room reserved for imbalance and halo is not resident
  /// until particles fill it.
  std::size_t resident_bytes() const;
  /// Things the user should know about the set-up (not errors).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  Scene scene_;
  Domain& domain_;
  Threading threading_;
  SimState state_;
  Walls walls_;
  CellList<2> cells_;
  std::unique_ptr<Scheme> scheme_;
  /// Migrate, rebuild the halo, sort into cells, and let the domain follow
  /// the sort.
  void redistribute();
  /// Bring the halo's positions and densities up to date (after a step moved
  /// the owned particles) for the gauges.
  void refresh_positions_halo();
  /// Elevation at x read from this rank's particles where it owns x's cell
  /// column, else 0.
  double local_elevation(double x) const;
  /// Eq. (14): read eta_0, let the wave maker set the paddle velocity, and
  /// put the paddle's wall line where the paddle is.
  void drive_paddle();
  /// The [damping] zone.
  void damp();
  /// The end of settle(): zero the gauges, restart time, step and paddle.
  void end_settling();
  /// v <- factor(i) v for every owned particle i, on the integration
  /// velocities of both schemes (v, and the leap-frog half-step velocity);
  /// a factor of 1 leaves a particle exactly as it was. Serves the damping
  /// zone and the settling phase.
  template <class Factor>
  void relax_velocities(Factor&& factor) {
    auto& ps = state_.particles;
    const long n = static_cast<long>(ps.owned());
    auto vx = ps.v(0), vy = ps.v(1), hx = ps.v_half(0), hy = ps.v_half(1);
    const bool half = ps.in_use(ParticleSet<2>::kVHalf);  // the leap-frog's
#pragma omp parallel for schedule(static) if (threading_ == Threading::openmp)
    for (long li = 0; li < n; ++li) {
      const auto i = static_cast<std::size_t>(li);
      const double f = factor(i);
      vx[i] *= f;
      vy[i] *= f;
      if (half) {
        hx[i] *= f;
        hy[i] *= f;
      }
    }
  }

  double dt_ = 0.0;
  Vec2 box_lo_, box_hi_;
  WendlandC2<2> gauge_kernel_{1.0};
  std::optional<WaveMaker> wave_maker_;
  long paddle_line_ = -1;  // the wall line the wave maker moves
  long lost_since_check_ = 0;
  std::uint64_t first_lost_id_ = std::numeric_limits<std::uint64_t>::max();  // of those, the smallest id
  Vec2 first_lost_at_ = Vec2::Zero();
  bool settling_ = false;
  bool halo_current_ = false;
  static constexpr int kDiagnosticSums = 7;
  std::vector<double> column_sums_;  // cell column x kDiagnosticSums
  std::vector<std::string> warnings_;
};

}  // namespace reefsph
