/// \file scene_report.hpp
/// The resolved parameters and derived values of a run, as JSON (run.json)
/// and as text (`reefsph check`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/scene/scene.hpp"
#include "core/run/simulation.hpp"

namespace reefsph {

const char* code_version();

/// Every resolved scene parameter, one object per module.
nlohmann::ordered_json scene_parameters(const Scene& s);
/// Particle count, h, c0, dt, steps, wall stiffness, memory, cells.
nlohmann::ordered_json derived_values(Simulation& sim);
/// `[section]` / `key = value` rendering of a JSON object of objects.
std::string as_text(const nlohmann::ordered_json& j);

}  // namespace reefsph
