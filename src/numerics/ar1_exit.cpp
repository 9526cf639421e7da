#include "saltation/numerics/ar1_exit.hpp"

#include <algorithm>
#include <cmath>
#include <boost/random/normal_distribution.hpp>

namespace saltation {

namespace {
constexpr double kMin = -3.0, kStep = 0.125;
constexpr int kRows = 97, kQuantiles = 33;
// Per r: log h(r), then r - x of the sample before the exit at its quantiles 1e-6, 1/32, ..., 1.
constexpr double kTable[kRows][kQuantiles + 1] = {
#include "ar1_exit_table.inc"
};
const double kA = std::exp(-0.5), kB = std::sqrt(1.0 - kA * kA);

// The row below r and the weight of the row above (r clamped to the table).
int row(double r, double& f) {
  const double x = std::clamp((r - kMin) / kStep, 0.0, kRows - 1.0);
  const int i = std::min(static_cast<int>(x), kRows - 2);
  f = x - i;
  return i;
}
double lerp(double a, double b, double f) { return a + f * (b - a); }
}  // namespace

double uniform_open_zero(Engine& engine) { return (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53; }

double normal_above(double tau, Engine& engine) {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  if (tau <= 0.5) {
    for (;;)
      if (const double z = normal(engine); z > tau) return z;
  }
  const double lambda = 0.5 * (tau + std::sqrt(tau * tau + 4.0));
  for (;;) {
    const double z = tau - std::log(uniform_open_zero(engine)) / lambda;
    if (uniform_open_zero(engine) <= std::exp(-0.5 * (z - lambda) * (z - lambda))) return z;
  }
}

double Ar1Exit::log_rate(double r) {
  constexpr double top = kMin + kStep * (kRows - 1);
  if (r > top) return kTable[kRows - 1][0] - 0.5 * (r * r - top * top);
  double f;
  const int i = row(r, f);
  return lerp(kTable[i][0], kTable[i + 1][0], f);
}

double Ar1Exit::samples_to_exit(double r, double cap, Engine& engine) {
  const double h = std::exp(log_rate(r));
  const double n = 1.0 + std::floor(std::log(uniform_open_zero(engine)) / std::log1p(-h));
  return std::min(n, cap);
}

double Ar1Exit::exit_state(double r, Engine& engine) {
  double f;
  const int i = row(r, f);
  const double u = (1.0 - uniform_open_zero(engine)) * (kQuantiles - 1);  // in [0, 32)
  const int k = static_cast<int>(u);
  const double g = u - k;
  const double below = lerp(lerp(kTable[i][1 + k], kTable[i][2 + k], g), lerp(kTable[i + 1][1 + k], kTable[i + 1][2 + k], g), f);
  const double x = r - below;
  return kA * x + kB * normal_above((r - kA * x) / kB, engine);
}

}  // namespace saltation
