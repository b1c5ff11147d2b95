/// \file state.hpp
/// The whole simulation state in one place: what a checkpoint writes and a
/// restart reads back. Everything else (cell lists, wall lists, scratch) is
/// derived from it and the scene.
#pragma once

#include <vector>

#include "core/particles/particles.hpp"

namespace reefsph {

/// The wave paddle (eq. 14): displacement from its scene position, velocity,
/// and the two elevations its law used at the last step.
struct PaddleState {
  double x = 0.0;      // m
  double v = 0.0;      // m/s
  double eta_d = 0.0;  // target elevation, m
  double eta_0 = 0.0;  // simulated elevation in front of the paddle, m
};

struct SimState {
  ParticleSet<2> particles;  // includes the schemes' half-step columns
  double time = 0.0;         // s
  long step = 0;
  PaddleState paddle;
  /// Still-water readings subtracted from the gauges (scene order) and from
  /// eta_0: zero unless [settle] zeroed them, as gauges are zeroed in a lab
  /// flume at rest before a test, m.
  std::vector<double> gauge_zero;
  double eta0_zero = 0.0;
};

}  // namespace reefsph
