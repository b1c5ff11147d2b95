/// \file scene.cpp
/// The scene's key tables (one declaration per key: default, range, unit,
/// help) and the readers that add what a table cannot say: checks across
/// keys and defaults taken from other sections. The [scheme] and [gauges]
/// tables are in scheme_keys.cpp and gauge_keys.cpp.
#include "core/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace reefsph {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const Range kPositive = Range::positive();
const Range kNonNegative = Range::non_negative();
const Range kAny{};
}  // namespace

const std::vector<Key<Scene>>& Scene::keys() {
  static const std::vector<Key<Scene>> k{
      text<Scene>("name", &Scene::name, "scene", "name of the run; the default output folder is `results/<name>`"),
      text<Scene>("description", &Scene::description, "", "free text, copied to `run.json`"),
  };
  return k;
}

const std::vector<Key<TimeParams>>& TimeParams::keys() {
  using P = TimeParams;
  static const std::vector<Key<P>> k{
      number<P>("end", &P::end, required, kPositive, "s", "simulated time"),
      number_or_auto<P>(
          "dt_factor", &P::dt_factor, &P::dt_factor_auto,
          Default<double, P>::from_scene("`0.2` (delta-plus), `0.1` (the paper's schemes)"), {0.0, 1.0, true, false},
          "",
          "eq. (11): dt = dt_factor * min(h/c0, sqrt(h/g)); the paper's rule is 0.1. Delta-plus carries a standing "
          "wave alike at 0.1 and 0.2; on symplectic Euler it survives 0.875 in the dam break, but waves fail "
          "between 0.35 and 0.4 (a standing wave and the long flume turn to noise at 0.4) and the reef tank past "
          "0.525; on the leap-frog, its default, the dam break past 0.4375 and the reef tank past 0.4 "
          "(perf/accuracy). `\"auto\"`: the "
          "scheme's own on its integrator, 2.5 times or more below the largest factor its dam break survives and "
          "no larger than the standing wave's accuracy allows: 0.2 for delta-plus and the improved scheme on "
          "symplectic Euler (they survive 0.875 and 0.775), 0.175 and 0.08 on the leap-frog (0.4375 and 0.2125), "
          "0.1 for the conventional one (0.25); `reefsph check` prints the value and its basis"),
  };
  return k;
}

const std::vector<Key<OutputParams>>& OutputParams::keys() {
  using P = OutputParams;
  static const std::vector<Key<P>> k{
      number<P>("snapshot_interval", &P::snapshot_interval, Default<double, P>::from_scene("`time.end` / 50"),
                kNonNegative, "s", "time between snapshots in `snapshots.h5`; 0 writes only the first and last state"),
      number<P>("diagnostics_interval", &P::diagnostics_interval, Default<double, P>::from_scene("`time.end` / 500"),
                kNonNegative, "s", "time between rows of `diagnostics.csv`; 0 = every step"),
      number<P>("checkpoint_interval", &P::checkpoint_interval, 0.0, kNonNegative, "s",
                "simulated time between checkpoints (`checkpoint.h5`, the one before kept as `checkpoint.prev.h5`; "
                "`reefsph resume` continues from it), in the settling phase too (on its own clock, from 0 to "
                "`settle.time`); 0: none by simulated time. A run always writes one at its end and when stopped by a "
                "signal"),
      number<P>("checkpoint_wall_interval", &P::checkpoint_wall_interval, 1800.0, kNonNegative, "s",
                "wall-clock time between checkpoints; 0: none by the clock"),
  };
  return k;
}

const std::vector<Key<FluidParams>>& FluidParams::keys() {
  using P = FluidParams;
  static const std::vector<Key<P>> k{
      number<P>("rho0", &P::rho0, 1000.0, kPositive, "kg/m^3", "reference density, eq. (10)"),
      number_or_auto<P>(
          "c0", &P::c0, &P::c0_auto,
          Default<double, P>::from_scene("`\"auto\"` (delta-plus), `50.0` (the paper's schemes)"), kPositive, "m/s",
          "numerical speed of sound, eq. (10); also sets the wall stiffness (13). `\"auto\"`: the larger of "
          "ten times the largest flow speed the scene can expect, so that the density varies by about "
          "1% ((U/c0)^2) (with a wave maker the larger of the linear celerity and the orbital speed at "
          "the crest, H omega / (2 tanh(K d)); otherwise sqrt(2 g H) over the water's height H, a dam "
          "break's front), and k sqrt(g D) over the deepest water D: k = 15 with `particles.mass = "
          "\"initial-density\"` (delta-plus's default: still water compresses by 0.44% and a still tank "
          "holds its pressure within 1% for a minute, perf/still-water.md), 30 with `\"rho0\"` (0.11%: "
          "at 0.5% a still tank's pressure read 1.2% high, perf/waves.md); `reefsph check` "
          "prints the value and its basis. The wave's loss moves little with c0 (delta-plus: 1.5% per "
          "wavelength at 8 m/s, 1.7% at 12 in the long flume), its cost as c0"),
      number<P>("g", &P::g, 9.81, kNonNegative, "m/s^2", "gravity, acting along -y"),
  };
  return k;
}

