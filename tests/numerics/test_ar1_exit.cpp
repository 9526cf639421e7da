#include <catch2/catch.hpp>

#include <cmath>
#include <boost/random/normal_distribution.hpp>

#include "saltation/numerics/ar1_exit.hpp"

using namespace saltation;

namespace {
// The unit AR(1) with a = e^-1/2 run from below r: per trajectory, 24 samples below r in a row make its state
// quasi-stationary; then the samples to the first exit and the state there.
struct Exits {
  double samples = 0.0, exits = 0.0, state = 0.0;
};
Exits simulate(double r, int trajectories, Engine& engine) {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  const double a = std::exp(-0.5), b = std::sqrt(1.0 - a * a);
  Exits e;
  for (int i = 0; i < trajectories; ++i) {
    double x = normal(engine);
    int below = 0;
    for (bool counting = false;;) {
      x = a * x + b * normal(engine);
      if (counting) e.samples += 1.0;
      if (x > r) {
        if (!counting) {
          below = 0;
          continue;
        }
        e.exits += 1.0;
        e.state += x;
        break;
      }
      counting = counting || ++below == 24;
    }
  }
  return e;
}
}  // namespace

TEST_CASE("AR(1) exit: the tabulated rate and exit state are the simulated ones", "[rolling]") {
  Engine engine = make_stream(11, 0);
  for (double r : {0.5, 1.5, 2.5}) {
    const int n = 4000;
    const Exits e = simulate(r, n, engine);
    const double h = e.exits / e.samples, rate = std::exp(Ar1Exit::log_rate(r));
    INFO("r " << r << " simulated h " << h << " table " << rate);
    CHECK(std::abs(h - rate) < 4.0 * rate / std::sqrt(e.exits));  // the geometric count's relative error 1/sqrt(n)
    double drawn = 0.0, state = 0.0, state2 = 0.0;
    for (int i = 0; i < n; ++i) {
      drawn += Ar1Exit::samples_to_exit(r, 1e300, engine);
      const double x = Ar1Exit::exit_state(r, engine);
      REQUIRE(x > r);
      state += x;
      state2 += x * x;
    }
    CHECK(drawn / n == Approx(1.0 / rate).epsilon(4.0 / std::sqrt(n)));
    const double sd = std::sqrt(state2 / n - state * state / n / n);
    CHECK(std::abs(state / n - e.state / e.exits) < 4.0 * sd * std::sqrt(2.0 / n));
  }
  CHECK(Ar1Exit::samples_to_exit(6.0, 100.0, engine) == 100.0);  // h(6) ~ 1e-9: beyond the cap
  CHECK(Ar1Exit::log_rate(10.0) < Ar1Exit::log_rate(9.0) - 9.0);
}

TEST_CASE("normal_above: the truncated normal's mean", "[rolling]") {
  Engine engine = make_stream(12, 0);
  for (double tau : {-1.0, 0.4, 2.0, 6.0}) {
    const int n = 20000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double z = normal_above(tau, engine);
      REQUIRE(z > tau);
      sum += z;
      sum2 += z * z;
    }
    const double mean = std::exp(-0.5 * tau * tau) / std::sqrt(2.0 * M_PI) / (0.5 * std::erfc(tau / std::sqrt(2.0)));
    const double sd = std::sqrt(sum2 / n - sum * sum / n / n);
    CHECK(std::abs(sum / n - mean) < 4.0 * sd / std::sqrt(n));
  }
}
