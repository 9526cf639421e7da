#pragma once
// Force sub-models of eq 14 and the grain properties derived from them (docs/flight.md).
#include <array>
#include <string>
#include <vector>

#include "saltation/collision.hpp"
#include "saltation/scene.hpp"

namespace saltation {

// Drag coefficient C_D(Re) of the chosen law (Re = |u_r| D / nu > 0).
double drag_coefficient(DragLaw law, double reynolds);

// Terminal settling velocity in still fluid: the root of submerged weight = drag, m/s
// (+infinity when drag is off).
double settling_velocity(const Scene& scene);

// Particle momentum response time t_r (docs/flight.md), s: the e-folding time of the
// linearised drag at the settling Reynolds number, with the added mass; +infinity when drag is off.
double response_time(const Scene& scene);

// Mean free time of eq 2 for the scene's concentration and relative speed (u* when unset), s.
double scene_mean_free_time(const Scene& scene);

// Estimate of |F_Basset| / |F_drag| for relative motion changing on the time scale t_r
// (docs/flight.md); `forces.basset = auto` includes the Basset force when it exceeds this threshold.
double basset_drag_ratio(const Scene& scene);
constexpr double basset_auto_threshold = 0.01;

// Exponential-sum fit of the Basset kernel (docs/flight.md), in any time unit:
//   1/sqrt(s) ~ constant + sum_k weight_k exp(-rate_k s) + quasi-static modes faster than rate_0,
// from the trapezoidal rule on 1/sqrt(s) = pi^-1/2 int exp(-e^u s + u/2) du (nodes spaced 1 in u).
// The fast modes relax within 1/rate_0 and are folded in as z_k = (du_r/dt) / rate_k, an extra
// added mass `fast`; the slowest part of the integral becomes the constant (a mode of rate 0).
struct BassetKernel {
  static constexpr std::size_t modes = 12;
  std::array<double, modes> rate;    // lambda_k, decreasing from 20 by factors e
  std::array<double, modes> weight;  // w_k
  double constant;                   // weight of the rate-0 mode
  double fast;                       // sum over faster modes of w_k / lambda_k
};
BassetKernel basset_kernel();

// The kernel's history integral int_0^t a / sqrt(t - tau) dtau for a relative acceleration a = 1
// switched on at tau = 0 (exact value 2 sqrt(t)), as the model's mode states accumulate it.
double basset_step_response(const BassetKernel& kernel, double t);

// One term of eq 14 and whether the scene's right-hand side contains it.
struct ForceTerm {
  std::string name;
  bool active;
  std::string reason;
};

// The single source of truth for which terms the model integrates.
struct ForceSelection {
  bool drag = false;
  bool lift = false;
  bool added_mass = false;
  bool basset = false;
  bool grain_collisions = false;  // mean-force or stochastic, outside the dilute regime
  CollisionRegime regime = CollisionRegime::Dilute;
  std::vector<ForceTerm> terms;   // in eq 14 order, Magnus included (always off)
};
ForceSelection select_forces(const Scene& scene);
std::vector<ForceTerm> force_terms(const Scene& scene);

}  // namespace saltation
