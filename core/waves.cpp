/// \file waves.cpp
#include "core/waves.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace reefsph {

double wave_number(double omega, double depth, double g) {
  if (!(omega > 0.0) || !(depth > 0.0) || !(g > 0.0))
    throw std::invalid_argument("wave_number: omega, depth and g must be positive");
  const double k0 = omega * omega / g;  // deep-water wave number
  // Eckart (1952) as the start: K = k0 / sqrt(tanh(k0 d)), within 5% everywhere.
  double K = k0 / std::sqrt(std::tanh(k0 * depth));
  for (int i = 0; i < 50; ++i) {
    const double t = std::tanh(K * depth);
    const double f = K * t - k0;
    const double df = t + K * depth * (1.0 - t * t);
    const double dK = f / df;
    K -= dK;
    if (std::abs(dK) <= 1e-15 * K) break;
  }
  return K;
}

double piston_transfer(double K, double depth) {
  const double kd = K * depth;
  const double s = std::sinh(kd), c = std::cosh(kd);
  return 2.0 * s * s / (kd + s * c);
}

double TargetWave::omega() const { return 2.0 * std::numbers::pi / period; }

double TargetWave::ramp(double t) const {
  const double tr = ramp_periods * period;
  if (t <= 0.0) return 0.0;
  if (tr <= 0.0 || t >= tr) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t / tr));
}

double TargetWave::eta(double t) const { return 0.5 * height * std::sin(omega() * t) * ramp(t); }

std::vector<Wave> zero_upcrossing(const std::vector<double>& t, const std::vector<double>& eta, double t_from) {
  std::vector<Wave> waves;
  const std::size_t n = std::min(t.size(), eta.size());
  double mean = 0.0, count = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (t[i] >= t_from) {
      mean += eta[i];
      count += 1.0;
    }
  if (count < 3) return waves;
  mean /= count;
  double open = -1.0, hi = -INFINITY, lo = INFINITY;
  bool have_open = false;
  for (std::size_t i = 1; i < n; ++i) {
    const double a = eta[i - 1] - mean, b = eta[i] - mean;
    if (have_open) {
      hi = std::max(hi, b);
      lo = std::min(lo, b);
    }
    if (a < 0.0 && b >= 0.0) {
      const double tc = t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a);
      if (have_open && open >= t_from) waves.push_back({open, hi - lo, tc - open});
      have_open = true;
      open = tc;
      hi = b;
      lo = b;
    }
  }
  return waves;
}

}  // namespace reefsph