const std::vector<Key<ParticleParams>>& ParticleParams::keys() {
  using P = ParticleParams;
  static const std::vector<Key<P>> k{
      number<P>("dp", &P::dp, required, kPositive, "m", "lattice spacing of the initial particles"),
      number<P>(
          "h_over_dp", &P::h_over_dp,
          Default<double, P>::from_scene("`2.5` (delta-plus), `1.25` (the paper's schemes)"), Range::between(0.5, 3.0),
          "",
          "smoothing length h = h_over_dp * dp; the kernel support is 2h (paper: 2h = 6.25 mm at dp = "
          "2.5 mm). Delta-plus at 2.5 dp loses 0.5% of a wave's height per wavelength over ten "
          "wavelengths at H/dp = 5 (0.7% with particles.mass = \"rho0\"; perf/still-water.md); at 2 dp "
          "it loses 1.5% with either mass (perf/still-water.md) and costs 1.35 to 1.5 times less (perf/waves.md)"),
      number<P>("min_wall_distance_over_dp", &P::min_wall_distance_over_dp, 0.5, Range::between(0.0, 5.0), "",
                "lattice points closer than this many dp to a wall are not filled as they are"),
      flag<P>("fill_wall_gaps", &P::fill_wall_gaps, true,
              "a lattice point inside the water but too close to a wall is moved along the wall normal out to "
              "`min_wall_distance_over_dp` dp and kept if no particle is then closer than 0.75 dp. Along a "
              "sloping or curved wall the lattice otherwise leaves gaps (about dp/2 wide) that the water settles "
              "into at the start, lowering the still-water level by a fraction of dp (0.15 dp over the reef "
              "tank). On walls aligned with the lattice nothing changes"),
      choice<P>(
          "mass", &P::mass,
          Default<ParticleMass, P>::from_scene("`\"initial-density\"` (delta-plus), `\"rho0\"` (the paper's schemes)"),
          "what each particle weighs:"),
  };
  return k;
}

const std::vector<Key<WallParams>>& WallParams::keys() {
  using P = WallParams;
  static const std::vector<Key<P>> k{
      choice<P>("model", &P::model,
                Default<WallModel, P>::from_scene("`\"ghosts\"` (delta-plus), `\"layer\"` (the paper's schemes)"),
                "how walls act on the fluid:"),
      number<P>("layer_width_over_dp", &P::layer_width_over_dp, 0.5, {0.0, 5.0, true, false}, "",
                "d / dp. Keep d <= min_wall_distance: a particle that starts inside the layer is kicked at t = 0"),
      number<P>("beta", &P::beta, 1.0, kPositive, "", "beta of eq. (13)"),
  };
  return k;
}

const std::vector<Key<Polyline>>& WallParams::line_keys() {
  using P = Polyline;
  static const std::vector<Key<P>> k{
      text<P>("name", &P::name, Default<std::string, P>::from_scene("`walls.line[i]`"), "label"),
      points<P>("points", &P::points, 2, "vertices in order, the water on their left"),
  };
  return k;
}

const std::vector<Key<WaterRegion>>& WaterRegion::keys() {
  using P = WaterRegion;
  static const std::vector<Key<P>> k{
      text<P>("name", &P::name, Default<std::string, P>::from_scene("`water[i]`"), "label"),
      points<P>("polygon", &P::polygon, 3,
                "region filled with particles on a square lattice, nodes at (i + 1/2) dp from the lower-left "
                "corner of the polygon's bounding box"),
      number<P>("surface", &P::surface,
                Default<double, P>::derived("highest y of the polygon",
                                            [](const P& p) {
                                              double top = -kInf;
                                              for (const auto& q : p.polygon) top = std::max(top, q.y());
                                              return top;
                                            }),
                kAny, "m",
                "still-water level: the gauges' zero, and the initial pressure's with `pressure = \"still-level\"`"),
      choice<P>("pressure", &P::pressure, InitialPressure::local,
                "the initial pressure, hydrostatic (rho = rho0 + p / c0^2, particles at rest):"),
  };
  return k;
}

