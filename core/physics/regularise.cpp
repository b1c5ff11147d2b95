/// \file regularise.cpp
#include "core/physics/regularise.hpp"

#include <algorithm>
#include <cmath>

namespace reefsph {

std::array<double, 3> corrected_matrix(const Accumulator<2>& s) {
  const Renormalised r = renormalise(s.M);
  if (!r.invertible) return {1.0, 0.0, 1.0};
  const double w = std::clamp(s.den, 0.0, 1.0);
  return {w * r.L[0] + (1.0 - w), w * r.L[1], w * r.L[2] + (1.0 - w)};
}

}  // namespace reefsph
