/// \file integrators.hpp
/// The two time integrators of the paper's schemes as named sequences of
/// steps. A System supplies the steps (a scheme's passes over the particles,
/// or a test oscillator); the integrator fixes only their order:
///   - rate evaluations: forces() and continuity() (symplectic Euler), or
///     rates(), both at once (leap-frog);
///   - kicks: velocities and densities advanced by dt times their rates;
///   - drifts: positions advanced by dt times a velocity.
/// tests/test_integrators.cpp measures the order of each on an oscillator.
#pragma once

namespace reefsph {

/// Symplectic Euler, the paper's sec. 2.2: (1) F^n from r^n, v^n, rho^n,
/// p^n; (2) v^{n+1} = v^n + dt F^n; (3) D^{n+1} from r^n and v^{n+1};
/// (4) rho^{n+1} = rho^n + dt D^{n+1}; (5) r^{n+1} = r^n + dt v^{n+1}.
/// Both rate passes see r^n, so one neighbour structure serves both. First
/// order in dt, symplectic.
struct SymplecticEuler {
  static constexpr const char* name = "symplectic-euler";
  template <class System>
  static void step(System& s, double dt) {
    s.forces();      // (1)
    s.kick(dt);      // (2)
    s.continuity();  // (3)
    s.compress(dt);  // (4), then the equation of state
    s.drift(dt);     // (5)
  }
};

/// Leap-frog in the SPHysics style, one fused rate pass per step: F^n, D^n
/// from r^n and the synchronised estimates v^n, rho^n; then
/// v^{n+1/2} = v^{n-1/2} + dt F^n (v^0 + dt/2 F^0 at the first step),
/// likewise rho; r^{n+1} = r^n + dt v^{n+1/2}; and the estimates
/// v^{n+1} = v^{n+1/2} + dt/2 F^n, rho^{n+1} = rho^{n+1/2} + dt/2 D^n that
/// the next pass uses. Second order in dt for the positions.
struct LeapFrog {
  static constexpr const char* name = "leap-frog";
  template <class System>
  static void step(System& s, double dt, bool first) {
    s.rates();
    if (first) s.start_half();  // v^{-1/2} := v^0, rho^{-1/2} := rho^0
    s.kick_half(first ? 0.5 * dt : dt);
    s.drift_half(dt);
    s.estimate(0.5 * dt);  // then the equation of state
  }
};

}  // namespace reefsph
