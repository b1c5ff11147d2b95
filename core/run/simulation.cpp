/// \file simulation.cpp
#include "core/run/simulation.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "core/geometry/lattice.hpp"
#include "core/waves/gauges.hpp"

namespace reefsph {

namespace {
Walls make_walls(const Scene& s) {
  WallLayer layer{s.layer_width(), s.walls.beta, s.fluid.c0};
  return Walls(s.walls.lines, layer);
}
}  // namespace

Simulation::Simulation(const Scene& scene, Domain& domain, Threading threading, SimState* restored)
    : scene_(scene), domain_(domain), threading_(threading), walls_(make_walls(scene)), scheme_(make_scheme(scene)) {
  dt_ = scene_.dt();
  ColumnUse use;
  use.half_step = scheme_->carries_half_step();
  use.lagged_gradient = scene_.scheme.lags_gradient();
  use.scratch = scene_.scheme.shepard_interval > 0;
  use.regularisation = scene_.scheme.regularises();
  use.correction = scene_.scheme.gradient_correction != GradientCorrection::none;
  use.narrow_rates = scene_.scheme.pair_precision == PairPrecision::single;
  // The reference loop is double throughout and reads the gradients as such.
  use.narrow_gradients = use.narrow_rates && scene_.run.loop != PairLoopKind::reference;
  // Where the single-precision loop stages a cell's candidates (the cell
  // lists), masses of rho0 dp^2 are one number, not a column, and the
  // pressure is eq. (10) of the density, worked out as the staging reads
  // it, at no cost a pair; masses that differ (initial-density) are float,
  // as the staging reads them (the images and the gauges read the float:
  // 6e-8 of a mass). The double loops keep both columns in double: reading
  // a uniform mass or working the pressure out inside their vectorised
  // pair loops cost 23% of the improved scheme's speed (perf/speed.md).
  const double m0 = scene_.fluid.rho0 * scene_.particles.dp * scene_.particles.dp;
  use.mass = !use.narrow_gradients || scene_.particles.mass != ParticleMass::rho0;
  use.pressure = !use.narrow_gradients;
  use.narrow_mass = use.narrow_gradients;
  if (restored) {
    state_ = std::move(*restored);
    auto& ps = state_.particles;
    ps.set_uniform_mass(m0);
    ps.set_equation_of_state(scene_.fluid.c0 * scene_.fluid.c0, scene_.fluid.rho0);
    if (!use.mass)
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.mass(i) != m0)
          throw std::runtime_error("the checkpoint's particle " + std::to_string(ps.id()[i]) + " weighs " +
                                   toml_text(Value(ps.mass(i))) +
                                   " kg, not the scene's rho0 dp^2 = " + toml_text(Value(m0)) + " kg");
  } else {
    state_.particles = fill_water(scene_, walls_, &warnings_, use);
  }
  // A checkpoint holds the carried columns its scheme used; the scene a run
  // resumes is the one that wrote it (load_resume_point checks), so a
  // carried column the scheme needs is there.
  if (restored && use.half_step && !state_.particles.in_use(ParticleSet<2>::kVHalf))
    throw std::runtime_error("the checkpoint holds no half-step columns, which the leap-frog needs");
  if (restored && use.lagged_gradient && !state_.particles.in_use(ParticleSet<2>::kGradLag))
    throw std::runtime_error(
        "the checkpoint holds no lagged density gradient, which the leap-frog with Antuono's "
        "diffusion needs");
  state_.particles.use_columns(use);
  if (state_.particles.size() == 0)
    throw InputError(scene_.source + ": water: the [[water]] regions hold no lattice point at dp = " +
                     toml_text(Value(scene_.particles.dp)) + " m");
  // Domain box: explicit, or everything the scene draws plus a margin.
  if (scene_.domain.explicit_box()) {
    box_lo_ = *scene_.domain.min;
    box_hi_ = *scene_.domain.max;
  } else {
    box_lo_ = Vec2::Constant(std::numeric_limits<double>::infinity());
    box_hi_ = -box_lo_;
    if (!walls_.empty()) walls_.bounds(box_lo_, box_hi_);
    for (const auto& w : scene_.water)
      for (const auto& q : w.polygon) {
        box_lo_ = box_lo_.cwiseMin(q);
        box_hi_ = box_hi_.cwiseMax(q);
      }
    const double margin = 2.0 * scheme_->support();
    box_lo_.array() -= margin;
    box_hi_.array() += margin;
  }
  gauge_kernel_ = WendlandC2<2>(scene_.h());
  if (scene_.wave.enabled) {
    const auto& w = scene_.wave;
    paddle_line_ = walls_.find(w.paddle);
    walls_.make_moving(static_cast<std::size_t>(paddle_line_));
    double x0 = std::numeric_limits<double>::infinity();
    for (const auto& q : walls_.lines()[static_cast<std::size_t>(paddle_line_)].points) x0 = std::min(x0, q.x());
    wave_maker_.emplace(w, scene_.fluid.g, scene_.particles.dp, x0);
  }
  const double cell = scheme_->support();  // one cell side per kernel support
  const Vec2 lo = box_lo_ - Vec2::Constant(cell), hi = box_hi_ + Vec2::Constant(cell);
  const auto grid = Grid<2>::cover(lo, hi, cell);
  if (grid.n[0] < domain_.ranks())
    throw InputError(scene_.source + ": particles.dp = " + toml_text(Value(scene_.particles.dp)) + ": the domain is " +
                     std::to_string(grid.n[0]) + " cell columns (one kernel support, " + toml_text(Value(cell)) +
                     " m) wide, too few for " + std::to_string(domain_.ranks()) +
                     " MPI ranks (each needs one); use fewer ranks");
  const std::size_t global_n = state_.particles.size();
  cells_.setup(grid, global_n);
  // Shifting and the wall images look at the walls within one kernel support.
  const bool near = scene_.scheme.shifting != ShiftingKind::none || scene_.walls.model == WallModel::ghosts;
  walls_.bind(cells_, near ? scheme_->support() : 0.0);
  domain_.decompose(grid, state_.particles);
  // Room for growth by imbalance and for a halo of two cell columns.
  const std::size_t local_n = state_.particles.size();
  const std::size_t column_n = 2 * global_n / static_cast<std::size_t>(grid.n[0]) + 64;
  state_.particles.reserve(local_n + local_n / 4 + 2 * column_n + 64);
  cells_.reserve(state_.particles.capacity());
  column_sums_.assign(static_cast<std::size_t>(grid.n[0]) * kDiagnosticSums, 0.0);
  // Sort once so that the initial state is already in cell order.
  redistribute();
#ifdef __GLIBC__
  // The set-up frees megabytes of small blocks (the lattice fill hashes
  // every particle) that glibc keeps in its heap, resident, for reuse; a
  // run then allocates few of them. Handing their pages back lowers the
  // peak by 1.4 to 5.6 MB at 287,714 particles (perf/speed.md).
  malloc_trim(0);
#endif
}

