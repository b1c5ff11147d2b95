/// \file state.hpp
/// The whole simulation state in one place: what a checkpoint writes and a
/// restart reads back. Everything else (cell lists, wall lists, scratch) is
/// derived from it and the scene.
#pragma once

#include "core/particles.hpp"

namespace reefsph {

struct SimState {
  ParticleSet<2> particles;  // includes the schemes' half-step columns
  double time = 0.0;         // s
  long step = 0;
};

}  // namespace reefsph
