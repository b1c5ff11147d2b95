/// \file pair_terms.hpp
/// Per-pair physical terms of the two schemes (Suwa, Nakagawa & Murakami):
///
/// | term                      | equation | scheme                         |
/// |---------------------------|----------|--------------------------------|
/// | PressureEnergyConsistent  | (5)      | improved                       |
/// | PressureSymmetric         | (7)      | conventional                   |
/// | ArtificialViscosity       | (5)-(7)  | both, Pi = beta phi^2/rho_ab   |
/// | LaminarViscosity          | (8)      | conventional (Cleary 1998)     |
/// | Continuity                | (9)      | both                           |
/// | DensityDiffusion          | -        | option (Fourtakas et al. 2019) |
/// | ShepardSums               | (12)     | both, every N steps            |
/// | HydrostaticShepardSums    | (12)     | option: hydrostatic part kept  |
/// | DeltaDiffusion            | -        | option: Molteni & Colagrossi   |
/// |                           |          | 2009, Antuono et al. 2010      |
/// | RenormalisationSums       | -        | option: the sums regularise.hpp|
/// |                           |          | turns into L, lambda, shifts   |
/// | AntiClusteringSum         | -        | option: delta-plus shifting's  |
/// |                           |          | tensile part (Sun et al. 2017) |
/// | PressureCorrected         | (5)      | option: eq. (5) with the kernel|
/// |                           |          | gradient corrected (Bonet-Lok) |
/// | ContinuityCorrected       | (9)      | option: the same for eq. (9)   |
///
/// Conventions: a is the particle being updated, b its neighbour,
/// dx = r_a - r_b, grad_a W_ab = F dx with F = (dW/dr)/r (negative), and
/// v_ab = v_a - v_b. Each term adds its share to an Accumulator; the loop over
/// neighbours is written once (pair_loop.hpp) and takes the terms as a
/// parameter. Every gradient term gives zero for b = a (dx = 0), so the loops
/// need not exclude the particle itself; ShepardSums must include it.
///
/// Artificial viscosity sign (docs/design.md, section 1): implemented as
/// -sum m_b Pi_ab grad_a W_ab with Pi_ab = beta phi^2 / rho_ab for
/// approaching pairs (r_ab . v_ab < 0), which is dissipative.
#pragma once

#include <algorithm>
#include <tuple>
#include <type_traits>
#include <utility>

#include "core/geometry/vec.hpp"
#include "core/particles/particles.hpp"

/// Pair terms are inlined into the loops' block evaluation whatever the
/// compiler's size heuristics say: a call per pair stops the loop over a
/// block from vectorising. (With the wall images' loop a second caller of the
/// block summer, GCC stopped inlining them and the pair passes ran 2.3 times
/// slower.)
#define REEFSPH_PAIR_TERM [[gnu::always_inline]] inline

namespace reefsph {

/// Raw column pointers a pass reads (owned and halo particles alike). R is
/// the pair arithmetic's precision: double (the particles' own columns) or
/// float (a cell's candidates staged in single precision, pair_loop.hpp).
template <int D, class R = double>
struct FieldView {
  using Real = R;
  const R* x[D];
  const R* v[D];
  const R* rho;
  const R* p;                   // null where the set holds no pressure column: eq. (10) of rho, pressure()
  const R* m;                   // null where every particle weighs the same (m0) or the masses are float (m_f): mass()
  const R* grho[D];             // renormalised density gradient (DeltaDiffusion with the Antuono correction)
  const R* L[D * (D + 1) / 2];  // corrected-gradient matrix (PressureCorrected), entries as kSym
  const float* grho_f[D];       // grho in float, grho null, when its columns are (single-precision pairs)
  const float* m_f;             // the masses in float, m null, when their column is (single-precision pairs)
  R m0;                         // every particle's mass, where m and m_f are null
  R c2, rho0;                   // eq. (10), p = c2 (rho - rho0), where p is null