void Simulation::redistribute() {
  domain_.exchange(state_.particles);
  cells_.build(state_.particles, threading_);
  domain_.reordered(cells_.last_permutation());
  halo_current_ = true;
}

void Simulation::refresh_positions_halo() {
  if (halo_current_) return;
  static constexpr std::array<int, 3> fields{ParticleSet<2>::kX, ParticleSet<2>::kX + 1, ParticleSet<2>::kRho};
  domain_.refresh_halo(state_.particles, fields);
  halo_current_ = true;
}

void Simulation::drive_paddle() {
  wave_maker_->drive(state_.paddle, elevation_at(eta0_position()) - state_.eta0_zero, state_.time);
  walls_.move(static_cast<std::size_t>(paddle_line_), Vec2(state_.paddle.x, 0.0));
  walls_.set_velocity(static_cast<std::size_t>(paddle_line_), Vec2(state_.paddle.v, 0.0));
}

double Simulation::local_elevation(double x) const {
  if (!domain_.owns_column(cells_.grid().coord(0, x))) return 0.0;
  return surface_height(state_.particles, cells_, gauge_kernel_, x) - scene_.gauges.still_level;
}

double Simulation::elevation_at(double x) {
  refresh_positions_halo();
  return domain_.sum(local_elevation(x));
}

void Simulation::gauge_elevations(std::vector<double>& out) {
  refresh_positions_halo();
  const auto& points = scene_.gauges.points;
  out.resize(points.size());
  // Each gauge is read by the rank that owns its cell column (it holds the
  // columns on either side as owned or halo), the others add 0.
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = local_elevation(points[i].on_paddle && has_wave_maker() ? eta0_position() : points[i].x);
  domain_.sum(out);
  for (std::size_t i = 0; i < out.size() && i < state_.gauge_zero.size(); ++i) out[i] -= state_.gauge_zero[i];
}

