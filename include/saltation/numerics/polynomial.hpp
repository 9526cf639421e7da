#pragma once
// A step's dense output component as a polynomial in theta = (t - t_old) / h, the fraction of the step
// (numerics/stepper.hpp: dense_poly), and the root finder that the flight's events run on it (flight/events.hpp).
#include "saltation/numerics/isa.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace saltation {
SALTATION_ISA_BEGIN

// sum_k c[k] x^k.
template <std::size_t D>
struct Polynomial {
  std::array<double, D + 1> c{};

  double operator()(double x) const {
    double p = c[D];
    for (std::size_t k = D; k-- > 0;) p = p * x + c[k];
    return p;
  }
  // The value and the first three derivatives at x: Horner's scheme, or for the quartics of the 5(4) pairs
  // Estrin's, whose chain of dependent operations is shorter (the root finder is bound by that latency).
  void eval(double x, double& p, double& d1, double& d2, double& d3) const {
    if constexpr (D == 4) {
      const double x2 = x * x;
      p = (c[0] + c[1] * x) + x2 * ((c[2] + c[3] * x) + x2 * c[4]);
      d1 = (c[1] + 2.0 * c[2] * x) + x2 * (3.0 * c[3] + 4.0 * c[4] * x);
      d2 = (2.0 * c[2] + 6.0 * c[3] * x) + x2 * (12.0 * c[4]);
      d3 = 6.0 * c[3] + 24.0 * c[4] * x;
    } else {
      p = c[D];
      d1 = d2 = d3 = 0.0;
      for (std::size_t k = D; k-- > 0;) {
        d3 = d3 * x + d2;
        d2 = d2 * x + d1;
        d1 = d1 * x + p;
        p = p * x + c[k];
      }
      d2 *= 2.0;
      d3 *= 6.0;
    }
  }
};

// The dense output of Dormand-Prince in Hairer's form r1 + th (r2 + (1 - th) (r3 + th (r4 + (1 - th) r5))), in powers of th.
inline Polynomial<4> hermite_dense(double r1, double r2, double r3, double r4, double r5) {
  return {{r1, r2 + r3, r4 + r5 - r3, -(r4 + 2.0 * r5), r5}};
}

// The root of p on [a, b] from its values pa, pb there, of opposite signs (an end where p = 0 is the root).
// Halley's method (cubic convergence, one division a step like Newton's) from the chord's root, inside a bracket
// that every iterate narrows, so it never leaves [a, b]: a step that would leave the bracket, or is not half the
// step before, bisects instead (a multiple root, a grazing impact, converges linearly); a step below tol is
// stretched to tol, which closes the bracket around a converged estimate. It ends after a step whose error
// estimate |step|^3 (d2^2 / (4 d1^2) + |d3 / (6 d1)|) (dk the k-th derivative) is below tol / 8 near a simple
// root (|p d2| <= d1^2), or when the bracket is at most 2 tol wide, with tol = 5e-13 of [a, b] (at least 2 ulps of
// 1, the scale of theta; rel_tol instead of 5e-13 when given): flight/events.hpp says why that is enough. A simple
// root takes 2 or 3 evaluations. P is a Polynomial, or anything with its eval().
template <class P>
double polynomial_root(const P& p, double a, double b, double pa, double pb, double rel_tol = 5e-13) {
  if (pa == 0.0 || pb == 0.0) return pa == 0.0 ? a : b;
  const double tol = std::max(rel_tol * (b - a), 2.0 * std::numeric_limits<double>::epsilon());
  const bool a_negative = pa < 0.0;
  double x = a + pa / (pa - pb) * (b - a);
  x = x > a && x < b ? x : 0.5 * (a + b);
  double last = b - a;  // the step before
  bool stretched = false;
  for (;;) {
    double v, d1, d2, d3;
    p.eval(x, v, d1, d2, d3);
    if (v == 0.0) return x;
    const bool low_side = (v < 0.0) == a_negative;
    (low_side ? a : b) = x;
    (low_side ? pa : pb) = v;
    if (b - a <= 2.0 * tol) break;
    double step = -2.0 * v * d1 / (2.0 * d1 * d1 - v * d2);
    const bool halley = x + step > a && x + step < b && std::abs(step) <= 0.5 * last;
    const double s3 = std::abs(step) * step * step;
    const bool near_simple_root = std::abs(v * d2) <= d1 * d1;  // not a tiny step beside a near-double root
    // The estimate's test times 6 (no division).
    if (halley && near_simple_root && s3 * (1.5 * d2 * d2 + std::abs(d3 * d1)) <= 0.75 * tol * d1 * d1)
      return x + step;
    const bool tiny = std::abs(step) < tol;
    if (tiny && !stretched)
      step = x == a ? tol : -tol;
    else if (tiny || !halley)
      step = 0.5 * (a + b) - x;
    stretched = tiny && !stretched;
    last = std::abs(step);
    x += step;
  }
  return std::abs(pa) < std::abs(pb) ? a : b;
}

SALTATION_ISA_END
}  // namespace saltation
