#pragma once
// The Basset history force: its kernel (creeping flow or Mei & Adrian's finite-Re form), the kernel as an
// exponential sum, the exact advance of the sum's modes over a step, and its size against drag (docs/flight.md).
#include <array>
#include <cstddef>

#include "saltation/numerics/lane_math.hpp"
#include "saltation/physics/drag.hpp"

namespace saltation {

enum class HistoryKernel { MeiAdrian, Creeping };

// Mei & Adrian (1992) finite-Re kernel over the creeping (Basset) one, as a function of t / t_c:
//   K_MA(t) = {(4 pi nu t / D^2)^(1/4) + (pi |u_r|^3 t^2 / (D nu f_H^3))^(1/2)}^-2,  f_H = 0.75 + 0.105 Re
//           = K_B(t) (1 + (t / t_c)^(3/4))^-2,  K_B(t) = D / (2 sqrt(pi nu t)),  t_c = (4/pi)^(1/3) nu f_H^2 / |u_r|^2.
// 1 for t << t_c (the Basset limit), (t_c / t)^(3/2) for t >> t_c (K_MA ~ t^-2).
double mei_adrian_factor(double t_over_crossover);

// t_c of the grain's kernel, s, at its settling Reynolds number Re = w_s D / nu (docs/flight.md, why);
// +infinity for the creeping kernel (or a grain that does not settle).
double history_crossover_time(const GrainInFluid& grain, HistoryKernel kernel);

// Estimate of |F_Basset| / |F_drag| for relative motion changing on the time scale t_r, with the kernel that
// `forces.basset = on` would use (docs/flight.md); `auto` includes the force when it reaches the threshold.
double basset_drag_ratio(const GrainInFluid& grain, HistoryKernel kernel);
constexpr double basset_auto_threshold = 0.01;

// The history kernel per unit of the creeping prefactor, in any time unit: t^-1/2 psi(t / t_c).
double history_kernel(double t, double crossover_time);
// Its integral from 0 to t, the history for a unit relative acceleration switched on at 0 (2 sqrt(t) creeping).
double history_step_integral(double t, double crossover_time);

// The kernel as an exponential sum, in the scaled time unit D/U (docs/flight.md):
//   K(s) ~ constant + sum_k weight_k exp(-rate_k s) + quasi-static modes faster than rate_0,
// weights by least squares on the relative error over [2 / rate_0, 1 / slowest rate]. The modes faster than rate_0
// act at once: their z_k = (du_r/dt) / rate_k add up to the added mass `fast`, set so that the step response
// equals the kernel's at 20 / rate_0. Rates halve from mode to mode (the right-hand side exponentiates once);
// a ratio of 4 would leave a 4 % ripple on the t^-2 tail.
struct BassetKernel {
  static constexpr std::size_t modes = 16;
  std::array<double, modes> rate;    // lambda_k = rate_0 2^-k: by default 256 ... 1/128 per D/U
  std::array<double, modes> inv_rate;  // 1 / lambda_k
  std::array<double, modes> weight;  // w_k
  double constant;                   // weight of the rate-0 mode
  double fast;                       // the quasi-static modes' added mass
};
// crossover_time in D/U (+infinity: creeping); fastest_rate = rate_0 (others than the default: for the
// step-count measurement of docs/flight.md).
BassetKernel fit_history_kernel(double crossover_time, double fastest_rate = 256.0);
BassetKernel basset_kernel();                            // the creeping kernel's fit

// The sum's history for a unit relative acceleration switched on at 0 (compare history_step_integral).
double basset_step_response(const BassetKernel& kernel, double t);

// Exact advance of the modes over one step of length h (integrating factor):
//   z_k(t0 + h) = exp(-lambda_k h) z_k(t0) + int_t0^t0+h exp(-lambda_k (t0 + h - s)) du_r/ds ds,
// with u_r given at the step fractions `history_nodes` and interpolated by a polynomial (exact in the integral).
// Returns du_r/dt and d2u_r/dt2 at t0 + h from the same polynomial: {x, y, x', y'}.
inline constexpr std::array<double, 5> history_nodes{0.0, 0.25, 0.5, 0.75, 1.0};
struct ModeHistory {
  std::array<double, BassetKernel::modes> x{}, y{};  // z_k of both components
};

// Maps u_r at history_nodes to the coefficients c_m of q(s) = du_r/dtheta at theta = 1 - s, in powers of s.
using HistoryDerivativeMap = std::array<std::array<double, 5>, 4>;
const HistoryDerivativeMap& history_derivative_map();

namespace mode_detail {
// m_3 = int_0^1 exp(-mu s) s^3 ds = sum_i (-mu)^i / (i! (i + 4)); 18 terms leave < 1e-17 for mu < 1.
inline constexpr std::array<double, 18> m3_series = [] {
  std::array<double, 18> c{};
  double factorial = 1.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) factorial *= static_cast<double>(i);
    c[i] = 1.0 / (factorial * static_cast<double>(i + 4));
  }
  return c;
}();

