/// \file builtin_scenes.cpp
/// Built-in scenes, kept as TOML text so that `reefsph show-scene NAME` prints
/// exactly what `reefsph run NAME` runs.
#include <string>

#include "core/scene/scene.hpp"

namespace reefsph {

namespace {

constexpr const char* kHydrostatic =
    R"toml(# Still water in a rectangular tank: the test that the wall model holds water.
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

constexpr const char* kDamBreak =
    R"toml(# Collapse of a water column (Martin & Moyce 1952, n^2 = 2; Koshizuka & Oka 1996).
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

constexpr const char* kReefTank = R"toml(# The reef tank of Suwa, Nakagawa & Murakami (after Oki, Murakami & Mase 2002).
# The paper's drawing (its Fig. 2) is not available: this is the reconstruction
# of the project's DESIGN.md section 2, every dimension below. x = 0 is gauge
# W1, where the virtual piston stands; still water is 0.35 m deep.
# Paper resolution: --set particles.dp=0.0025 (2h = 6.25 mm, about 288,000
# particles). The default dp = 10 mm is a preview (about 18,000 particles).
[scene]
name = "reef-tank"
description = "Artificial reef tank, case A4 by default; preview resolution dp = 10 mm"

[time]
end = 20.0              # s (10 periods of case A4)
dt_factor = 0.2         # twice eq. (11)'s 0.1 (the paper's rule: --set time.dt_factor=0.1): a standing
                        # wave at H/dp = 8 decays alike at 0.1 and 0.2 (perf/README.md), at half the cost

[output]
snapshot_interval = 0.1       # s
diagnostics_interval = 0.05   # s

[fluid]
rho0 = 1000.0   # kg/m^3
c0 = 20.0       # m/s: 10 times the fastest breaking-wave speeds here; the paper used 50
g = 9.81        # m/s^2

[particles]
dp = 0.01               # m (paper: 0.0025)
h_over_dp = 1.5         # the paper's 2h = 6.25 mm at dp = 2.5 mm is 1.25; at H/dp = 8 a wave
                        # loses 21% of its height per wavelength with 1.25 and 13% with 1.5
                        # (perf/README.md, flat-bed flume)

[scheme]
name = "improved"

[walls]
layer_width_over_dp = 0.5
beta = 1.0

# Bed: flat to the reef toe (x = 2.0), 1:3 front slope up 0.32 m to the crown
# (x = 2.96, 0.03 m below still water), crown 1.5 m wide, 1:2 back slope to the
# bed (x = 5.10), flat to x = 5.5, then a 1:10 beach through the still-water
# line at x = 9.0, ending against a vertical wall at x = 9.5.
[[walls.line]]
name = "bed"
points = [[-0.3, 0.0], [2.0, 0.0], [2.96, 0.32], [4.46, 0.32], [5.10, 0.0], [5.5, 0.0],
          [9.5, 0.4], [9.5, 0.8]]

# The piston: a vertical wall the wave maker moves along x; water on its +x side.
[[walls.line]]
name = "paddle"
points = [[0.0, 0.8], [0.0, -0.02]]

[[water]]
name = "tank"
polygon = [[0.0, 0.0], [2.0, 0.0], [2.96, 0.32], [4.46, 0.32], [5.10, 0.0], [5.5, 0.0], [9.0, 0.35],
           [0.0, 0.35]]
surface = 0.35

[wave]
case = "A4"             # Table 1: A1 (0.02 m, 1.5 s), A2 (0.03, 2.0), A3 (0.04, 1.5), A4 (0.06, 2.0)
depth = 0.35            # m, still water at the paddle
paddle = "paddle"
ramp_periods = 2.0
drift_periods = 10.0

# Before t = 0 the lattice settles (water fills the gaps along the slopes, the
# thin layer over the crown finds its level) and the gauges are zeroed on the
# settled water: without it the tank at rest read up to 0.8 dp, with it the
# named gauges stay within dp/4 (perf/README.md, "Reef tank at rest").
[settle]
time = 6.0              # s
rate = 1.0              # 1/s

[gauges]
interval = 0.02         # s
array_spacing = 0.1     # m: gauges "x=0.100" ... for the wave height profile H(x)
array_from = 0.1
array_to = 8.5
reflection_pair = ["W2", "W3"]  # before the reef: incident and reflected waves
[[gauges.point]]
name = "W1"
x = 0.0
on_paddle = true        # reads 3 dp in front of the moving paddle, as eta_0
[[gauges.point]]
name = "W2"
x = 1.0
[[gauges.point]]
name = "W3"
x = 2.0
[[gauges.point]]
name = "W4"
x = 3.0
[[gauges.point]]
name = "W5"
x = 3.7
[[gauges.point]]
name = "W6"
x = 5.3
)toml";

constexpr const char* kWaveFlume = R"toml(# A flat-bed wave flume: the piston wave maker without the reef, for checking
# generated wave heights against the target and comparing the schemes' wave
# height loss along the flume. A 1:10 beach at the far end absorbs the waves.
[scene]
name = "wave-flume"
description = "Flat bed 0.35 m deep, piston at x = 0, 1:10 beach from x = 5 m"

[time]
end = 12.0
dt_factor = 0.1

[output]
snapshot_interval = 0.2
diagnostics_interval = 0.05

[fluid]
rho0 = 1000.0
c0 = 20.0
g = 9.81

[particles]
dp = 0.007              # m: H/dp = 8.6 for the 0.06 m wave; 50 rows over the depth
h_over_dp = 1.5         # as the reef tank

[scheme]
name = "improved"

[walls]
layer_width_over_dp = 0.5
beta = 1.0

[[walls.line]]
name = "bed"
points = [[-0.3, 0.0], [5.0, 0.0], [9.0, 0.4], [9.0, 0.8]]

[[walls.line]]
name = "paddle"
points = [[0.0, 0.8], [0.0, -0.02]]

[[water]]
name = "flume"
polygon = [[0.0, 0.0], [5.0, 0.0], [8.5, 0.35], [0.0, 0.35]]
surface = 0.35

[wave]
case = "A4"
depth = 0.35
paddle = "paddle"

[gauges]
interval = 0.02
array_spacing = 0.1
array_from = 0.1
array_to = 4.9
reflection_pair = ["W2", "G2"]   # 1 m apart: K dx = 1.8 rad for case A4
[[gauges.point]]
name = "W1"
x = 0.0
on_paddle = true        # reads 3 dp in front of the moving paddle, as eta_0
[[gauges.point]]
name = "W2"
x = 1.0
[[gauges.point]]
name = "G2"
x = 2.0
[[gauges.point]]
name = "G3"
x = 3.0
[[gauges.point]]
name = "G4"
x = 4.0
)toml";

const std::vector<BuiltinScene> kScenes = {
    {"dam-break", "collapse of a water column, a = 0.146 m (Martin & Moyce n^2 = 2)", kDamBreak},
    {"hydrostatic", "still water 0.25 m deep in a 0.5 m tank", kHydrostatic},
    {"reef-tank", "the paper's artificial reef tank, cases A1-A4 (wave.case), preview dp = 10 mm", kReefTank},
    {"wave-flume", "flat-bed flume with the piston wave maker and a 1:10 beach", kWaveFlume},
};

}  // namespace

const std::vector<BuiltinScene>& builtin_scenes() { return kScenes; }

const BuiltinScene* find_builtin(const std::string& name) {
  for (const auto& s : kScenes)
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace reefsph