void Simulation::end_settling() {
  if (scene_.settle.zero_gauges) {
    state_.gauge_zero.assign(scene_.gauges.points.size(), 0.0);
    std::vector<double> eta;
    gauge_elevations(eta);
    for (std::size_t i = 0; i < eta.size(); ++i) state_.gauge_zero[i] = std::isfinite(eta[i]) ? eta[i] : 0.0;
    if (has_wave_maker()) {
      const double e = elevation_at(eta0_position());
      state_.eta0_zero = std::isfinite(e) ? e : 0.0;
    }
  }
  state_.time = 0.0;
  state_.step = 0;
  state_.paddle = PaddleState{};
}

void Simulation::damp() {
  // v <- v / (1 + dt lambda(x)), lambda = rate ((x - x0)/(x1 - x0))^2 capped
  // at rate: unconditionally stable, and smooth at the zone's start so the
  // zone itself reflects little.
  const auto& d = scene_.damping;
  const double inv_len = 1.0 / (d.x_end - d.x_start);
  const auto x = state_.particles.x(0);
  relax_velocities([&](std::size_t i) {
    if (x[i] <= d.x_start) return 1.0;
    const double s = std::min(1.0, (x[i] - d.x_start) * inv_len);
    return 1.0 / (1.0 + dt_ * d.rate * s * s);
  });
}

void Simulation::step() {
  const long every = scene_.parallel.rebalance_interval;
  if (every > 0 && state_.step > 0 && state_.step % every == 0) domain_.rebalance(state_.particles, state_.step);
  redistribute();
  if (wave_maker_ && !settling_) drive_paddle();
  StepContext ctx{state_,
                  cells_,
                  walls_,
                  domain_,
                  scene_,
                  threading_,
                  scene_.run.loop == PairLoopKind::reference,
                  dt_,
                  Vec2(0.0, -scene_.fluid.g)};
  scheme_->step(ctx);
  if (scene_.damping.enabled) damp();
  if (wave_maker_ && !settling_) WaveMaker::advance(state_.paddle, dt_);
  halo_current_ = false;  // owned particles moved
  state_.time += dt_;
  ++state_.step;
  lost_since_check_ += ctx.lost;
  if (ctx.lost > 0 && ctx.lost_id < first_lost_id_) {
    first_lost_id_ = ctx.lost_id;
    first_lost_at_ = ctx.lost_at;
  }
  if (lost_since_check_ > 0 || state_.step % scene_.limits.check_interval == 0) check_health();
}

void Simulation::check_health() {
  const auto& ps = state_.particles;
  const double rho0 = scene_.fluid.rho0, c0 = scene_.fluid.c0;
  const double vmax = scene_.limits.max_speed_over_c0 * c0;
  std::ostringstream why;
  long bad = 0;
  const auto id = ps.id();
  for (std::size_t i = 0; i < ps.owned() && bad == 0; ++i) {
    const double x = ps.x(0)[i], y = ps.x(1)[i], u = ps.v(0)[i], w = ps.v(1)[i], r = ps.rho()[i];
    const bool finite =
        std::isfinite(x) && std::isfinite(y) && std::isfinite(u) && std::isfinite(w) && std::isfinite(r);
    const bool dense = finite && std::abs(r - rho0) / rho0 > scene_.limits.max_density_error;
    const bool fast = finite && u * u + w * w > vmax * vmax;
    const bool out = finite && (x < box_lo_.x() || y < box_lo_.y() || x > box_hi_.x() || y > box_hi_.y());
    if (finite && !dense && !fast && !out) continue;
    ++bad;
    // Only the first offender is described.
    if (!finite) {
      // Which quantities, and where the particle is (as far as is known).
      const char* names[] = {"x", "y", "u", "v", "density"};
      const double values[] = {x, y, u, w, r};
      why << "particle " << id[i] << " has a non-finite";
      for (int k = 0, said = 0; k < 5; ++k)
        if (!std::isfinite(values[k])) why << (said++ ? ", " : " ") << names[k] << " = " << values[k];
      why << " at (" << x << ", " << y << ") m";
    } else if (dense)
      why << "particle " << id[i] << " at (" << x << ", " << y << ") m: density " << r
          << " kg/m^3 is off rho0 by more than limits.max_density_error = " << scene_.limits.max_density_error;
    else if (fast)
      why << "particle " << id[i] << " at (" << x << ", " << y << ") m: speed " << std::hypot(u, w)
          << " m/s exceeds limits.max_speed_over_c0 * c0 = " << vmax << " m/s";
    else
      why << "particle " << id[i] << " left the domain box at (" << x << ", " << y << ") m";
  }
  if (bad == 0 && lost_since_check_ > 0)
    why << "particle " << first_lost_id_ << " at (" << first_lost_at_.x() << ", " << first_lost_at_.y()
        << ") m went more than the layer width through a wall (" << lost_since_check_ << " particle(s) in all)";
  const long global_bad = domain_.sum(bad + lost_since_check_);
  lost_since_check_ = 0;
  first_lost_id_ = std::numeric_limits<std::uint64_t>::max();
  if (global_bad > 0) {
    std::ostringstream msg;
    msg << "instability at step " << state_.step << ", t = " << state_.time << " s: " << domain_.first_text(why.str());
    throw InstabilityError(msg.str());
  }
}

