/// \file vec.hpp
/// Small fixed-size vectors for geometry and per-particle algebra.
#pragma once

#include <Eigen/Core>

namespace reefsph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

using Vec2 = Vec<2>;

}  // namespace reefsph