  /// Particle b's mass and pressure, as the terms read them: the columns'
  /// values (a float mass widened), or the uniform mass and eq. (10) of the
  /// density (the values the columns would hold, to the bit: every pressure
  /// is eq10_pressure()'s).
  /// A float view is a cell's staged candidates, which always carry both
  /// (StagedCandidates fills them), so it reads them without a test.
  REEFSPH_PAIR_TERM R mass(int b) const {
    if constexpr (std::is_same_v<R, float>)
      return m[b];
    else
      return m ? m[b] : m_f ? static_cast<R>(m_f[b]) : m0;
  }
  REEFSPH_PAIR_TERM R pressure(int b) const {
    if constexpr (std::is_same_v<R, float>)
      return p[b];
    else
      return p ? p[b] : eq10_pressure(rho[b], c2, rho0);
  }
};

/// Geometry of one pair, computed once by the loop and shared by all terms.
template <int D, class R = double>
struct PairGeom {
  R dx[D];  // r_a - r_b
  R r2;     // |dx|^2
  R F;      // (dW/dr)/r
  R W;      // W(r) (only filled when a term needs it)
};

/// Which columns of a FieldView a term reads besides the positions (its
/// `inputs`), so that a loop staging a cell's candidates copies only those.
enum TermInput : unsigned { kInV = 1u, kInRho = 2u, kInP = 4u, kInM = 8u, kInGrho = 16u, kInL = 32u };

/// Which Accumulator fields a term writes (its `outputs`), so that the loops
/// sum only those.
/// kOutGeometry: M, gc and gr; kOutTensile: gt.
enum TermOutput : unsigned { kOutAcc = 1u, kOutDrho = 2u, kOutShepard = 4u, kOutGeometry = 8u, kOutTensile = 16u };

/// Independent entries of a symmetric D x D matrix: xx, xy, yy in 2D;
/// xx, xy, xz, yy, yz, zz in 3D.
template <int D>
constexpr int kSym = D*(D + 1) / 2;

/// What a pass accumulates for particle a (R: one pair's share in the
/// pair arithmetic's precision; a particle's sums are always double).
template <int D, class R = double>
struct Accumulator {
  R a[D] = {};  // acceleration
  R drho = 0;   // density rate
  R num = 0;    // Shepard numerator  sum m_b W_ab
  R den = 0;    // Shepard denominator sum m_b/rho_b W_ab
  // RenormalisationSums (kOutGeometry) and AntiClusteringSum (kOutTensile),
  // with V_b = m_b / rho_b:
  R M[kSym<D>] = {};  // sum V_b (r_b - r_a) (x) grad_a W_ab, symmetric
  R gc[D] = {};       // sum V_b grad_a W_ab (gradient of the particle concentration)
  R gr[D] = {};       // sum V_b (rho_b - rho_a) grad_a W_ab
  R gt[D] = {};       // sum V_b (W_ab / W(dp))^n grad_a W_ab (anti-clustering part of delta-plus shifting)
};

/// Eq. (5), first term: -sum m_b (p_a + p_b)/(rho_a rho_b) grad_a W_ab.
template <int D>
struct PressureEnergyConsistent {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;
  static constexpr unsigned inputs = kInRho | kInP | kInM;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    const R s = -f.mass(b) * (f.pressure(a) + f.pressure(b)) / (f.rho[a] * f.rho[b]) * g.F;
    for (int d = 0; d < D; ++d) acc.a[d] += s * g.dx[d];
  }
};

/// Index of entry (i, j) of a symmetric D x D matrix stored as kSym entries.
template <int D>
constexpr int sym_index(int i, int j) {
  if (i > j) std::swap(i, j);
  return i * D - i * (i - 1) / 2 + (j - i);
}

/// (L_a + L_b) dx for the corrected terms: twice the pair's mean matrix
/// times r_a - r_b.
template <int D, class R>
REEFSPH_PAIR_TERM void pair_matrix_times_dx(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                            R (&out)[D]) {
  for (int i = 0; i < D; ++i) {
    out[i] = 0;
    for (int j = 0; j < D; ++j) {
      const int k = sym_index<D>(i, j);
      out[i] += (f.L[k][a] + f.L[k][b]) * g.dx[j];
    }
  }
}

/// Eq. (5)'s pressure term with the kernel gradient corrected (scene key
/// scheme.gradient_correction): -sum m_b (p_a + p_b)/(rho_a rho_b)
/// (L_a + L_b)/2 grad_a W_ab, with L the blended Bonet-Lok matrix of each
/// particle (regularise.hpp). The pair's matrix is the mean of both
/// particles', so the pair forces stay equal and opposite and momentum is
/// conserved; with L = I it is eq. (5) itself.
template <int D>
struct PressureCorrected {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;
  static constexpr unsigned inputs = kInRho | kInP | kInM | kInL;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    const R s = R(-0.5) * f.mass(b) * (f.pressure(a) + f.pressure(b)) / (f.rho[a] * f.rho[b]) * g.F;
    R ldx[D];
    pair_matrix_times_dx(f, a, b, g, ldx);
    for (int i = 0; i < D; ++i) acc.a[i] += s * ldx[i];
  }
};

