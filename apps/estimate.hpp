/// \file estimate.hpp
/// What a run will cost before it runs, for `reefsph check`: particle-steps,
/// peak resident memory, wall time from this machine's calibration
/// (`reefsph calibrate`), and for wave scenes the wave's resolution and the
/// height loss that measured runs predict before the last gauge.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/run/simulation.hpp"
#include "core/scene/keys.hpp"

namespace reefsph {

/// Where the calibration lives: $REEFSPH_CALIBRATION, else
/// $XDG_CONFIG_HOME/reefsph/calibration.json, else
/// ~/.config/reefsph/calibration.json.
std::filesystem::path calibration_path();

/// The name a scheme's rates (calibration) and measured wave losses go by:
/// scheme.name, with "+leap-frog" when the improved or delta-plus scheme
/// runs with the leap-frog.
std::string rate_key(const Scene& s);

/// Measures particle-steps per second of each scheme at h = 1.25, 2 and
/// 2.5 dp on the reef tank at dp = 10 mm (17,887 particles; the median of
/// three stretches of `steps` steps after ten warm-up steps) and at 5 mm
/// (71,842; stretches of steps / 4), at 1 thread and at `threads`; progress
/// to `log`. The result is what `calibration_path()` holds.
nlohmann::json calibrate(int threads, int steps, std::ostream& log);

struct Estimate {
  Report report;                      // [estimate]: printed by check
  std::vector<std::string> warnings;  // printed as "# warning:"
};

/// The estimate for `sim`'s scene run on `threads` threads; without a
/// calibration (nullopt) the wall time is left out and a warning says how to
/// make one.
Estimate estimate(Simulation& sim, int threads, const std::optional<nlohmann::json>& calibration);

/// Height loss per wavelength measured for a scheme and kernel near a
/// resolution (perf/waves.md), or at a coarser one as an upper bound, or
/// nullopt where nothing was measured.
struct MeasuredLoss {
  double loss_per_wavelength;  // fraction
  double wave_height_over_dp;  // of the measurement
  const char* source;          // which run
  bool upper_bound;            // measured coarser than asked: the loss is at most this
};
std::optional<MeasuredLoss> measured_loss(const std::string& scheme, double h_over_dp, double wave_height_over_dp);

}  // namespace reefsph