const std::vector<Key<DomainParams>>& DomainParams::keys() {
  using P = DomainParams;
  static const std::vector<Key<P>> k{
      point<P>("min", &P::min, "walls and water bounding box grown by 4h",
               "lower-left corner of the domain box; a particle leaving the box stops the run (exit code 3)"),
      point<P>("max", &P::max, "walls and water bounding box grown by 4h",
               "upper-right corner of the domain box; give both corners or neither"),
  };
  return k;
}

const std::vector<Key<LimitParams>>& LimitParams::keys() {
  using P = LimitParams;
  static const std::vector<Key<P>> k{
      number<P>("max_density_error", &P::max_density_error, 0.2, kPositive, "",
                "largest allowed abs(rho - rho0) / rho0"),
      number<P>("max_speed_over_c0", &P::max_speed_over_c0, 1.0, kPositive, "", "largest allowed speed / c0"),
      integer<P>("check_interval", &P::check_interval, 10L, Range::at_least(1.0),
                 "steps between checks (non-finite values, density, speed, domain); wall crossings are checked "
                 "every step"),
  };
  return k;
}

namespace {
struct TableCase {
  WaveCase id;
  double height, period;
};
// Table 1 of the paper: the hydraulic model test conditions.
constexpr TableCase kCases[] = {
    {WaveCase::A1, 0.02, 1.5}, {WaveCase::A2, 0.03, 2.0}, {WaveCase::A3, 0.04, 1.5}, {WaveCase::A4, 0.06, 2.0}};
const TableCase* table_case(WaveCase c) {
  for (const auto& t : kCases)
    if (t.id == c) return &t;
  return nullptr;
}
/// A wave key whose default is the Table 1 case's `field`, required for custom.
Default<double, WaveParams> from_case(double TableCase::*field) {
  return Default<double, WaveParams>::derived("the case's; **required** for custom",
                                              [field](const WaveParams& p) -> std::optional<double> {
                                                const auto* c = table_case(p.wave_case);
                                                if (!c) return std::nullopt;
                                                return c->*field;
                                              });
}
}  // namespace

const std::vector<Key<WaveParams>>& WaveParams::keys() {
  using P = WaveParams;
  static const std::vector<Key<P>> k{
      choice<P>("case", &P::wave_case, WaveCase::custom,
                "the paper's Table 1, or a wave of the scene's own. Explicit `height`/`period` win over the "
                "case's, which is then reported as custom:"),
      number<P>("height", &P::height, from_case(&TableCase::height), kNonNegative, "m",
                "target wave height H; 0 keeps the water still with the absorbing paddle live (a still-water "
                "check of the whole tank)"),
      number<P>("period", &P::period, from_case(&TableCase::period), kPositive, "s", "wave period T"),
      number<P>("depth", &P::depth, required, kPositive, "m", "still-water depth at the paddle (for K and A)"),
      text<P>("paddle", &P::paddle, required, "name of the `[[walls.line]]` to move"),
      number<P>("ramp_periods", &P::ramp_periods, 2.0, kNonNegative, "", "ramp length in periods"),
      number<P>("drift_periods", &P::drift_periods, 10.0, kNonNegative, "",
                "time constant of the restoring term in periods; 0 = none"),
      number<P>("eta0_offset_over_dp", &P::eta0_offset_over_dp, 3.0, kNonNegative, "",
                "where eta_0 is read, in dp in front of the paddle; at 3 dp the gauge kernel (support 2.5 dp) "
                "stays clear of the paddle face, where the cut-off kernel would read the surface low"),
      flag<P>("absorbing", &P::absorbing, true,
              "false drives the paddle from eta_D alone (no absorption of reflected waves)"),
      choice<P>("generation", &P::generation, WaveGeneration::first_order, "the paddle motion:"),
  };
  return k;
}

const std::vector<Key<DampingParams>>& DampingParams::keys() {
  using P = DampingParams;
  static const std::vector<Key<P>> k{
      number<P>("x_start", &P::x_start, required, kAny, "m", "where damping begins"),
      number<P>("x_end", &P::x_end, required, kAny, "m", "where it reaches `rate`; must exceed `x_start`"),
      number<P>("rate", &P::rate, required, kPositive, "1/s", "largest relaxation rate"),
  };
  return k;
}

