#include "saltation/physics/basset.hpp"

#include <cmath>
#include <limits>
#include <Eigen/Dense>
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "saltation/core/constants.hpp"

namespace saltation {

double mei_adrian_factor(double x) {
  const double r = 1.0 + std::pow(x, 0.75);
  return 1.0 / (r * r);
}

double history_crossover_time(const GrainInFluid& g, HistoryKernel kernel) {
  const double inf = std::numeric_limits<double>::infinity();
  if (kernel == HistoryKernel::Creeping || g.drag == DragLaw::None) return inf;
  const double w = std::abs(settling_velocity(g));
  if (!(w > 0.0)) return inf;
  const double fh = 0.75 + 0.105 * w * g.diameter / g.kinematic_viscosity;
  return std::cbrt(4.0 / pi) * g.kinematic_viscosity * fh * fh / (w * w);
}

double basset_drag_ratio(const GrainInFluid& g, HistoryKernel kernel) {
  if (g.drag == DragLaw::None) return std::numeric_limits<double>::infinity();
  // F_B ~ 3 pi mu D K(T) w against F_D = 3 pi mu D w f at T = t_r: ratio = K(t_r) / f, f = C_D Re / 24 at
  // the settling Reynolds number; creeping K(t_r) = D / (2 sqrt(pi nu t_r)).
  const double tr = response_time(g);
  const double creeping = g.diameter / (2.0 * drag_correction(g) * std::sqrt(pi * g.kinematic_viscosity * tr));
  return creeping * mei_adrian_factor(tr / history_crossover_time(g, kernel));
}

double history_kernel(double t, double tc) { return mei_adrian_factor(t / tc) / std::sqrt(t); }

double history_step_integral(double t, double tc) {
  if (!std::isfinite(tc)) return 2.0 * std::sqrt(t);
  // s = q^8 removes the singularity and psi's s^(3/4): int_0^t s^-1/2 psi(s/tc) ds = 8 int_0^t^(1/8) q^3 psi(q^8/tc) dq.
  const auto f = [tc](double q) {
    const double q2 = q * q, q4 = q2 * q2;
    return 8.0 * q2 * q / std::pow(1.0 + q4 * q2 / std::pow(tc, 0.75), 2);
  };
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, 0.0, std::pow(t, 0.125), 15, 1e-13);
}

BassetKernel fit_history_kernel(double tc, double fastest_rate) {
  constexpr std::size_t n = BassetKernel::modes, points = 400;
  BassetKernel k{};
  for (std::size_t i = 0; i < n; ++i) {
    k.rate[i] = std::ldexp(fastest_rate, -static_cast<int>(i));
    k.inv_rate[i] = 1.0 / k.rate[i];
  }
  // Least squares on the relative error at log-spaced times; columns: the modes, then the rate-0 mode.
  const double t_lo = 2.0 / k.rate[0], t_hi = 1.0 / k.rate[n - 1];
  Eigen::MatrixXd A(points, n + 1);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(points);
  for (std::size_t j = 0; j < points; ++j) {
    const double t = t_lo * std::pow(t_hi / t_lo, static_cast<double>(j) / (points - 1));
    const double scale = 1.0 / history_kernel(t, tc);
    for (std::size_t i = 0; i < n; ++i) A(j, i) = scale * std::exp(-k.rate[i] * t);
    A(j, n) = scale;
  }
  const Eigen::VectorXd w = A.colPivHouseholderQr().solve(b);
  for (std::size_t i = 0; i < n; ++i) k.weight[i] = w(i);
  k.constant = w(n);
  // The quasi-static modes carry what the sum misses of the kernel's integrable singularity at 0.
  const double t_match = 20.0 / k.rate[0];
  k.fast = history_step_integral(t_match, tc) - basset_step_response(k, t_match);
  return k;
}

BassetKernel basset_kernel() { return fit_history_kernel(std::numeric_limits<double>::infinity()); }

double basset_step_response(const BassetKernel& k, double t) {
  double sum = k.constant * t + k.fast;
  for (std::size_t i = 0; i < BassetKernel::modes; ++i) sum += k.weight[i] * -std::expm1(-k.rate[i] * t) / k.rate[i];
  return sum;
}

const HistoryDerivativeMap& history_derivative_map() {
  static const HistoryDerivativeMap map = [] {
    Eigen::Matrix<double, 5, 5> V;  // P(s) = p(1 - s) in monomials of s, at the nodes
    for (int j = 0; j < 5; ++j)
      for (int m = 0; m < 5; ++m) V(j, m) = std::pow(1.0 - history_nodes[j], m);
    const Eigen::Matrix<double, 5, 5> Vinv = V.inverse();
    HistoryDerivativeMap d{};
    for (int m = 0; m < 4; ++m)
      for (int j = 0; j < 5; ++j) d[m][j] = -(m + 1) * Vinv(m + 1, j);  // q = -dP/ds
    return d;
  }();
  return map;
}

}  // namespace saltation