Diagnostics Simulation::diagnostics() {
  const auto& ps = state_.particles;
  const double rho0 = scene_.fluid.rho0, c2 = scene_.fluid.c0 * scene_.fluid.c0, g = scene_.fluid.g;
  Diagnostics d;
  d.time = state_.time;
  d.step = state_.step;
  // Sums by cell column: each column's particles are added in storage order
  // (cell, then id: the same on every decomposition), the columns then in
  // column order, so the totals are the same bits on any rank count.
  std::fill(column_sums_.begin(), column_sums_.end(), 0.0);
  double vmax = 0, derr = 0;
  const auto& grid = cells_.grid();
  for (std::size_t r = 0; r < cells_.cells(); ++r) {
    if (cells_.begin(r) == cells_.end(r)) continue;
    double* acc = column_sums_.data() + static_cast<std::size_t>(cells_.cell_coords(r)[0]) * kDiagnosticSums;
    for (auto i = cells_.begin(r); i < cells_.end(r); ++i) {
      const double m = ps.mass(i), u = ps.v(0)[i], w = ps.v(1)[i], rho = ps.rho()[i];
      acc[0] += m;
      acc[1] += m * u;
      acc[2] += m * w;
      acc[3] += 0.5 * m * (u * u + w * w);
      acc[4] += m * g * ps.x(1)[i];
      acc[5] += m * c2 * (std::log(rho / rho0) + rho0 / rho - 1.0);
      if (!walls_.empty()) acc[6] += m * walls_.contact_all(Vec2(ps.x(0)[i], ps.x(1)[i])).energy;
      vmax = std::max(vmax, std::hypot(u, w));
      derr = std::max(derr, std::abs(rho - rho0) / rho0);
    }
  }
  domain_.sum(column_sums_);
  double total[kDiagnosticSums] = {};
  for (int c = 0; c < grid.n[0]; ++c)
    for (int k = 0; k < kDiagnosticSums; ++k)
      total[k] += column_sums_[static_cast<std::size_t>(c) * kDiagnosticSums + k];
  d.mass = total[0];
  d.momentum = Vec2(total[1], total[2]);
  d.kinetic_energy = total[3];
  d.potential_energy = total[4];
  d.internal_energy = total[5];
  d.wall_energy = total[6];
  d.max_speed = domain_.max(vmax);
  d.max_density_error = domain_.max(derr);
  return d;
}

std::size_t Simulation::global_particles() {
  return static_cast<std::size_t>(domain_.sum(static_cast<long>(state_.particles.owned())));
}

namespace {
// The columns, the id, and the cell sort's cell and permutation; a cell's
// four indices (Morton ranks both ways, its owned and halo starts).
std::size_t slot_bytes(const ParticleSet<2>& ps) {
  return ps.column_bytes() + sizeof(ParticleId) + 2 * sizeof(std::uint32_t);
}
constexpr std::size_t kCellBytes = 4 * sizeof(std::uint32_t);
}  // namespace

std::size_t Simulation::memory_bytes() const {
  return state_.particles.capacity() * slot_bytes(state_.particles) + cells_.cells() * kCellBytes;
}

std::size_t Simulation::resident_bytes() const {
  return state_.particles.size() * slot_bytes(state_.particles) + cells_.cells() * kCellBytes;
}

}  // namespace reefsph