// m_p = int_0^1 exp(-mu s) s^p ds, p = 0..3, from e = exp(-mu): for mu < 1 from m_3 (its series) by the stable
// downward recurrence m_{p-1} = (mu m_p + e) / p; otherwise by the stable upward one m_p = (p m_{p-1} - e) / mu.
// V: double, or Lane<W> (each lane its own branch; a branch no lane needs is skipped). Written out: a loop over p
// left GCC dividing by a converted p.
template <class V>
[[gnu::always_inline]] inline std::array<V, 4> exp_moments(const V& mu, const V& inv_mu, const V& e, const V& m3) {
  const auto small = mu < 1.0;
  std::array<V, 4> down{}, up{};
  if (any_lane(small)) {
    down[3] = m3;
    down[2] = (mu * down[3] + e) * (1.0 / 3);
    down[1] = (mu * down[2] + e) * 0.5;
    down[0] = mu * down[1] + e;
    if (all_lanes(small)) return down;
  }
  up[0] = (1.0 - e) * inv_mu;
  up[1] = (up[0] - e) * inv_mu;
  up[2] = (2.0 * up[1] - e) * inv_mu;
  up[3] = (3.0 * up[2] - e) * inv_mu;
  if (any_lane(small))
    for (int p = 0; p < 4; ++p) up[p] = select(small, down[p], up[p]);
  return up;
}
}  // namespace mode_detail

// The modes zx, zy advanced over a step h (V: double, or Lane<W> for W grains, each its own step).
template <class V>
std::array<V, 4> advance_modes(const BassetKernel& k, const V& h, const std::array<V, 5>& urx,
                               const std::array<V, 5>& ury, std::array<V, BassetKernel::modes>& zx,
                               std::array<V, BassetKernel::modes>& zy) {
  constexpr std::size_t modes = BassetKernel::modes;
  const HistoryDerivativeMap& map = history_derivative_map();
  std::array<V, 4> cx{}, cy{};
  for (int m = 0; m < 4; ++m)
    for (int j = 0; j < 5; ++j) {
      cx[m] += map[m][j] * urx[j];
      cy[m] += map[m][j] * ury[j];
    }
  const V inv_h = 1.0 / h;
  std::array<V, modes> mu, decay, m3{};
  std::size_t first_small = modes;  // rates halve, so mu falls with k: the series from the first mode a lane needs
  V e = rhs_exp(-k.rate[modes - 1] * h);  // squared mode to mode
  for (std::size_t i = modes; i-- > 0;) {
    if (i + 1 < modes) e *= e;
    decay[i] = e;
    mu[i] = k.rate[i] * h;
    if (any_lane(mu[i] < 1.0)) first_small = i;
  }
  // m_3's series with the terms outside, the modes inside: independent chains, not one chain per mode.
  for (std::size_t t = mode_detail::m3_series.size(); t-- > 0;)
    for (std::size_t i = first_small; i < modes; ++i) m3[i] = m3[i] * -mu[i] + mode_detail::m3_series[t];
  for (std::size_t i = 0; i < modes; ++i) {
    const auto m = mode_detail::exp_moments(mu[i], V(k.inv_rate[i] * inv_h), decay[i], m3[i]);
    zx[i] = decay[i] * zx[i] + cx[0] * m[0] + cx[1] * m[1] + cx[2] * m[2] + cx[3] * m[3];
    zy[i] = decay[i] * zy[i] + cy[0] * m[0] + cy[1] * m[1] + cy[2] * m[2] + cy[3] * m[3];
  }
  return {cx[0] * inv_h, cy[0] * inv_h, -cx[1] * inv_h * inv_h, -cy[1] * inv_h * inv_h};  // d/dtheta = -d/ds
}
inline std::array<double, 4> advance_modes(const BassetKernel& kernel, double h, const std::array<double, 5>& urx,
                                           const std::array<double, 5>& ury, ModeHistory& z) {
  return advance_modes<double>(kernel, h, urx, ury, z.x, z.y);
}

}  // namespace saltation
