// Kernel unit tests: normalisation, lattice moments (2D and 3D), derivative
// against finite differences, for Wendland C2 (eq. 3) and the cubic spline (eq. 4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/physics/kernels.hpp"

using namespace reefsph;

namespace {

// Integral of W over the plane / space by radial quadrature (midpoint rule,
// 200000 shells): 2 pi int W r dr in 2D, 4 pi int W r^2 dr in 3D.
template <class K, int D>
double radial_integral(const K& k) {
  const int n = 200000;
  const double dr = k.support() / n;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    s += k.W(r) * (D == 2 ? 2.0 * std::numbers::pi * r : 4.0 * std::numbers::pi * r * r) * dr;
  }
  return s;
}

// Lattice moments around a point x0 offset from the lattice nodes:
// m0 = sum V W, m1_i = sum V (x_b - x0)_i W, g0_i = sum V dW/dx0_i,
// g1_ij = sum V (x_b - x0)_i dW/dx0_j, with W = W(x0 - x_b).
template <int D, class K>
void lattice_moments(const K& k, double dp, const double* offset, double& m0, double* m1, double* g0, double (*g1)[3]) {
  const int n = static_cast<int>(std::ceil(k.support() / dp)) + 2;
  const double vol = std::pow(dp, D);
  m0 = 0.0;
  for (int i = 0; i < D; ++i) {
    m1[i] = g0[i] = 0.0;
    for (int j = 0; j < D; ++j) g1[i][j] = 0.0;
  }
  int idx[3] = {-n, -n, -n};
  while (true) {
    double y[3] = {0, 0, 0}, r2 = 0.0;  // y = x0 - x_b
    for (int d = 0; d < D; ++d) {
      y[d] = offset[d] - idx[d] * dp;
      r2 += y[d] * y[d];
    }
    const double r = std::sqrt(r2);
    const double w = k.W(r), f = k.F(r);
    m0 += vol * w;
    for (int i = 0; i < D; ++i) {
      m1[i] += vol * (-y[i]) * w;
      g0[i] += vol * f * y[i];
      for (int j = 0; j < D; ++j) g1[i][j] += vol * (-y[i]) * f * y[j];
    }
    int d = 0;
    while (d < D && ++idx[d] > n) idx[d++] = -n;
    if (d == D) break;
  }
}

template <class K, int D>
void check_moments(const K& k, double dp, double tol0, double tol1) {
  // Several evaluation points, on and off the lattice nodes.
  const double offsets[4][3] = {{0, 0, 0}, {0.5, 0.5, 0.5}, {0.13, 0.71, 0.37}, {0.5, 0.0, 0.25}};
  for (const auto& o : offsets) {
    double off[3] = {o[0] * dp, o[1] * dp, o[2] * dp};
    double m0, m1[3], g0[3], g1[3][3];
    lattice_moments<D>(k, dp, off, m0, m1, g0, g1);
    EXPECT_NEAR(m0, 1.0, tol0);
    for (int i = 0; i < D; ++i) {
      EXPECT_NEAR(m1[i] / k.h, 0.0, tol1);
      EXPECT_NEAR(g0[i] * k.h, 0.0, tol1);
      // sum V (x_b - x0)_i d/dx0_j W(x0 - x_b) = +delta_ij (integration by
      // parts of int y_i dW/dy_j = -delta_ij, with x_b - x0 = -y); written
      // with x0 - x_b it is PySPH's "gradient first moment -1".
      for (int j = 0; j < D; ++j) EXPECT_NEAR(g1[i][j], i == j ? 1.0 : 0.0, tol0) << i << "," << j;
    }
  }
}

}  // namespace

TEST(Kernels, IntegrateToOne) {
  // The radial midpoint rule with 2e5 shells is accurate to ~1e-10 for these
  // smooth, compactly supported kernels; 1e-8 leaves room and still catches a
  // wrong alpha (the smallest plausible slip, 7/4 vs 7/5, is a 25% error).
  EXPECT_NEAR((radial_integral<WendlandC2<2>, 2>(WendlandC2<2>{0.7})), 1.0, 1e-8);
  EXPECT_NEAR((radial_integral<WendlandC2<3>, 3>(WendlandC2<3>{0.7})), 1.0, 1e-8);
  EXPECT_NEAR((radial_integral<CubicSpline<2>, 2>(CubicSpline<2>{0.7})), 1.0, 1e-8);
  EXPECT_NEAR((radial_integral<CubicSpline<3>, 3>(CubicSpline<3>{0.7})), 1.0, 1e-8);
}

// Lattice sums are quadratures of the continuous moments; their error depends
// on h/dp and on where the evaluation point sits in the lattice cell. Measured
// worst cases over the four points: at the production ratio h/dp = 1.25,
// 0.049 (gradient zeroth moment) and 0.042 (gradient first moment); at
// h/dp = 2.5, 0.0031 and 0.0024. Tolerances 0.06 and 0.005 sit just above
// those; a wrong alpha (the nearest slip, 7/4 vs 7/5, is 25%) or a gradient
// sign error (an error of 2) fails by far.
TEST(Kernels, LatticeMoments2D) {
  check_moments<WendlandC2<2>, 2>(WendlandC2<2>{1.25}, 1.0, 0.06, 0.06);
  check_moments<CubicSpline<2>, 2>(CubicSpline<2>{1.25}, 1.0, 0.06, 0.06);
  check_moments<WendlandC2<2>, 2>(WendlandC2<2>{2.5}, 1.0, 5e-3, 5e-3);
  check_moments<CubicSpline<2>, 2>(CubicSpline<2>{2.5}, 1.0, 5e-3, 5e-3);
}

TEST(Kernels, LatticeMoments3D) {
  check_moments<WendlandC2<3>, 3>(WendlandC2<3>{1.25}, 1.0, 0.06, 0.06);
  check_moments<CubicSpline<3>, 3>(CubicSpline<3>{1.25}, 1.0, 0.06, 0.06);
  check_moments<WendlandC2<3>, 3>(WendlandC2<3>{2.5}, 1.0, 5e-3, 5e-3);
  check_moments<CubicSpline<3>, 3>(CubicSpline<3>{2.5}, 1.0, 5e-3, 5e-3);
}

template <class K>
void check_derivative(const K& k) {
  // Central difference with step e = 1e-5 h has truncation error ~e^2 W'''
  // ~1e-10 relative and round-off ~1e-16/1e-5 = 1e-11: 1e-7 relative to the
  // kernel's gradient scale is safe and far below any formula slip.
  const double e = 1e-5 * k.h;
  const double scale = std::abs(k.dWdr(0.6 * k.h));
  for (double q = 0.05; q < 2.0; q += 0.0731) {
    const double r = q * k.h;
    const double fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.dWdr(r), fd, 1e-7 * scale) << "q = " << q;
    EXPECT_NEAR(k.F(r) * r, k.dWdr(r), 1e-12 * scale) << "q = " << q;
  }
  EXPECT_EQ(k.W(2.0 * k.h), 0.0);
  EXPECT_EQ(k.dWdr(2.0 * k.h), 0.0);
  EXPECT_LT(k.F(0.0), 0.0);  // finite at r = 0, pointing inward
}

TEST(Kernels, DerivativeMatchesFiniteDifference) {
  check_derivative(WendlandC2<2>{0.01});
  check_derivative(WendlandC2<3>{0.01});
  check_derivative(CubicSpline<2>{0.01});
  check_derivative(CubicSpline<3>{0.01});
}