/// Eq. (9) with the same corrected gradient as PressureCorrected:
/// d rho_a/dt = sum m_b v_ab . (L_a + L_b)/2 grad_a W_ab. Pressure and
/// continuity must share the gradient: the work the pressure forces do is
/// then what the continuity equation stores as compression, as with the
/// plain pair (5) and (9); correcting the momentum equation alone fed a
/// standing wave 2.5 times its energy in five periods.
template <int D>
struct ContinuityCorrected {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutDrho;
  static constexpr unsigned inputs = kInV | kInM | kInL;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    R ldx[D];
    pair_matrix_times_dx(f, a, b, g, ldx);
    R rv = 0;
    for (int i = 0; i < D; ++i) rv += ldx[i] * (f.v[i][a] - f.v[i][b]);
    acc.drho += R(0.5) * f.mass(b) * rv * g.F;
  }
};

/// Eq. (7), pressure part: -sum m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab.
template <int D>
struct PressureSymmetric {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;
  static constexpr unsigned inputs = kInRho | kInP | kInM;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    const R s = -f.mass(b) * (f.pressure(a) / (f.rho[a] * f.rho[a]) + f.pressure(b) / (f.rho[b] * f.rho[b])) * g.F;
    for (int d = 0; d < D; ++d) acc.a[d] += s * g.dx[d];
  }
};

/// Artificial viscosity of eqs. (5)-(7): Pi = beta phi^2 / rho_ab with
/// phi = h (r_ab . v_ab)/(r^2 + eta^2) for approaching pairs, eq. (6).
template <int D>
struct ArtificialViscosity {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;
  static constexpr unsigned inputs = kInV | kInRho | kInM;
  double beta;  // beta_av, 0.1 in the paper
  double h;     // smoothing length, m
  double eta2;  // softening eta^2 = 0.01 h^2, m^2
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    R rv = 0;
    for (int d = 0; d < D; ++d) rv += g.dx[d] * (f.v[d][a] - f.v[d][b]);
    // phi = 0 for separating pairs; written without a branch so that the
    // loops over pairs vectorise.
    const R phi = R(h) * std::min(rv, R(0)) / (g.r2 + R(eta2));
    const R pi_ab = R(beta) * phi * phi / (R(0.5) * (f.rho[a] + f.rho[b]));
    const R s = -f.mass(b) * pi_ab * g.F;
    for (int d = 0; d < D; ++d) acc.a[d] += s * g.dx[d];
  }
};

/// Cleary's laminar viscosity, eq. (8), for one fluid of viscosity mu:
/// Pi_ab = -xi/(rho_a rho_b) (4 mu mu/(mu + mu)) (v_ab . r_ab)/(r^2 + eta^2),
/// acting on approaching and separating pairs.
template <int D>
struct LaminarViscosity {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutAcc;
  static constexpr unsigned inputs = kInV | kInRho | kInM;
  double xi;    // 4.96333 (Cleary 1998)
  double mu;    // dynamic viscosity, Pa s
  double eta2;  // m^2
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    R rv = 0;
    for (int d = 0; d < D; ++d) rv += g.dx[d] * (f.v[d][a] - f.v[d][b]);
    const R pi_ab = R(-xi) / (f.rho[a] * f.rho[b]) * R(2.0 * mu) * rv / (g.r2 + R(eta2));
    const R s = -f.mass(b) * pi_ab * g.F;
    for (int d = 0; d < D; ++d) acc.a[d] += s * g.dx[d];
  }
};

/// Eq. (9): d rho_a/dt = sum m_b (v_a - v_b) . grad_a W_ab.
template <int D>
struct Continuity {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutDrho;
  static constexpr unsigned inputs = kInV | kInM;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    R rv = 0;
    for (int d = 0; d < D; ++d) rv += g.dx[d] * (f.v[d][a] - f.v[d][b]);
    acc.drho += f.mass(b) * rv * g.F;
  }
};

