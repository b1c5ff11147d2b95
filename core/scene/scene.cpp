/// \file scene.cpp
#include "core/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace reefsph {

TimeParams TimeParams::read(Section s) {
  TimeParams p;
  p.end = s.real("end", std::nullopt, Range::positive());
  p.dt_factor = s.real("dt_factor", 0.1, {0.0, 1.0, true, false});
  return p;
}

OutputParams OutputParams::read(Section s, double end_time) {
  OutputParams p;
  p.snapshot_interval = s.real("snapshot_interval", end_time / 50.0, Range::non_negative());
  p.diagnostics_interval = s.real("diagnostics_interval", end_time / 500.0, Range::non_negative());
  return p;
}

FluidParams FluidParams::read(Section s) {
  FluidParams p;
  p.rho0 = s.real("rho0", 1000.0, Range::positive());
  p.c0 = s.real("c0", 50.0, Range::positive());
  p.g = s.real("g", 9.81, Range::non_negative());
  return p;
}

ParticleParams ParticleParams::read(Section s) {
  ParticleParams p;
  p.dp = s.real("dp", std::nullopt, Range::positive());
  p.h_over_dp = s.real("h_over_dp", 1.25, Range::between(0.5, 3.0));
  p.min_wall_distance_over_dp = s.real("min_wall_distance_over_dp", 0.5, Range::between(0.0, 5.0));
  p.fill_wall_gaps = s.boolean("fill_wall_gaps", true);
  return p;
}

SchemeParams SchemeParams::read(Section s) {
  SchemeParams p;
  p.name = s.text("name", "improved", {"improved", "conventional"});
  // Shepard smoothing: every 20 steps in the improved scheme, off by default
  // in the conventional one (DESIGN.md section 1).
  p.shepard_interval = s.integer("shepard_interval", p.name == "improved" ? 20 : 0, Range::non_negative());
  p.shepard_correction = s.text("shepard_correction", "none", {"none", "hydrostatic"});
  p.beta_av = s.real("beta_av", 0.1, Range::non_negative());
  p.eta2_over_h2 = s.real("eta2_over_h2", 0.01, Range::positive());
  p.viscosity = s.real("viscosity", 1.0e-3, Range::non_negative());
  p.xi = s.real("xi", 4.96333, Range::non_negative());
  p.density_diffusion = s.text("density_diffusion", "none", {"none", "fourtakas"});
  p.diffusion_delta = s.real("diffusion_delta", 0.1, Range::between(0.0, 1.0));
  return p;
}

WallParams WallParams::read(Section s) {
  WallParams p;
  p.layer_width_over_dp = s.real("layer_width_over_dp", 0.5, Range{0.0, 5.0, true, false});
  p.beta = s.real("beta", 1.0, Range::positive());
  for (auto& t : s.tables("line")) {
    Polyline pl;
    pl.name = t.text("name", t.path(), {});
    pl.points = t.points("points", 2);
    for (std::size_t i = 0; i + 1 < pl.points.size(); ++i)
      if ((pl.points[i + 1] - pl.points[i]).norm() == 0.0) t.fail("points", "two consecutive points are equal");
    p.lines.push_back(std::move(pl));
  }
  return p;
}

WaterRegion WaterRegion::read(Section s) {
  WaterRegion w;
  w.name = s.text("name", s.path(), {});
  w.polygon = s.points("polygon", 3);
  double top = -INFINITY;
  for (const auto& q : w.polygon) top = std::max(top, q.y());
  w.surface = s.real("surface", top);
  return w;
}

DomainParams DomainParams::read(Section s) {
  DomainParams p;
  const auto lo = s.point("min");
  const auto hi = s.point("max");
  if (lo.has_value() != hi.has_value()) s.fail(lo ? "max" : "min", "give both domain.min and domain.max, or neither");
  if (lo) {
    if (!((*hi).array() > (*lo).array()).all()) s.fail("max", "must exceed domain.min in x and y");
    p.explicit_box = true;
    p.min = *lo;
    p.max = *hi;
  }
  return p;
}