const std::vector<Key<SettleParams>>& SettleParams::keys() {
  using P = SettleParams;
  static const std::vector<Key<P>> k{
      number<P>("time", &P::time, required, kPositive, "s", "settling time"),
      number<P>("rate", &P::rate, 10.0, kPositive, "1/s", "velocity relaxation rate"),
      flag<P>("zero_gauges", &P::zero_gauges, true, "zero the gauges and eta_0 on the settled water"),
  };
  return k;
}

const std::vector<Key<RunParams>>& RunParams::keys() {
  using P = RunParams;
  static const std::vector<Key<P>> k{
      choice<P>("loop", &P::loop, PairLoopKind::cells, "the loop over particle pairs:"),
  };
  return k;
}

const std::vector<Key<ParallelParams>>& ParallelParams::keys() {
  using P = ParallelParams;
  static const std::vector<Key<P>> k{
      integer<P>("rebalance_interval", &P::rebalance_interval, 100L, kNonNegative,
                 "steps between load-balance checks; 0 = never move the slab boundaries"),
      number<P>("rebalance_tolerance", &P::rebalance_tolerance, 1.03, Range::at_least(1.0), "",
                "at a check, the boundaries move when max/mean owned particles over ranks exceeds this, and only "
                "if the new split lowers the maximum"),
      choice<P>("initial", &P::initial, InitialSlabs::balanced, "the first slabs:"),
      choice<P>("balance", &P::balance, BalanceBy::particles, "what a rebalance equalises:"),
  };
  return k;
}

namespace {

void read_lines(Section root, WallParams& p) {
  for (auto& t : root.tables("line")) {
    Polyline pl;
    pl.name = t.path();
    read_keys(t, pl, WallParams::line_keys());
    for (std::size_t i = 0; i + 1 < pl.points.size(); ++i)
      if ((pl.points[i + 1] - pl.points[i]).norm() == 0.0) t.fail("points", "two consecutive points are equal");
    p.lines.push_back(std::move(pl));
  }
}

}  // namespace

