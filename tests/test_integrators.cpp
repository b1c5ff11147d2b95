// The integrators (core/physics/integrators.hpp) on a harmonic oscillator,
// x'' = -omega^2 x, whose exact solution is known: the global error after a
// fixed time must fall by 2 when dt halves for symplectic Euler (first
// order) and by 4 for the leap-frog (second order). The schemes run exactly
// these step sequences on their particle passes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/physics/integrators.hpp"

using namespace reefsph;

namespace {

constexpr double kOmega = 2.0 * std::numbers::pi;  // period 1

// One degree of freedom standing for every particle: position x, velocity
// v, rate a = -omega^2 x; "density" r with rate D = -v (so r + x stays
// constant along the exact flow), to exercise the density steps as well.
struct Oscillator {
  double x = 1.0, v = 0.0, a = 0.0;
  double r = 0.0, D = 0.0;
  double vh = 0.0, rh = 0.0;  // leap-frog half-step values
  // Symplectic Euler's steps.
  void forces() { a = -kOmega * kOmega * x; }
  void kick(double dt) { v += dt * a; }
  void continuity() { D = -v; }
  void compress(double dt) { r += dt * D; }
  void drift(double dt) { x += dt * v; }
  // The leap-frog's.
  void rates() {
    a = -kOmega * kOmega * x;
    D = -v;
  }
  void start_half() {
    vh = v;
    rh = r;
  }
  void kick_half(double k) {
    vh += k * a;
    rh += k * D;
  }
  void drift_half(double dt) { x += dt * vh; }
  void estimate(double h) {
    v = vh + h * a;
    r = rh + h * D;
  }
};

// |x(T) - cos(omega T)| after integrating to T = 2 1/8 periods with n steps.
// T is away from a turning point on purpose: at x = +-1 a phase error
// changes x only to second order and would hide the integrator's order.
template <class Step>
double position_error(int n, Step&& step) {
  constexpr double T = 2.125;
  Oscillator o;
  const double dt = T / n;
  for (int k = 0; k < n; ++k) step(o, dt, k == 0);
  return std::abs(o.x - std::cos(kOmega * T));
}

}  // namespace

TEST(Integrators, SymplecticEulerIsFirstOrder) {
  auto se = [](Oscillator& o, double dt, bool) { SymplecticEuler::step(o, dt); };
  const double e1 = position_error(2000, se), e2 = position_error(4000, se);
  // First order: e ~ C dt, so halving dt halves the error (to within the
  // next term, O(dt) relative: 2 +- 5% at these steps).
  EXPECT_NEAR(e1 / e2, 2.0, 0.1) << e1 << " " << e2;
  EXPECT_LT(e1, 0.1);
}

TEST(Integrators, LeapFrogIsSecondOrder) {
  auto lf = [](Oscillator& o, double dt, bool first) { LeapFrog::step(o, dt, first); };
  const double e1 = position_error(2000, lf), e2 = position_error(4000, lf);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2) << e1 << " " << e2;
  EXPECT_LT(e1, 1e-3);
}

TEST(Integrators, SymplecticEulerKeepsTheOscillatorsEnergyBounded) {
  // A symplectic map conserves a modified energy: over 100 periods the
  // energy error stays of order omega dt and does not grow (a non-symplectic
  // Euler would gain energy every step, e^(omega^2 dt t) over the run).
  Oscillator o;
  const double dt = 1e-3;
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    SymplecticEuler::step(o, dt);
    const double e = 0.5 * o.v * o.v + 0.5 * kOmega * kOmega * o.x * o.x;
    worst = std::max(worst, std::abs(e / (0.5 * kOmega * kOmega) - 1.0));
  }
  EXPECT_LT(worst, 2.0 * kOmega * dt);
}
