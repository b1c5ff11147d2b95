/// \file scene.hpp
/// Scene parameters: one struct per module, each read from its own TOML
/// section with its required and defaulted keys (docs/scenes.md).
#pragma once

#include <string>
#include <vector>

#include "core/scene/config.hpp"
#include "core/geometry/vec.hpp"
#include "core/geometry/walls.hpp"

namespace reefsph {

/// [time]
struct TimeParams {
  double end = 0.0;        // simulated time, s (required)
  double dt_factor = 0.1;  // eq. (11): dt = dt_factor * min(h/c0, sqrt(h/g))
  static TimeParams read(Section s);
};

/// [output]
struct OutputParams {
  double snapshot_interval = 0.0;     // s; 0 writes only the first and last state
  double diagnostics_interval = 0.0;  // s; 0 = every step
  static OutputParams read(Section s, double end_time);
};

/// [fluid]
struct FluidParams {
  double rho0 = 1000.0;  // reference density, kg/m^3
  double c0 = 50.0;      // numerical speed of sound, m/s
  double g = 9.81;       // gravity, m/s^2, acting along -y
  static FluidParams read(Section s);
};

/// [particles]
struct ParticleParams {
  double dp = 0.0;                         // lattice spacing, m (required)
  double h_over_dp = 1.25;                 // h = h_over_dp * dp (paper: 2h = 6.25 mm at dp = 2.5 mm)
  double min_wall_distance_over_dp = 0.5;  // lattice points closer to a wall are dropped...
  bool fill_wall_gaps = true;              // ...or moved out to that distance where there is room
  static ParticleParams read(Section s);
};

/// [scheme]
struct SchemeParams {
  std::string name = "improved";            // "improved" | "conventional"
  long shepard_interval = 20;               // steps between Shepard smoothings; 0 = off
  std::string shepard_correction = "none";  // "none" (eq. 12) | "hydrostatic"
  double beta_av = 0.1;                     // artificial viscosity beta_av, eq. (5)-(7)
  double eta2_over_h2 = 0.01;               // softening eta^2 / h^2, eq. (6), (8)
  double viscosity = 1.0e-3;                // dynamic viscosity mu, Pa s, eq. (8) (conventional)
  double xi = 4.96333;                      // Cleary's xi, eq. (8) (conventional)
  std::string density_diffusion = "none";   // "none" | "fourtakas"
  double diffusion_delta = 0.1;             // delta of the density diffusion term
  static SchemeParams read(Section s);
};

/// [walls]
struct WallParams {
  double layer_width_over_dp = 0.5;  // d / dp, eq. (13)
  double beta = 1.0;                 // beta, eq. (13)
  std::vector<Polyline> lines;       // [[walls.line]]
  static WallParams read(Section s);
};

/// [[water]]
struct WaterRegion {
  std::string name;
  std::vector<Vec2> polygon;  // m
  double surface = 0.0;       // still-water level for the initial hydrostatic pressure, m
  static WaterRegion read(Section s);
};

/// [domain]
struct DomainParams {
  bool explicit_box = false;
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();  // m; particles leaving it are lost
  static DomainParams read(Section s);
};

/// [limits]: what counts as an instability (exit code 3).
struct LimitParams {
  double max_density_error = 0.2;  // |rho - rho0|/rho0
  double max_speed_over_c0 = 1.0;  // |v| / c0
  long check_interval = 10;        // steps between checks
  static LimitParams read(Section s);
};

/// [wave]: the absorbing piston wave maker of eqs. (14)-(16). Absent = no
/// wave maker.
struct WaveParams {
  bool enabled = false;
  std::string case_name;        // "A1".."A4" (Table 1) or "custom"
  double height = 0.0;          // target wave height H, m
  double period = 0.0;          // T, s
  double depth = 0.0;           // still-water depth at the paddle, m
  std::string paddle;           // name of the [[walls.line]] that moves
  double ramp_periods = 2.0;    // target ramped in over this many periods
  double drift_periods = 10.0;  // paddle drift restoring time, in periods; 0 = off
  double eta0_offset_over_dp =
      3.0;                // eta_0 is read this far in front of the paddle (clear of the kernel cut at its face)
  bool absorbing = true;  // eq. (14) with 2 eta_D - eta_0; false: eta_D alone
  static WaveParams read(Section s);
};

/// [damping]: a zone where velocities relax to zero, to absorb waves
/// (not in the paper). Absent = none.
struct DampingParams {
  bool enabled = false;
  double x_start = 0.0, x_end = 0.0;  // m; the rate grows as ((x - x_start)/(x_end - x_start))^2
  double rate = 0.0;                  // 1/s at x_end and beyond
  static DampingParams read(Section s);
};

/// [settle]: let the initial lattice come to rest before t = 0.
struct SettleParams {
  bool enabled = false;
  double time = 0.0;        // s of settling, with the paddle held still
  double rate = 0.0;        // 1/s: velocities relaxed as v <- v / (1 + dt rate) everywhere
  bool zero_gauges = true;  // then read every gauge (and eta_0) as still water
  static SettleParams read(Section s);
};

/// [gauges]
struct GaugePoint {
  std::string name;        // column name in gauges.csv
  double x = 0.0;          // m, scene position
  bool on_paddle = false;  // moves with the paddle: reads where eta_0 is read
};

struct GaugeParams {
  double interval = 0.0;                     // s between rows of gauges.csv (and paddle.csv)
  double still_level = 0.0;                  // still-water level, m (default: first water region's surface)
  std::vector<GaugePoint> points;            // [[gauges.point]] in order, then the array
  std::vector<std::string> reflection_pair;  // two gauge names for the two-gauge reflection analysis
  static GaugeParams read(Section s, double default_interval, double default_level, bool has_wave_maker);
};

/// [run]
struct RunParams {
  std::string loop = "cells";  // "cells" (production) | "reference" (all pairs)
  static RunParams read(Section s);
};

/// [parallel]: the slab decomposition (used when run under mpirun).
struct ParallelParams {
  long rebalance_interval = 100;      // steps between load-balance checks; 0 = never
  double rebalance_tolerance = 1.03;  // move slab boundaries when max/mean owned particles exceeds this
  std::string initial = "balanced";   // first slabs: "balanced" (equal particles) | "equal-width" (equal columns)
  std::string balance = "particles";  // what rebalancing equalises: "particles" | "time" (measured compute time)
  static ParallelParams read(Section s);
};

struct Scene {
  std::string name;
  std::string description;
  std::string source;  // file path or builtin:NAME
  TimeParams time;
  OutputParams output;
  FluidParams fluid;
  ParticleParams particles;
  SchemeParams scheme;
  WallParams walls;
  std::vector<WaterRegion> water;
  DomainParams domain;
  LimitParams limits;
  WaveParams wave;
  DampingParams damping;
  SettleParams settle;
  GaugeParams gauges;
  RunParams run;
  ParallelParams parallel;

  double h() const { return particles.h_over_dp * particles.dp; }
  double layer_width() const { return walls.layer_width_over_dp * particles.dp; }
  /// Eq. (11).
  double dt() const;
  long steps() const;
};

/// Read and validate every module; unknown keys are errors.
Scene read_scene(Config& cfg);

/// A built-in scene's TOML text, or empty when there is none of that name.
struct BuiltinScene {
  const char* name;
  const char* summary;
  const char* toml;
};
const std::vector<BuiltinScene>& builtin_scenes();
const BuiltinScene* find_builtin(const std::string& name);

/// Open SCENE: a built-in name or a TOML path; apply --set overrides.
Config open_scene(const std::string& scene, const std::vector<std::string>& overrides);

}  // namespace reefsph
