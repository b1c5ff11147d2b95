/// \file regularise.hpp
/// Particle regularisation: what a particle's renormalisation sums
/// (RenormalisationSums in pair_terms.hpp) say about its neighbourhood, and
/// the particle shift they ask for.
///
/// With V_b = m_b / rho_b and M_a = sum V_b (r_b - r_a) (x) grad_a W_ab:
/// - L_a = M_a^{-1} (Bonet & Lok 1999) makes sum V_b (f_b - f_a) L_a grad W_ab
///   exact for any linear f: the renormalised density gradient G_a of
///   Antuono et al.'s density diffusion;
/// - lambda_a, the smallest eigenvalue of M_a, is 1 for a full, regular
///   support and falls towards 0.4 on the free surface (Marrone et al. 2010);
/// - n_a = -L_a grad C_a / |L_a grad C_a|, grad C_a = sum V_b grad_a W_ab, is
///   the outward normal of the free surface near it;
/// - the shift dr_a = -A h U dt (grad C_a + R T_a), T_a = sum V_b
///   (W_ab/W(dp))^4 grad_a W_ab, moves particles down the concentration
///   gradient, from crowded to sparse places. Lind et al. (2012) with
///   Skillen et al.'s coefficient: R = 0, A = 2; delta-plus (Sun et al.
///   2017): R = 0.2, A = 4 (their CFL Ma (2h)^2 is 4 h U dt). Both take U as
///   the particle's own speed |v_a|. Sun et al. take one U for the whole
///   fluid, its largest speed: in a standing wave at H/dp = 8 a few particles
///   jittering in the wall corners reached 1.1 m/s, seven times the wave's
///   orbital speed, so every particle shifted seven times too far and the run
///   failed at 0.3 s; with the local speed it does not. Near the free surface
///   (lambda_a below a threshold) only the part along the surface is kept,
///   (I - n n) dr, so the surface does not diffuse outwards; next to walls
///   the part into the wall is dropped (Walls::keep_off).
///
/// Kernel gradient correction (scheme.gradient_correction) replaces grad_a W_ab
/// in the pressure term of eq. (5) and in continuity (9) by (L~_a + L~_b)/2
/// grad_a W_ab (PressureCorrected, ContinuityCorrected in pair_terms.hpp),
/// with the blended matrix L~_a = w_a L_a + (1 - w_a) I, w_a = min(1, Gamma_a),
/// Gamma_a = sum V_b W_ab (self and wall images included): 1 where the
/// support is full, 0.75 on the top row of a still lattice (which lies dp/2
/// under the surface). Bonet & Lok's L alone grows without bound where the
/// support empties (M turns singular); weighting it by how complete the
/// support is keeps the correction where L is well defined. (Schulze et al.
/// 2025 also weight their correction by the kernel support; this weight is
/// ours.) Measured in perf/waves.md: the option does not pay in the standing
/// wave, and delta-plus does not use it.
///
/// The shift changes positions only (the fields are not corrected for it: a
/// shift is about 1e-3 dp per step), and it is applied in symplectic Euler's
/// drift, r^{n+1} = r^n + dt v^{n+1} + dr, with the sums taken at r^n.
#pragma once

#include <array>
#include <cmath>

#include "core/geometry/vec.hpp"
#include "core/physics/pair_terms.hpp"

namespace reefsph {

/// A particle's renormalisation matrix, inverted.
struct Renormalised {
  double lambda = 1.0;      // smallest eigenvalue of M
  double L[3] = {1, 0, 1};  // M^{-1} (xx, xy, yy); the identity when M is near singular
  bool invertible = true;   // M well enough conditioned to invert (lambda >= kMinLambda)
  static constexpr double kMinLambda = 0.1;
  Vec2 apply(const double v[2]) const { return {L[0] * v[0] + L[1] * v[1], L[1] * v[0] + L[2] * v[1]}; }
};

/// Smallest eigenvalue and inverse of the symmetric M = [[xx, xy], [xy, yy]].
[[gnu::always_inline]] inline Renormalised renormalise(const double M[3]) {
  Renormalised r;
  const double a = M[0], b = M[1], c = M[2];
  const double half_diff = 0.5 * (a - c);
  r.lambda = 0.5 * (a + c) - std::sqrt(half_diff * half_diff + b * b);
  r.invertible = r.lambda >= Renormalised::kMinLambda;
  if (r.invertible) {
    const double inv_det = 1.0 / (a * c - b * b);
    r.L[0] = c * inv_det;
    r.L[1] = -b * inv_det;
    r.L[2] = a * inv_det;
  }
  return r;
}

/// How a particle shifts (scheme.shifting and its keys).
struct ShiftRule {
  double coefficient = 0.0;     // A
  double tensile = 0.0;         // R: 0 (Lind), 0.2 (delta-plus)
  double h = 0.0;               // smoothing length, m
  double surface_lambda = 0.0;  // below it the shift is only tangential
  double max_shift = 0.0;       // m
};

/// The shift of one particle for a step of speed_dt = U dt (m), from its sums.
inline Vec2 particle_shift(const ShiftRule& rule, const Accumulator<2>& s, const Renormalised& r, double speed_dt) {
  const double k = -rule.coefficient * rule.h * speed_dt;
  Vec2 dr(k * (s.gc[0] + rule.tensile * s.gt[0]), k * (s.gc[1] + rule.tensile * s.gt[1]));
  if (r.lambda < rule.surface_lambda) {
    const Vec2 n = -r.apply(s.gc);
    const double len = n.norm();
    if (len > 0.0) {
      const Vec2 u = n / len;
      dr -= dr.dot(u) * u;
    }
  }
  const double len = dr.norm();
  if (len > rule.max_shift) dr *= rule.max_shift / len;
  return dr;
}

/// The blended corrected-gradient matrix L~ (xx, xy, yy) from a particle's
/// renormalisation sums and its Shepard sums (sums.den = Gamma); the identity
/// where M cannot be inverted.
std::array<double, 3> corrected_matrix(const Accumulator<2>& sums);

/// The renormalised density gradient G_a = L_a sum V_b (rho_b - rho_a) grad W_ab,
/// or zero where M cannot be inverted (isolated particles: the diffusion then
/// falls back to Molteni & Colagrossi's form for them).
inline Vec2 density_gradient(const Accumulator<2>& s, const Renormalised& r) {
  if (!r.invertible) return Vec2::Zero();
  return r.apply(s.gr);
}

}  // namespace reefsph
