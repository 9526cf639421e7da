#pragma once
// The first exit over a level r of the unit AR(1) x' = a x + sqrt(1 - a^2) N, a = e^-1/2 (the fluid at a resting
// grain, sampled every T_L / 2, along one direction of its normalised state), from its quasi-stationary law on
// x <= r, the law of x after many samples below r (docs/model.md, "Pockets and rolling"). Tabulated for r in
// [-3, 9] by scripts/ar1_exit_table.py (src/numerics/ar1_exit_table.inc).
#include "saltation/numerics/random.hpp"

namespace saltation {

struct Ar1Exit {
  // log h(r), h the probability per sample of the exit, interpolated in r; for r > 9 (h < 1e-18) the asymptote
  // log h(9) - (r^2 - 81) / 2; for r < -3 h(-3).
  static double log_rate(double r);
  // The number of samples from the quasi-stationary law to the first over r (geometric with rate h(r), >= 1), or
  // `cap` if that is not before it.
  static double samples_to_exit(double r, double cap, Engine& engine);
  // x at the first sample over r: the sample before from its tabulated quantiles, then the step given it.
  static double exit_state(double r, Engine& engine);
};

// A standard normal deviate conditioned on exceeding tau: by rejection from the normal (tau <= 1/2) or from the
// shifted exponential of Robert (1995, Stat. Comput. 5, 121-125).
double normal_above(double tau, Engine& engine);

// A uniform deviate in (0, 1] from 53 bits of the engine.
double uniform_open_zero(Engine& engine);

}  // namespace saltation