LimitParams LimitParams::read(Section s) {
  LimitParams p;
  p.max_density_error = s.real("max_density_error", 0.2, Range::positive());
  p.max_speed_over_c0 = s.real("max_speed_over_c0", 1.0, Range::positive());
  p.check_interval = s.integer("check_interval", 10, {1.0, 1e9, false, false});
  return p;
}

namespace {
struct TableCase {
  const char* name;
  double height, period;
};
// Table 1 of the paper: the hydraulic model test conditions.
constexpr TableCase kCases[] = {{"A1", 0.02, 1.5}, {"A2", 0.03, 2.0}, {"A3", 0.04, 1.5}, {"A4", 0.06, 2.0}};
}  // namespace

WaveParams WaveParams::read(Section s) {
  WaveParams p;
  if (!s.present()) return p;
  p.enabled = true;
  p.case_name = s.text("case", "custom", {"A1", "A2", "A3", "A4", "custom"});
  double h0 = 0.0, t0 = 0.0;
  for (const auto& c : kCases)
    if (p.case_name == c.name) {
      h0 = c.height;
      t0 = c.period;
    }
  // Explicit values win over the case's; the case is then reported as custom.
  const bool named = p.case_name != "custom";
  // Height 0 is still water with the absorbing paddle live (eta_D = 0).
  p.height = s.real("height", named ? std::optional<double>(h0) : std::nullopt, Range::non_negative());
  p.period = s.real("period", named ? std::optional<double>(t0) : std::nullopt, Range::positive());
  if (named && (p.height != h0 || p.period != t0)) p.case_name = "custom";
  p.depth = s.real("depth", std::nullopt, Range::positive());
  p.paddle = s.text("paddle", std::nullopt, {});
  p.ramp_periods = s.real("ramp_periods", 2.0, Range::non_negative());
  p.drift_periods = s.real("drift_periods", 10.0, Range::non_negative());
  p.eta0_offset_over_dp = s.real("eta0_offset_over_dp", 3.0, Range::non_negative());
  p.absorbing = s.boolean("absorbing", true);
  return p;
}

DampingParams DampingParams::read(Section s) {
  DampingParams p;
  if (!s.present()) return p;
  p.enabled = true;
  p.x_start = s.real("x_start", std::nullopt);
  p.x_end = s.real("x_end", std::nullopt);
  if (p.x_end <= p.x_start) s.fail("x_end", "must exceed damping.x_start");
  p.rate = s.real("rate", std::nullopt, Range::positive());
  return p;
}

SettleParams SettleParams::read(Section s) {
  SettleParams p;
  if (!s.present()) return p;
  p.enabled = true;
  p.time = s.real("time", std::nullopt, Range::positive());
  p.rate = s.real("rate", 10.0, Range::positive());
  p.zero_gauges = s.boolean("zero_gauges", true);
  return p;
}

