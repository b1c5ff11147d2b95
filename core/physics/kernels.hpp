/// \file kernels.hpp
/// Smoothing kernels as small value types (no storage, no loops).
///
/// - WendlandC2: the paper's eq. (3), W = alpha (1 - q/2)^4 (2q + 1), 0 <= q <= 2
///   (the paper calls it "quintic"); the "improved" scheme.
/// - CubicSpline: eq. (4), the "conventional" scheme.
///
/// q = r/h, support radius 2h. alpha normalises the kernel to unit integral:
/// Wendland C2 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D; cubic spline
/// 10/(7 pi h^2) in 2D, 1/(pi h^3) in 3D.
#pragma once

#include <algorithm>
#include <numbers>

namespace reefsph {

namespace detail {
template <class R>
constexpr R ipow(R x, int n) {
  R r = 1;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}
}  // namespace detail

/// Wendland C2 kernel, eq. (3), in D dimensions (D = 2 or 3).
template <int D>
struct WendlandC2 {
  static_assert(D == 2 || D == 3, "WendlandC2 is defined for 2D and 3D");
  double h;
  // Derived once, so the pair loops do no division: 1/h, alpha, alpha/h^2.
  double inv_h, a0, a2;

  constexpr explicit WendlandC2(double h_) : h(h_), inv_h(1.0 / h_), a0(norm(h_)), a2(norm(h_) / (h_ * h_)) {}

  static constexpr double norm(double h) {
    constexpr double pi = std::numbers::pi;
    return D == 2 ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h);
  }
  constexpr double alpha() const { return a0; }
  constexpr double support() const { return 2.0 * h; }

  /// W(r); zero outside the support. R: the arithmetic's precision (the
  /// single-precision pair loop evaluates the kernel in float).
  template <class R>
  constexpr R W(R r) const {
    const R q = r * R(inv_h);
    const R t = std::max(R(0), R(1) - R(0.5) * q);  // 0 beyond the support: no branch
    return R(a0) * detail::ipow(t, 4) * (R(2) * q + R(1));
  }
  /// dW/dr = alpha/h * (-5 q (1 - q/2)^3).
  constexpr double dWdr(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return a0 * inv_h * (-5.0 * q * t * t * t);
  }
  /// (dW/dr)/r, finite at r = 0: grad_a W_ab = F(r) * (r_a - r_b).
  template <class R>
  constexpr R F(R r) const {
    const R q = r * R(inv_h);
    const R t = std::max(R(0), R(1) - R(0.5) * q);
    return R(a2) * (R(-5) * t * t * t);
  }
};

/// Cubic B-spline kernel, eq. (4), in D dimensions (D = 2 or 3).
template <int D>
struct CubicSpline {
  static_assert(D == 2 || D == 3, "CubicSpline is defined for 2D and 3D");
  double h;
  double inv_h, a0, a2;  // 1/h, alpha, alpha/h^2

  constexpr explicit CubicSpline(double h_) : h(h_), inv_h(1.0 / h_), a0(norm(h_)), a2(norm(h_) / (h_ * h_)) {}

  static constexpr double norm(double h) {
    constexpr double pi = std::numbers::pi;
    return D == 2 ? 10.0 / (7.0 * pi * h * h) : 1.0 / (pi * h * h * h);
  }
  constexpr double alpha() const { return a0; }
  constexpr double support() const { return 2.0 * h; }

  // W and F evaluate both pieces and select, so that loops calling them
  // vectorise; the values are those of the piecewise formulas.
  template <class R>
  constexpr R W(R r) const {
    const R q = r * R(inv_h);
    const R t = std::max(R(0), R(2) - q);
    const R inner = R(a0) * (R(1) - R(1.5) * q * q + R(0.75) * q * q * q);
    const R outer = R(a0) * R(0.25) * t * t * t;
    return q <= R(1) ? inner : outer;
  }
  constexpr double dWdr(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q <= 1.0) return a0 * inv_h * (-3.0 * q + 2.25 * q * q);
    const double t = 2.0 - q;
    return a0 * inv_h * (-0.75 * t * t);
  }
  /// (dW/dr)/r. The cubic spline's gradient at r -> 0 is -3 alpha/h^2 * r/r:
  /// finite, so F is finite too.
  template <class R>
  constexpr R F(R r) const {
    const R q = r * R(inv_h);
    const R t = std::max(R(0), R(2) - q);
    const R inner = R(a2) * (R(-3) + R(2.25) * q);
    const R outer = R(a2) * (R(-0.75) * t * t / std::max(q, R(1)));
    return q <= R(1) ? inner : outer;
  }
};

}  // namespace reefsph