/// Density diffusion with the hydrostatic part removed (Fourtakas et al.
/// 2019, DualSPHysics "DDT 2"), for the linear equation of state (10):
/// d rho_a/dt += delta h c0 sum_b 2 V_b F [(rho_a - rho_b) - (rho^H_a - rho^H_b)],
/// rho^H_a - rho^H_b = rho0 (g . r_ab)/c0^2. Zero on a hydrostatic field.
template <int D>
struct DensityDiffusion {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutDrho;
  static constexpr unsigned inputs = kInRho | kInM;
  double delta;  // 0.1
  double h;
  double c0;
  double rho0;
  Vec<D> g;  // gravity vector, m/s^2
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& geo,
                                    Accumulator<D, R>& acc) const {
    R gr = 0;
    for (int d = 0; d < D; ++d) gr += R(g[d]) * geo.dx[d];
    const R drho_h = R(rho0) * gr / R(c0 * c0);
    const R vb = f.mass(b) / f.rho[b];
    acc.drho += R(delta) * R(h) * R(c0) * R(2) * vb * geo.F * ((f.rho[a] - f.rho[b]) - drho_h);
  }
};

/// Density diffusion of delta-SPH in the continuity equation:
/// d rho_a/dt += delta h c0 sum_b psi_ab . grad_a W_ab V_b, with
///   psi_ab = 2 (rho_b - rho_a) (r_b - r_a)/|r_ab|^2            (Molteni & Colagrossi 2009)
///   psi_ab = 2 (rho_b - rho_a) (r_b - r_a)/|r_ab|^2 - (G_a + G_b) (Antuono et al. 2010)
/// where G is the renormalised density gradient (regularise.hpp). Per pair
/// psi . grad W = 2 (rho_a - rho_b) F - F (G_a + G_b) . dx. The corrected form
/// vanishes on any linear density field, so also on the hydrostatic one and
/// where the kernel is cut by the free surface; the plain form does not.
/// Corrected: Antuono's form (a template parameter, not a flag, so that the
/// loop over a block has no branch around the gradients' loads and vectorises).
template <int D, bool Corrected>
struct DeltaDiffusion {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutDrho;
  static constexpr unsigned inputs = kInRho | kInM | (Corrected ? kInGrho : 0u);
  static constexpr bool corrected = Corrected;
  double delta;  // 0.1
  double h;
  double c0;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& geo,
                                    Accumulator<D, R>& acc) const {
    R gdx = 0;
    if constexpr (Corrected)
      for (int d = 0; d < D; ++d) gdx += (f.grho[d][a] + f.grho[d][b]) * geo.dx[d];
    share(f, a, b, geo, gdx, acc);
  }
  /// The pair's share given gdx = (G_a + G_b) . dx (zero uncorrected).
  template <class R>
  REEFSPH_PAIR_TERM void share(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& geo, R gdx,
                               Accumulator<D, R>& acc) const {
    const R vb = f.mass(b) / f.rho[b];
    acc.drho += R(delta) * R(h) * R(c0) * vb * geo.F * (R(2) * (f.rho[a] - f.rho[b]) - gdx);
  }
};

/// The sums of particle regularisation (regularise.hpp): the renormalisation
/// matrix M_a = sum V_b (r_b - r_a) (x) grad_a W_ab (the identity for a full,
/// regular support), the concentration gradient and the raw density gradient.
template <int D>
struct RenormalisationSums {
  static constexpr bool needs_W = false;
  static constexpr unsigned outputs = kOutGeometry;
  static constexpr unsigned inputs = kInRho | kInM;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    const R vb = f.mass(b) / f.rho[b];
    const R vf = vb * g.F;  // grad_a W_ab V_b = vf dx
    int k = 0;
    for (int i = 0; i < D; ++i)
      for (int j = i; j < D; ++j) acc.M[k++] -= vf * g.dx[i] * g.dx[j];
    const R dr = f.rho[b] - f.rho[a];
    for (int d = 0; d < D; ++d) {
      acc.gc[d] += vf * g.dx[d];
      acc.gr[d] += dr * vf * g.dx[d];
    }
  }
};

/// The anti-clustering sum of delta-plus shifting (Sun et al. 2017),
/// T_a = sum V_b (W_ab / W(dp))^4 grad_a W_ab: a term of its own, so that
/// the passes of a scene that shifts otherwise (Lind's shift, or none) pay
/// neither it nor the kernel value W it needs.
template <int D>
struct AntiClusteringSum {
  static constexpr bool needs_W = true;
  static constexpr unsigned outputs = kOutTensile;
  static constexpr unsigned inputs = kInRho | kInM;
  double inv_wdp;  // 1 / W(dp)
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    const R vf = f.mass(b) / f.rho[b] * g.F;
    const R q = g.W * R(inv_wdp), q2 = q * q;
    for (int d = 0; d < D; ++d) acc.gt[d] += q2 * q2 * vf * g.dx[d];
  }
};

