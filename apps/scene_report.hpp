/// \file scene_report.hpp
/// The resolved parameters and derived values of a run, as JSON (run.json)
/// and as TOML (`reefsph check`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/run/simulation.hpp"
#include "core/scene/scene.hpp"

namespace reefsph {

const char* code_version();

/// Particle count, h, the scheme's kernel support, c0, dt, steps, wall
/// stiffness, memory; the wave maker's linear theory when there is one.
Report derived_values(Simulation& sim);
/// A report as JSON: tables as objects, arrays of tables as arrays, in the
/// report's order.
nlohmann::ordered_json to_json(const Report& r);

}  // namespace reefsph