GaugeParams GaugeParams::read(Section s, double default_interval, double default_level, bool has_wave_maker) {
  GaugeParams p;
  p.interval = s.real("interval", default_interval, Range::positive());
  p.still_level = s.real("still_level", default_level);
  for (auto& t : s.tables("point")) {
    const std::string name = t.text("name", std::nullopt, {});
    for (const auto& q : p.points)
      if (q.name == name) t.fail("name", "two gauges have the same name");
    const double x = t.real("x", std::nullopt);
    const bool on_paddle = t.boolean("on_paddle", false);
    if (on_paddle && !has_wave_maker) t.fail("on_paddle", "needs a wave maker ([wave]) to follow");
    p.points.push_back({name, x, on_paddle});
  }
  p.reflection_pair = s.strings("reflection_pair");
  if (!p.reflection_pair.empty()) {
    if (p.reflection_pair.size() != 2) s.fail("reflection_pair", "give two gauge names");
    for (const auto& n : p.reflection_pair) {
      bool found = false;
      for (const auto& q : p.points) found = found || q.name == n;
      if (!found) s.fail("reflection_pair", "'" + n + "' is not a [[gauges.point]] name");
    }
  }
  // An evenly spaced array of gauges named "x=<position>", for wave height
  // profiles H(x).
  const double spacing = s.real("array_spacing", 0.0, Range::non_negative());
  if (spacing > 0.0) {
    const double from = s.real("array_from", std::nullopt);
    const double to = s.real("array_to", std::nullopt);
    if (to <= from) s.fail("array_to", "must exceed gauges.array_from");
    const long n = static_cast<long>(std::floor((to - from) / spacing + 1e-9));
    if (n > 10000) s.fail("array_spacing", "gives more than 10000 gauges");
    for (long i = 0; i <= n; ++i) {
      const double x = from + static_cast<double>(i) * spacing;
      char name[32];
      std::snprintf(name, sizeof name, "x=%.3f", x);
      p.points.push_back({name, x, false});
    }
  } else {
    s.real("array_from", 0.0);
    s.real("array_to", 0.0);
  }
  return p;
}

RunParams RunParams::read(Section s) {
  RunParams p;
  p.loop = s.text("loop", "cells", {"cells", "reference"});
  return p;
}

ParallelParams ParallelParams::read(Section s) {
  ParallelParams p;
  p.rebalance_interval = s.integer("rebalance_interval", 100, {0.0, 1e9, false, false});
  p.rebalance_tolerance = s.real("rebalance_tolerance", 1.03, {1.0, 1e9, false, false});
  p.initial = s.text("initial", "balanced", {"balanced", "equal-width"});
  p.balance = s.text("balance", "particles", {"particles", "time"});
  return p;
}

double Scene::dt() const {
  const double h_ = h();
  const double sound = h_ / fluid.c0;
  const double grav = fluid.g > 0.0 ? std::sqrt(h_ / fluid.g) : sound;
  return time.dt_factor * std::min(sound, grav);
}

long Scene::steps() const { return static_cast<long>(std::ceil(time.end / dt() - 1e-9)); }

Scene read_scene(Config& cfg) {
  Section root = cfg.root();
  Scene sc;
  sc.source = cfg.source();
  Section meta = root.table("scene");
  sc.name = meta.text("name", "scene", {});
  sc.description = meta.text("description", "", {});
  if (!root.has("time")) root.fail("time", "section [time] with key 'end' is required");
  sc.time = TimeParams::read(root.table("time"));
  sc.output = OutputParams::read(root.table("output"), sc.time.end);
  sc.fluid = FluidParams::read(root.table("fluid"));
  if (!root.has("particles")) root.fail("particles", "section [particles] with key 'dp' is required");
  sc.particles = ParticleParams::read(root.table("particles"));
  sc.scheme = SchemeParams::read(root.table("scheme"));
  sc.walls = WallParams::read(root.table("walls"));
  for (auto& w : root.tables("water")) sc.water.push_back(WaterRegion::read(w));
  if (sc.water.empty()) root.fail("water", "at least one [[water]] region is required");
  sc.domain = DomainParams::read(root.table("domain"));
  sc.limits = LimitParams::read(root.table("limits"));
  sc.wave = WaveParams::read(root.table("wave"));
  if (sc.wave.enabled) {
    bool found = false;
    for (const auto& l : sc.walls.lines) found = found || l.name == sc.wave.paddle;
    if (!found) root.table("wave").fail("paddle", "names no [[walls.line]] of this scene");
  }
  sc.damping = DampingParams::read(root.table("damping"));
  sc.settle = SettleParams::read(root.table("settle"));
  sc.gauges = GaugeParams::read(root.table("gauges"), sc.time.end / 1000.0, sc.water.front().surface, sc.wave.enabled);
  sc.run = RunParams::read(root.table("run"));
  sc.parallel = ParallelParams::read(root.table("parallel"));
  cfg.check_all_used();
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