/// Eq. (12) sums: sum m_b W_ab and sum (m_b/rho_b) W_ab, self included.
template <int D>
struct ShepardSums {
  static constexpr bool needs_W = true;
  static constexpr unsigned outputs = kOutShepard;
  static constexpr unsigned inputs = kInRho | kInM;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    acc.num += f.mass(b) * g.W;
    acc.den += f.mass(b) / f.rho[b] * g.W;
  }
};

/// Eq. (12) with the hydrostatic part removed (an option, not the paper's):
/// rho_a = sum V_b W_ab (rho_b + rho0 (g . r_ab)/c0^2) / sum V_b W_ab, i.e. the
/// neighbours' densities are first carried to a's depth along the hydrostatic
/// profile of eq. (10). On a hydrostatic field it returns rho_a exactly, also
/// where the kernel is cut by the free surface or a wall, which the plain
/// filter biases (one-sided averages).
template <int D>
struct HydrostaticShepardSums {
  static constexpr bool needs_W = true;
  static constexpr unsigned outputs = kOutShepard;
  static constexpr unsigned inputs = kInRho | kInM;
  double rho0;
  double c0;
  Vec<D> g;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int, int b, const PairGeom<D, R>& geo,
                                    Accumulator<D, R>& acc) const {
    R gr = 0;
    for (int d = 0; d < D; ++d) gr += R(g[d]) * geo.dx[d];
    const R vw = f.mass(b) / f.rho[b] * geo.W;
    acc.num += f.mass(b) * geo.W + vw * R(rho0) * gr / R(c0 * c0);
    acc.den += vw;
  }
};

/// A fixed composition of terms applied to every pair, in order.
template <int D, class... Terms>
struct TermList {
  static constexpr bool needs_W = (Terms::needs_W || ...);
  static constexpr unsigned outputs = (Terms::outputs | ...);
  static constexpr unsigned inputs = (Terms::inputs | ... | 0u);
  std::tuple<Terms...> terms;
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& g,
                                    Accumulator<D, R>& acc) const {
    apply(std::index_sequence_for<Terms...>{}, f, a, b, g, acc);
  }

 private:
  template <std::size_t... I, class R>
  REEFSPH_PAIR_TERM void apply(std::index_sequence<I...>, const FieldView<D, R>& f, int a, int b,
                               const PairGeom<D, R>& g, Accumulator<D, R>& acc) const {
    (std::get<I>(terms)(f, a, b, g, acc), ...);
  }
};

/// Antuono's diffusion reading the density gradients from float columns
/// (FieldView::grho_f) in the double loop, which a crowded cell of the
/// single-precision loop runs: the same sum as DeltaDiffusion<D, true> on
/// double columns holding the float values.
template <int D>
struct DeltaDiffusionFloatGradients : DeltaDiffusion<D, true> {
  template <class R>
  REEFSPH_PAIR_TERM void operator()(const FieldView<D, R>& f, int a, int b, const PairGeom<D, R>& geo,
                                    Accumulator<D, R>& acc) const {
    R gdx = 0;
    for (int d = 0; d < D; ++d) gdx += (R(f.grho_f[d][a]) + R(f.grho_f[d][b])) * geo.dx[d];
    this->share(f, a, b, geo, gdx, acc);
  }
};

/// A term, or a list of them, with Antuono's diffusion reading float
/// gradients (of()); every other term as it is.
template <class T>
struct WithFloatGradients {
  using type = T;
  static const T& of(const T& t) { return t; }
};
template <int D>
struct WithFloatGradients<DeltaDiffusion<D, true>> {
  using type = DeltaDiffusionFloatGradients<D>;
  static type of(const DeltaDiffusion<D, true>& t) { return {t}; }
};
template <int D, class... Terms>
struct WithFloatGradients<TermList<D, Terms...>> {
  using type = TermList<D, typename WithFloatGradients<Terms>::type...>;
  static type of(const TermList<D, Terms...>& list) {
    return {std::apply(
        [](const auto&... t) {
          return std::tuple<typename WithFloatGradients<Terms>::type...>{WithFloatGradients<Terms>::of(t)...};
        },
        list.terms)};
  }
};

/// `list` with `term` appended.
template <int D, class... Terms, class Term>
TermList<D, Terms..., Term> append(const TermList<D, Terms...>& list, const Term& term) {
  return {std::tuple_cat(list.terms, std::tuple<Term>{term})};
}

}  // namespace reefsph