Scene read_scene(Config& cfg) {
  Section root = cfg.root();
  Scene sc;
  sc.source = cfg.source();
  Section meta = root.table("scene");
  read_keys(meta, sc, Scene::keys());
  if (!root.has("time")) root.fail("time", "section [time] with key 'end' is required");
  // The scheme first: the defaults of the time step, the sound speed, the
  // kernel and the walls depend on it.
  Section scheme = root.table("scheme");
  read_keys(scheme, sc.scheme, SchemeParams::keys());
  const bool delta_plus = sc.scheme.name == SchemeKind::delta_plus;
  Section time = root.table("time");
  sc.time.dt_factor = delta_plus ? 0.2 : 0.1;
  read_keys(time, sc.time, TimeParams::keys());
  if (sc.time.dt_factor_auto) resolve_auto_dt_factor(sc);
  sc.output.snapshot_interval = sc.time.end / 50.0;
  sc.output.diagnostics_interval = sc.time.end / 500.0;
  Section output = root.table("output");
  read_keys(output, sc.output, OutputParams::keys());
  Section fluid = root.table("fluid");
  sc.fluid.c0 = 50.0;
  sc.fluid.c0_auto = delta_plus;
  read_keys(fluid, sc.fluid, FluidParams::keys());
  if (!root.has("particles")) root.fail("particles", "section [particles] with key 'dp' is required");
  sc.particles.h_over_dp = delta_plus ? 2.5 : 1.25;
  sc.particles.mass = delta_plus ? ParticleMass::initial_density : ParticleMass::rho0;
  Section particles = root.table("particles");
  read_keys(particles, sc.particles, ParticleParams::keys());
  if (sc.scheme.name == SchemeKind::conventional) {
    // The renormalisation sums and the shift are the improved scheme's passes
    // (regularise.hpp), with either integrator; the conventional scheme's
    // fused pass has none of them.
    if (sc.scheme.shifting != ShiftingKind::none)
      scheme.fail("shifting", "needs the improved or delta-plus scheme, not \"conventional\"");
    if (sc.scheme.density_diffusion == DiffusionKind::antuono)
      scheme.fail("density_diffusion",
                  "\"antuono\" needs the improved or delta-plus scheme; \"conventional\" takes "
                  "\"molteni\" or \"fourtakas\"");
    if (sc.scheme.gradient_correction != GradientCorrection::none)
      scheme.fail("gradient_correction",
                  "needs the improved or delta-plus scheme, not "
                  "\"conventional\"");
  }
  if (sc.scheme.integrator == IntegratorKind::leap_frog) {
    // One fused pass a step: nothing can read what another pass of the same
    // step computed (Antuono's diffusion reads the gradients of the step
    // before; the corrected matrices have no such stand-in).
    if (sc.scheme.name != SchemeKind::conventional && sc.scheme.gradient_correction != GradientCorrection::none)
      scheme.fail("gradient_correction", "needs integrator = \"symplectic-euler\" (a correction pass comes first)");
  } else if (sc.scheme.name == SchemeKind::conventional) {
    scheme.fail("integrator", "the conventional scheme is the paper's leap-frog scheme: \"leap-frog\" only");
  }
  // Symplectic Euler's passes record and replay their pairs in double; the
  // single-precision loop serves the leap-frog's one pass.
  if (sc.scheme.pair_precision == PairPrecision::single && sc.scheme.integrator != IntegratorKind::leap_frog)
    scheme.fail("pair_precision", "\"single\" needs integrator = \"leap-frog\" (one pair pass a step)");
  if (sc.scheme.gradient_correction == GradientCorrection::surface && !(sc.scheme.gradient_correction_depth > 0.0))
    scheme.fail("gradient_correction_depth",
                "must be > 0 with gradient_correction = \"surface\" (the depth below "
                "the still-water level that is corrected, m)");
  Section walls = root.table("walls");
  sc.walls.model = delta_plus ? WallModel::ghosts : WallModel::layer;
  read_keys(walls, sc.walls, WallParams::keys());
  read_lines(walls, sc.walls);
  for (auto& w : root.tables("water")) {
    WaterRegion r;
    r.name = w.path();
    read_keys(w, r, WaterRegion::keys());
    sc.water.push_back(std::move(r));
  }
  if (sc.water.empty()) root.fail("water", "at least one [[water]] region is required");
  Section domain = root.table("domain");
  read_keys(domain, sc.domain, DomainParams::keys());
  if (sc.domain.min.has_value() != sc.domain.max.has_value())
    domain.fail(sc.domain.min ? "max" : "min", "give both domain.min and domain.max, or neither");
  if (sc.domain.min && !((*sc.domain.max).array() > (*sc.domain.min).array()).all())
    domain.fail("max", "must exceed domain.min in x and y");
  Section limits = root.table("limits");
  read_keys(limits, sc.limits, LimitParams::keys());
  if (Section wave = root.table("wave"); wave.present()) {
    sc.wave.enabled = true;
    read_keys(wave, sc.wave, WaveParams::keys());
    // Explicit values win over the case's; the case is then reported as custom.
    if (const auto* c = table_case(sc.wave.wave_case);
        c && (sc.wave.height != c->height || sc.wave.period != c->period))
      sc.wave.wave_case = WaveCase::custom;
    bool found = false;
    for (const auto& l : sc.walls.lines) found = found || l.name == sc.wave.paddle;
    if (!found) wave.fail("paddle", "names no [[walls.line]] of this scene");
  }
  if (Section damping = root.table("damping"); damping.present()) {
    sc.damping.enabled = true;
    read_keys(damping, sc.damping, DampingParams::keys());
    if (sc.damping.x_end <= sc.damping.x_start) damping.fail("x_end", "must exceed damping.x_start");
  }
  if (Section settle = root.table("settle"); settle.present()) {
    sc.settle.enabled = true;
    read_keys(settle, sc.settle, SettleParams::keys());
  }
  sc.gauges.interval = sc.time.end / 1000.0;
  sc.gauges.still_level = sc.water.front().surface;
  read_gauges(root.table("gauges"), sc.gauges, sc.wave.enabled);
  if (sc.fluid.c0_auto) resolve_auto_c0(sc);
  Section run = root.table("run");
  read_keys(run, sc.run, RunParams::keys());
  Section parallel = root.table("parallel");
  read_keys(parallel, sc.parallel, ParallelParams::keys());
  cfg.check_all_used();
  validate_scene(sc, root);
  return sc;
}

Config open_scene(const std::string& scene, const std::vector<std::string>& overrides) {
  Config cfg = [&] {
    if (const auto* b = find_builtin(scene)) return Config::from_string(b->toml, "builtin:" + scene);
    if (!std::filesystem::exists(scene)) {
      std::string names;
      for (const auto& s : builtin_scenes()) names += std::string(names.empty() ? "" : ", ") + s.name;
      throw InputError(scene + ": no such scene file, and not a built-in scene (built-ins: " + names + ")");
    }
    return Config::from_file(scene);
  }();
  for (const auto& o : overrides) cfg.set(o);
  return cfg;
}

}  // namespace reefsph
