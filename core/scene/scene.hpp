/// \file scene.hpp
/// Scene parameters: one struct per section of the scene file. Each struct's
/// keys() table (scene.cpp) declares its keys once (keys.hpp), and that
/// table reads, validates, reports and documents them (docs/scenes.md).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/vec.hpp"
#include "core/geometry/walls.hpp"
#include "core/scene/config.hpp"
#include "core/scene/keys.hpp"

namespace reefsph {

// Each section struct below holds its resolved keys; its table of keys
// (keys(), in scene.cpp) declares each one once: default, range, unit, help.

/// [time]
struct TimeParams {
  double end = 0.0;             // simulated time, s
  double dt_factor = 0.0;       // eq. (11): dt = dt_factor * min(h/c0, sqrt(h/g))
  bool dt_factor_auto = false;  // dt_factor = "auto": the scheme's (dt_factor_basis says why)
  std::string dt_factor_basis;  // empty unless dt_factor_auto
  static const std::vector<Key<TimeParams>>& keys();
};

/// [output]
struct OutputParams {
  double snapshot_interval = 0.0;         // s; 0 writes only the first and last state
  double diagnostics_interval = 0.0;      // s; 0 = every step
  double checkpoint_interval = 0.0;       // simulated s between checkpoints; 0: none by simulated time
  double checkpoint_wall_interval = 0.0;  // wall-clock s between checkpoints; 0: none by the clock
  static const std::vector<Key<OutputParams>>& keys();
};

/// [fluid]
struct FluidParams {
  double rho0 = 0.0;     // reference density, kg/m^3
  double c0 = 0.0;       // numerical speed of sound, m/s
  bool c0_auto = false;  // c0 = "auto": derived from the scene (c0_basis says how)
  std::string c0_basis;  // empty unless c0_auto
  double g = 0.0;        // gravity, m/s^2, acting along -y
  static const std::vector<Key<FluidParams>>& keys();
};

/// particles.mass: what each particle of the lattice weighs.
enum class ParticleMass { rho0, initial_density };

template <>
struct Choices<ParticleMass> {
  static constexpr std::array list{
      Choice<ParticleMass>{ParticleMass::rho0, "rho0",
                           "m = rho0 dp^2 for every particle (the paper's reading): a particle compressed by the "
                           "initial pressure has the volume m / rho < dp^2 while it stands on the lattice."},
      Choice<ParticleMass>{ParticleMass::initial_density, "initial-density",
                           "m = rho dp^2 with rho the particle's initial hydrostatic density: the volumes m / rho "
                           "are the lattice's dp^2 everywhere, so the kernel sums read the still water's pressure "
                           "gradient without a bias of the order of the compression g D / c0^2 (not in the "
                           "paper)."}};
};

/// [particles]
struct ParticleParams {
  double dp = 0.0;                         // lattice spacing, m
  double h_over_dp = 0.0;                  // h = h_over_dp * dp
  double min_wall_distance_over_dp = 0.0;  // lattice points closer to a wall are dropped...
  bool fill_wall_gaps = false;             // ...or moved out to that distance where there is room
  ParticleMass mass = ParticleMass::rho0;  // what each particle weighs
  static const std::vector<Key<ParticleParams>>& keys();
};

/// scheme.name: the paper's two schemes and the wave scheme built on the
/// improved one (core/physics/scheme.hpp).
enum class SchemeKind { improved, conventional, delta_plus };
/// scheme.integrator (core/physics/integrators.hpp)
enum class IntegratorKind { symplectic_euler, leap_frog };
/// scheme.shepard_correction
enum class ShepardCorrection { none, hydrostatic };
/// scheme.density_diffusion
enum class DiffusionKind { none, fourtakas, molteni, antuono };
/// scheme.shifting (core/physics/regularise.hpp)
enum class ShiftingKind { none, lind, delta_plus };
/// scheme.gradient_correction (core/physics/regularise.hpp)
enum class GradientCorrection { none, all, surface };
/// scheme.pair_precision (core/physics/pair_loop_single.hpp)
enum class PairPrecision { double_, single };

template <>
struct Choices<SchemeKind> {
  static constexpr std::array list{
      Choice<SchemeKind>{SchemeKind::improved, "improved",
                         "Wendland C2 kernel (3), momentum (5), symplectic Euler (the paper's method)."},
      Choice<SchemeKind>{SchemeKind::conventional, "conventional",
                         "cubic spline (4), momentum (7) with laminar viscosity (8), leap-frog (its baseline)."},
      Choice<SchemeKind>{SchemeKind::delta_plus, "delta-plus",
                         "the improved scheme without Shepard smoothing, with delta-SPH density diffusion "
                         "(Antuono et al. 2010) and Fickian particle shifting (Lind et al. 2012) by default, "
                         "as in delta-plus SPH (Sun et al. 2017); not in the paper."}};
};
template <>
struct Choices<IntegratorKind> {
  static constexpr std::array list{
      Choice<IntegratorKind>{IntegratorKind::symplectic_euler, "symplectic-euler",
                             "the paper's sec. 2.2: forces at r^n, the velocity kick, then continuity with the "
                             "new velocities, two pair passes a step (the second replays the first's recorded "
                             "pairs)."},
      Choice<IntegratorKind>{IntegratorKind::leap_frog, "leap-frog",
                             "one pair pass a step for forces and continuity together, half-step velocity and "
                             "density carried (SPHysics' leap-frog, the conventional scheme's): no pairs are "
                             "recorded. Not in the paper with \"improved\" (an option there) or \"delta-plus\" "
                             "(its default: the same waves as symplectic Euler for 1.2 to 1.3 times fewer "
                             "seconds, perf/speed.md): Antuono's diffusion then reads the neighbours' density "
                             "gradients of the step before (carried with the particles), and the gradient "
                             "correction, which needs a pass before the one that uses it, is not available. Its "
                             "stable step is about half symplectic Euler's in the dam break (perf/accuracy)."}};
};
template <>
struct Choices<ShepardCorrection> {
  static constexpr std::array list{
      Choice<ShepardCorrection>{ShepardCorrection::none, "none", "eq. (12) as printed."},
      Choice<ShepardCorrection>{ShepardCorrection::hydrostatic, "hydrostatic",
                                "the neighbours' densities are carried to the particle's depth along the "
                                "hydrostatic profile before averaging (removes the filter's bias at the bed and "
                                "the free surface; not in the paper)."}};
};
template <>
struct Choices<DiffusionKind> {
  static constexpr std::array list{
      Choice<DiffusionKind>{DiffusionKind::none, "none", "continuity (9) alone."},
      Choice<DiffusionKind>{DiffusionKind::fourtakas, "fourtakas",
                            "adds density diffusion with the hydrostatic part removed (Fourtakas et al. 2019) to "
                            "eq. (9); not in the paper."},
      Choice<DiffusionKind>{DiffusionKind::molteni, "molteni",
                            "adds the delta-SPH diffusion of Molteni & Colagrossi (2009), 2 (rho_b - rho_a) "
                            "r_ba / r^2; not in the paper."},
      Choice<DiffusionKind>{DiffusionKind::antuono, "antuono",
                            "the delta-SPH diffusion with the renormalised density gradient of Antuono et al. "
                            "(2010), zero on any linear density field (hydrostatics, cut kernels); not in the "
                            "paper."}};
};
template <>
struct Choices<ShiftingKind> {
  static constexpr std::array list{
      Choice<ShiftingKind>{ShiftingKind::none, "none", "particles move with the flow (the paper)."},
      Choice<ShiftingKind>{ShiftingKind::lind, "lind",
                           "Fickian shifting down the concentration gradient, dr = -A h |v_a| dt grad C_a "
                           "(Lind et al. 2012, with Skillen et al.'s coefficient)."},
      Choice<ShiftingKind>{ShiftingKind::delta_plus, "delta-plus",
                           "Lind's shift plus Sun et al.'s (2017) anti-clustering term, dr = -A h |v_a| dt sum "
                           "[1 + 0.2 (W_ab/W(dp))^4] grad W_ab V_b (with the particle's own speed for their Ma). "
                           "In the H/dp = 8 standing wave with the repulsive walls it lowered the water level by "
                           "3 dp in four periods (perf/README.md)."}};
};

template <>
struct Choices<GradientCorrection> {
  static constexpr std::array list{
      Choice<GradientCorrection>{GradientCorrection::none, "none", "the kernel gradient as it is (the paper)."},
      Choice<GradientCorrection>{GradientCorrection::all, "all",
                                 "every particle's pressure and velocity-divergence sums use the renormalised "
                                 "kernel gradient (Bonet & Lok 1999), the pair's mean, blended towards the plain "
                                 "one where the kernel is cut (core/physics/regularise.hpp)."},
      Choice<GradientCorrection>{GradientCorrection::surface, "surface",
                                 "the same, only for particles less than `gradient_correction_depth` below the "
                                 "still-water level, where a wave's motion is (Schulze et al. 2025); the rest "
                                 "use the plain gradient (the correction pass still visits every particle, so "
                                 "here it costs what \"all\" does)."}};
};

template <>
struct Choices<PairPrecision> {
  static constexpr std::array list{
      Choice<PairPrecision>{PairPrecision::double_, "double", "every pair's terms in double precision."},
      Choice<PairPrecision>{PairPrecision::single, "single",
                            "the pair pass's terms in single precision, eight pairs to a vector (double: four): each "
                            "cell's neighbours staged in float, positions relative to the cell; the sums, the state, "
                            "the integration, the wall images and Shepard's filter in double, the step's rates, "
                            "shift, density gradients and masses stored in float, the pressure worked out from the "
                            "density (48 bytes a particle less). A share is rounded to about 1e-6 of itself (1e-5 "
                            "where it takes a difference of two densities); results stay the same at any ranks and "
                            "threads but differ from double's in the last digits. The leap-frog's one pass only; 1.5 "
                            "to 1.6 times double's particle-steps per second on the reef tank at the paper's dp "
                            "(perf/speed.md); the waves within the scatter of like runs (perf/accuracy/README.md)."}};
};

/// [scheme]
struct SchemeParams {
  SchemeKind name = SchemeKind::improved;
  IntegratorKind integrator = IntegratorKind::symplectic_euler;
  long shepard_interval = 0;  // steps between Shepard smoothings, eq. (12); 0 = off
  ShepardCorrection shepard_correction = ShepardCorrection::none;
  double beta_av = 0.0;       // artificial viscosity beta_av, eq. (5)-(7)
  double eta2_over_h2 = 0.0;  // softening eta^2 / h^2, eq. (6), (8)
  double viscosity = 0.0;     // dynamic viscosity mu, Pa s, eq. (8) (conventional)
  double xi = 0.0;            // Cleary's xi, eq. (8) (conventional)
  DiffusionKind density_diffusion = DiffusionKind::none;
  double diffusion_delta = 0.0;  // delta of the density diffusion term
  ShiftingKind shifting = ShiftingKind::none;
  double shifting_coefficient = 0.0;     // A of the shift dr = -A h U dt ...
  double shifting_surface_lambda = 0.0;  // below this lambda a particle shifts only along the free surface
  double shifting_max_over_dp = 0.0;     // cap of one step's shift, in dp
  GradientCorrection gradient_correction = GradientCorrection::none;
  double gradient_correction_depth = 0.0;  // m below the still-water level corrected by "surface"
  PairPrecision pair_precision = PairPrecision::double_;
  /// Whether the step's passes replay recorded pairs (symplectic Euler's
  /// continuity pass, neighbour_list.hpp).
  bool records_pairs() const { return integrator == IntegratorKind::symplectic_euler; }
  /// Whether Antuono's diffusion reads the density gradients of the step
  /// before (the leap-frog's one pass; ParticleSet::kGradLag).
  bool lags_gradient() const {
    return integrator == IntegratorKind::leap_frog && density_diffusion == DiffusionKind::antuono;
  }
  /// Whether the step needs the renormalisation pass (regularise.hpp).
  bool regularises() const { return shifting != ShiftingKind::none || density_diffusion == DiffusionKind::antuono; }
  static const std::vector<Key<SchemeParams>>& keys();
};

/// [walls]
/// walls.model
enum class WallModel { layer, ghosts };

template <>
struct Choices<WallModel> {
  static constexpr std::array list{
      Choice<WallModel>{WallModel::layer, "layer", "the repulsive layer of eq. (13) alone (the paper)."},
      Choice<WallModel>{WallModel::ghosts, "ghosts",
                        "the layer, and the part of each particle's kernel cut off by a wall filled with mirror "
                        "images of its neighbours, at hydrostatically extrapolated pressure and mirrored velocity "
                        "(free slip; the extrapolation of Adami, Hu & Adams 2012); not in the paper."}};
};

struct WallParams {
  WallModel model = WallModel::layer;
  double layer_width_over_dp = 0.0;  // d / dp, eq. (13)
  double beta = 0.0;                 // beta, eq. (13)
  std::vector<Polyline> lines;       // [[walls.line]]
  static const std::vector<Key<WallParams>>& keys();
  static const std::vector<Key<Polyline>>& line_keys();
};

/// water.pressure: where the initial hydrostatic pressure is measured from.
enum class InitialPressure { local, still_level };

template <>
struct Choices<InitialPressure> {
  static constexpr std::array list{
      Choice<InitialPressure>{InitialPressure::local, "local",
                              "p = rho0 g (top - y) with `top` the region's boundary directly above the particle: "
                              "zero on the free surface wherever it starts, also when it does not start flat (a "
                              "standing wave released from rest)."},
      Choice<InitialPressure>{InitialPressure::still_level, "still-level",
                              "p = rho0 g (surface - y) from the `surface` key, whatever the region's shape."}};
};

/// [[water]]
struct WaterRegion {
  std::string name;
  std::vector<Vec2> polygon;  // m
  double surface = 0.0;       // still-water level, m (gauges' zero; the initial pressure with still-level)
  InitialPressure pressure = InitialPressure::local;
  static const std::vector<Key<WaterRegion>>& keys();
};

/// [domain]
struct DomainParams {
  std::optional<Vec2> min, max;  // m; particles leaving the box are lost
  bool explicit_box() const { return min.has_value(); }
  static const std::vector<Key<DomainParams>>& keys();
};

/// [limits]: what counts as an instability (exit code 3).
struct LimitParams {
  double max_density_error = 0.0;  // |rho - rho0|/rho0
  double max_speed_over_c0 = 0.0;  // |v| / c0
  long check_interval = 0;         // steps between checks
  static const std::vector<Key<LimitParams>>& keys();
};

/// wave.case: the paper's Table 1, or a wave of the scene's own.
enum class WaveCase { A1, A2, A3, A4, custom };

template <>
struct Choices<WaveCase> {
  static constexpr std::array list{
      Choice<WaveCase>{WaveCase::A1, "A1", "H = 0.02 m, T = 1.5 s."},
      Choice<WaveCase>{WaveCase::A2, "A2", "H = 0.03 m, T = 2.0 s."},
      Choice<WaveCase>{WaveCase::A3, "A3", "H = 0.04 m, T = 1.5 s."},
      Choice<WaveCase>{WaveCase::A4, "A4", "H = 0.06 m, T = 2.0 s."},
      Choice<WaveCase>{WaveCase::custom, "custom", "`height` and `period` of the scene's own."}};
};

/// wave.generation: the paddle motion's order in the wave steepness.
enum class WaveGeneration { first_order, second_order };

template <>
struct Choices<WaveGeneration> {
  static constexpr std::array list{
      Choice<WaveGeneration>{WaveGeneration::first_order, "first-order", "eq. (14) as printed: the linear piston law."},
      Choice<WaveGeneration>{WaveGeneration::second_order, "second-order",
                             "eq. (14) with Madsen's (1971) second-order paddle motion added, which cancels the "
                             "free second harmonic a linear paddle sheds beside the wave's own bound one (Stokes' "
                             "second order), and that bound harmonic added to the target eta_D so that the "
                             "absorption leaves it alone. Not the paper's."}};
};

/// [wave]: the absorbing piston wave maker of eqs. (14)-(16). Absent = no
/// wave maker.
struct WaveParams {
  bool enabled = false;
  WaveCase wave_case = WaveCase::custom;
  double height = 0.0;               // target wave height H, m
  double period = 0.0;               // T, s
  double depth = 0.0;                // still-water depth at the paddle, m
  std::string paddle;                // name of the [[walls.line]] that moves
  double ramp_periods = 0.0;         // target ramped in over this many periods
  double drift_periods = 0.0;        // paddle drift restoring time, in periods; 0 = off
  double eta0_offset_over_dp = 0.0;  // eta_0 is read this far in front of the paddle
  bool absorbing = true;             // eq. (14) with 2 eta_D - eta_0; false: eta_D alone
  WaveGeneration generation = WaveGeneration::first_order;
  static const std::vector<Key<WaveParams>>& keys();
};

/// [damping]: a zone where velocities relax to zero, to absorb waves
/// (not in the paper). Absent = none.
struct DampingParams {
  bool enabled = false;
  double x_start = 0.0, x_end = 0.0;  // m; the rate grows as ((x - x_start)/(x_end - x_start))^2
  double rate = 0.0;                  // 1/s at x_end and beyond
  static const std::vector<Key<DampingParams>>& keys();
};

/// [settle]: let the initial lattice come to rest before t = 0.
struct SettleParams {
  bool enabled = false;
  double time = 0.0;        // s of settling, with the paddle held still
  double rate = 0.0;        // 1/s: velocities relaxed as v <- v / (1 + dt rate) everywhere
  bool zero_gauges = true;  // then read every gauge (and eta_0) as still water
  static const std::vector<Key<SettleParams>>& keys();
};

/// [[gauges.point]]
struct GaugePoint {
  std::string name;        // column name in gauges.csv
  double x = 0.0;          // m, scene position
  bool on_paddle = false;  // moves with the paddle: reads where eta_0 is read
  static const std::vector<Key<GaugePoint>>& keys();
};

/// [gauges]
struct GaugeParams {
  double interval = 0.0;                     // s between rows of gauges.csv (and paddle.csv)
  double still_level = 0.0;                  // still-water level, m
  double array_spacing = 0.0;                // m; 0 = no array
  double array_from = 0.0, array_to = 0.0;   // m, extent of the array
  std::vector<std::string> reflection_pair;  // two gauge names for the two-gauge reflection analysis
  double reflection_span = 0.0;              // m: least-squares separation around the pair's first gauge; 0 = off
  std::vector<GaugePoint> points;            // [[gauges.point]] in order, then the array
  static const std::vector<Key<GaugeParams>>& keys();
};

/// run.loop
enum class PairLoopKind { cells, reference };

template <>
struct Choices<PairLoopKind> {
  static constexpr std::array list{
      Choice<PairLoopKind>{PairLoopKind::cells, "cells", "the production cell-list loop."},
      Choice<PairLoopKind>{PairLoopKind::reference, "reference",
                           "the plain all-pairs loop (O(N^2), for testing; it sums in storage order, so under "
                           "mpirun it is not bitwise equal across rank counts, only to rounding)."}};
};

/// [run]
struct RunParams {
  PairLoopKind loop = PairLoopKind::cells;
  static const std::vector<Key<RunParams>>& keys();
};

/// parallel.initial
enum class InitialSlabs { balanced, equal_width };
/// parallel.balance
enum class BalanceBy { particles, time };

template <>
struct Choices<InitialSlabs> {
  static constexpr std::array list{
      Choice<InitialSlabs>{InitialSlabs::balanced, "balanced",
                           "the split of the initial particles with the smallest maximum."},
      Choice<InitialSlabs>{InitialSlabs::equal_width, "equal-width",
                           "equal numbers of columns, blind to the particles (to exercise the balancer)."}};
};
template <>
struct Choices<BalanceBy> {
  static constexpr std::array list{
      Choice<BalanceBy>{BalanceBy::particles, "particles",
                        "owned particles per rank (the same boundaries on every run)."},
      Choice<BalanceBy>{BalanceBy::time, "time",
                        "each column costs its particles times its rank's measured compute seconds per particle "
                        "since the last check, and the tolerance applies to the compute-time imbalance "
                        "(boundaries then depend on the machine's timings, the results do not)."}};
};

/// [parallel]: the slab decomposition (used when run under mpirun).
struct ParallelParams {
  long rebalance_interval = 0;       // steps between load-balance checks; 0 = never
  double rebalance_tolerance = 0.0;  // move slab boundaries when max/mean exceeds this
  InitialSlabs initial = InitialSlabs::balanced;
  BalanceBy balance = BalanceBy::particles;
  static const std::vector<Key<ParallelParams>>& keys();
};

struct Scene {
  std::string name;
  std::string description;
  std::string source;  // file path or builtin:NAME
  /// [scene]: name and description.
  static const std::vector<Key<Scene>>& keys();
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
  /// Steps of the run proper: the fewest that cover time.end.
  long steps() const;
  /// Steps of the [settle] phase: the nearest whole number to settle.time /
  /// dt (it ends before t = 0 and needs no exact end); 0 without [settle].
  long settle_steps() const;
};

/// Read and validate every module; unknown keys are errors.
Scene read_scene(Config& cfg);
/// The checks read_scene makes once every section is read (validate.cpp):
/// geometry, and a run's size against the machine; InputError on failure.
void validate_scene(const Scene& sc, Section& root);
/// [gauges] with its [[gauges.point]] tables, then the array (gauge_keys.cpp).
void read_gauges(Section s, GaugeParams& p, bool has_wave_maker);
/// The gauges of gauges.reflection_span, as indices into p.points: every
/// gauge not on the paddle within the span of the reflection pair's first
/// gauge, one per position (the first in scene order); empty when off.
std::vector<std::size_t> reflection_span_gauges(const GaugeParams& p);
/// fluid.c0 = "auto": the sound speed from the scene's flow speeds, with
/// its basis in fluid.c0_basis (derived.cpp); InputError when the scene
/// gives no flow speed.
void resolve_auto_c0(Scene& sc);
/// time.dt_factor = "auto": the scheme's factor from the stability map and
/// the accuracy sweeps, with its basis in time.dt_factor_basis.
void resolve_auto_dt_factor(Scene& sc);

/// Pairs within the kernel support of a particle of settled water, itself
/// included: 0.9 of the support's area in particle areas (a square lattice
/// holds 25 at h = 1.5 dp against pi 3^2 = 28.3, 45 at 2 dp against 50.3).
double pairs_per_particle(double h_over_dp);
/// Bytes per particle of what a scene's scheme and walls add to the
/// particle columns: the recorded pairs of the symplectic schemes (4 bytes
/// each, 12 for a row's start and count) and the wall images (25). `reefsph check`'s memory
/// estimate and the refusal of scenes past the machine's memory both use it.
double pair_and_image_bytes_per_particle(const Scene& sc);

/// Every resolved parameter of the scene, section by section (the tables'
/// keys, in their order): what `reefsph check` prints and run.json records.
Report scene_report(const Scene& s);

/// The scene reference (docs/scenes.md): `tmpl` with each line
/// `@keys SECTION@` replaced by SECTION's table of keys. Throws
/// std::invalid_argument for a section that has no table.
std::string scene_reference(const std::string& tmpl);

/// A built-in scene: a file of scenes/, embedded at build time.
struct BuiltinScene {
  std::string name;     // the file name without .toml
  std::string summary;  // its scene.description
  std::string toml;     // the file's text
};
const std::vector<BuiltinScene>& builtin_scenes();
const BuiltinScene* find_builtin(const std::string& name);

/// Open SCENE: a built-in name or a TOML path; apply --set overrides.
Config open_scene(const std::string& scene, const std::vector<std::string>& overrides);

}  // namespace reefsph
