#pragma once
// The Basset history force: its kernel (creeping flow or Mei & Adrian's finite-Re form), the kernel as an
// exponential sum, the exact advance of the sum's modes over a step, and its size against drag (docs/flight.md).
#include <array>
#include <cstddef>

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
std::array<double, 4> advance_modes(const BassetKernel& kernel, double h, const std::array<double, 5>& urx,
                                    const std::array<double, 5>& ury, ModeHistory& z);

}  // namespace saltation
