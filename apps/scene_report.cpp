/// \file scene_report.cpp
#include "apps/scene_report.hpp"

#include <numbers>
#include <sstream>

namespace reefsph {

namespace {
nlohmann::ordered_json points(const std::vector<Vec2>& pts) {
  auto a = nlohmann::ordered_json::array();
  for (const auto& p : pts) a.push_back({p.x(), p.y()});
  return a;
}
}  // namespace

nlohmann::ordered_json scene_parameters(const Scene& s) {
  nlohmann::ordered_json j;
  j["scene"] = {{"name", s.name}, {"description", s.description}, {"source", s.source}};
  j["time"] = {{"end", s.time.end}, {"dt_factor", s.time.dt_factor}};
  j["output"] = {{"snapshot_interval", s.output.snapshot_interval},
                 {"diagnostics_interval", s.output.diagnostics_interval}};
  j["fluid"] = {{"rho0", s.fluid.rho0}, {"c0", s.fluid.c0}, {"g", s.fluid.g}};
  j["particles"] = {{"dp", s.particles.dp},
                    {"h_over_dp", s.particles.h_over_dp},
                    {"min_wall_distance_over_dp", s.particles.min_wall_distance_over_dp},
                    {"fill_wall_gaps", s.particles.fill_wall_gaps}};
  j["scheme"] = {{"name", s.scheme.name},
                 {"shepard_interval", s.scheme.shepard_interval},
                 {"shepard_correction", s.scheme.shepard_correction},
                 {"beta_av", s.scheme.beta_av},
                 {"eta2_over_h2", s.scheme.eta2_over_h2},
                 {"viscosity", s.scheme.viscosity},
                 {"xi", s.scheme.xi},
                 {"density_diffusion", s.scheme.density_diffusion},
                 {"diffusion_delta", s.scheme.diffusion_delta}};
  auto lines = nlohmann::ordered_json::array();
  for (const auto& l : s.walls.lines) lines.push_back({{"name", l.name}, {"points", points(l.points)}});
  j["walls"] = {{"layer_width_over_dp", s.walls.layer_width_over_dp}, {"beta", s.walls.beta}, {"line", lines}};
  auto water = nlohmann::ordered_json::array();
  for (const auto& w : s.water)
    water.push_back({{"name", w.name}, {"polygon", points(w.polygon)}, {"surface", w.surface}});
  j["water"] = water;
  if (s.domain.explicit_box)
    j["domain"] = {{"min", {s.domain.min.x(), s.domain.min.y()}}, {"max", {s.domain.max.x(), s.domain.max.y()}}};
  j["limits"] = {{"max_density_error", s.limits.max_density_error},
                 {"max_speed_over_c0", s.limits.max_speed_over_c0},
                 {"check_interval", s.limits.check_interval}};
  if (s.wave.enabled)
    j["wave"] = {{"case", s.wave.case_name},
                 {"height", s.wave.height},
                 {"period", s.wave.period},
                 {"depth", s.wave.depth},
                 {"paddle", s.wave.paddle},
                 {"ramp_periods", s.wave.ramp_periods},
                 {"drift_periods", s.wave.drift_periods},
                 {"eta0_offset_over_dp", s.wave.eta0_offset_over_dp},
                 {"absorbing", s.wave.absorbing}};
  if (s.damping.enabled)
    j["damping"] = {{"x_start", s.damping.x_start}, {"x_end", s.damping.x_end}, {"rate", s.damping.rate}};
  if (s.settle.enabled)
    j["settle"] = {{"time", s.settle.time}, {"rate", s.settle.rate}, {"zero_gauges", s.settle.zero_gauges}};
  auto gauges = nlohmann::ordered_json::array();
  for (const auto& g : s.gauges.points) {
    nlohmann::ordered_json point = {{"name", g.name}, {"x", g.x}};
    if (g.on_paddle) point["on_paddle"] = true;
    gauges.push_back(point);
  }
  j["gauges"] = {{"interval", s.gauges.interval},
                 {"still_level", s.gauges.still_level},
                 {"reflection_pair", s.gauges.reflection_pair},
                 {"point", gauges}};
  j["run"] = {{"loop", s.run.loop}};
  j["parallel"] = {{"rebalance_interval", s.parallel.rebalance_interval},
                   {"rebalance_tolerance", s.parallel.rebalance_tolerance},
                   {"initial", s.parallel.initial},
                   {"balance", s.parallel.balance}};
  return j;
}

nlohmann::ordered_json derived_values(Simulation& sim) {
  const Scene& s = sim.scene();
  const WallLayer& wl = sim.walls().layer();
  nlohmann::ordered_json j;
  j["particles"] = sim.global_particles();
  j["particle_mass"] = s.fluid.rho0 * s.particles.dp * s.particles.dp;
  j["h"] = s.h();
  j["kernel_support"] = 2.0 * s.h();
  j["c0"] = s.fluid.c0;
  j["dt"] = sim.dt();
  j["steps"] = s.steps();
  j["wall_layer_width"] = wl.d;
  j["wall_stiffness"] = wl.stiffness();
  j["domain_min"] = {sim.box_min().x(), sim.box_min().y()};
  j["domain_max"] = {sim.box_max().x(), sim.box_max().y()};
  j["memory_bytes"] = sim.memory_bytes();
  j["kernel"] = s.scheme.name == "improved" ? "wendland-c2" : "cubic-spline";
  j["integrator"] = s.scheme.name == "improved" ? "symplectic-euler" : "leap-frog";
  if (sim.has_wave_maker()) {
    const double K = sim.wave_number();
    j["wave_number"] = K;
    j["wavelength"] = 2.0 * std::numbers::pi / K;
    j["kh"] = K * s.wave.depth;
    j["piston_transfer_A"] = sim.transfer();
    j["paddle_stroke"] = s.wave.height / sim.transfer();
    j["wave_height_over_dp"] = s.wave.height / s.particles.dp;
  }
  return j;
}

std::string as_text(const nlohmann::ordered_json& j) {
  std::ostringstream o;
  for (const auto& [section, body] : j.items()) {
    if (body.is_object()) {
      o << "[" << section << "]\n";
      for (const auto& [k, v] : body.items()) o << k << " = " << v.dump() << "\n";
      o << "\n";
    } else {
      o << section << " = " << body.dump() << "\n";
    }
  }
  return o.str();
}

}  // namespace reefsph
