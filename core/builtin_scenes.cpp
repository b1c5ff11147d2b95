/// \file builtin_scenes.cpp
/// Built-in scenes, kept as TOML text so that `reefsph show-scene NAME` prints
/// exactly what `reefsph run NAME` runs.
#include <string>

#include "core/scene.hpp"

namespace reefsph {

namespace {

constexpr const char* kHydrostatic = R"toml(# Still water in a rectangular tank: the test that the wall model holds water.
[scene]
name = "hydrostatic"
description = "Water at rest, 0.25 m deep in a 0.5 m tank, 40 particles over the depth"

[time]
end = 2.0               # s
dt_factor = 0.1         # eq. (11)

[output]
snapshot_interval = 0.1       # s
diagnostics_interval = 0.01   # s

[fluid]
rho0 = 1000.0   # kg/m^3
c0 = 50.0       # m/s
g = 9.81        # m/s^2

[particles]
dp = 0.00625            # m: 40 particles over the 0.25 m depth
h_over_dp = 1.25

[scheme]
name = "improved"

[walls]
layer_width_over_dp = 0.5
beta = 1.0

[[walls.line]]
name = "tank"
points = [[0.0, 0.5], [0.0, 0.0], [0.5, 0.0], [0.5, 0.5]]

[[water]]
name = "pool"
polygon = [[0.0, 0.0], [0.5, 0.0], [0.5, 0.25], [0.0, 0.25]]
surface = 0.25
)toml";

constexpr const char* kDamBreak = R"toml(# Collapse of a water column (Martin & Moyce 1952, n^2 = 2; Koshizuka & Oka 1996).
# a = 0.146 m: the column is a wide and 2a high at the left end of a dry tank 4a long.
[scene]
name = "dam-break"
description = "Water column a = 0.146 m wide, 2a high, in a dry tank 4a long; a/dp = 40"

[time]
end = 0.6               # s (T = t sqrt(2g/a) = 7.0)
dt_factor = 0.1         # eq. (11)

[output]
snapshot_interval = 0.02      # s
diagnostics_interval = 0.002  # s

[fluid]
rho0 = 1000.0   # kg/m^3
c0 = 50.0       # m/s
g = 9.81        # m/s^2

[particles]
dp = 0.00365            # m: a/40
h_over_dp = 1.25

[scheme]
name = "improved"

[walls]
layer_width_over_dp = 0.5
beta = 1.0

[[walls.line]]
name = "tank"
points = [[0.0, 1.46], [0.0, 0.0], [0.584, 0.0], [0.584, 1.46]]   # walls 10a high: the run-up jet climbs past 6a

[[water]]
name = "column"
polygon = [[0.0, 0.0], [0.146, 0.0], [0.146, 0.292], [0.0, 0.292]]
)toml";

const std::vector<BuiltinScene> kScenes = {
    {"dam-break", "collapse of a water column, a = 0.146 m (Martin & Moyce n^2 = 2)", kDamBreak},
    {"hydrostatic", "still water 0.25 m deep in a 0.5 m tank", kHydrostatic},
};

}  // namespace

const std::vector<BuiltinScene>& builtin_scenes() { return kScenes; }

const BuiltinScene* find_builtin(const std::string& name) {
  for (const auto& s : kScenes)
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace reefsph
