// The first step of a hop (flight/events.hpp, takeoff_step): taken as proposed on nearly every takeoff, not a
// ramp the controller must first grow, and scaled with the tolerance as a 5(4) pair's step.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "saltation/flight/events.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/flight/setup.hpp"
#include "saltation/numerics/random.hpp"
#include "../test_support.hpp"

using namespace saltation;

namespace {
// The ends of a hop's first two accepted steps (scaled time), from the observer's step-end samples.
std::vector<double> step_ends(const SaltationModel& model, const flight::FlightSetup& m, const Vec2& v0) {
  Engine engine = make_stream(1, 0);
  std::vector<double> ends;
  model.fly(v0, engine, [&](const TrajectorySample& p) {
    if (p.step_end) ends.push_back(p.t / m.T);
  });
  return ends;
}
}  // namespace

TEST_CASE("takeoff step: accepted as proposed and not a ramp, on a sample of takeoffs", "[flight][steps]") {
  Scene s = testing::sand_log_law();
  s.integrator.rtol = 1e-4;
  s.integrator.atol = 1e-7;
  const SaltationModel model(s);
  const flight::FlightSetup m = flight::make_flight_setup(s);
  int takeoffs = 0, as_proposed = 0;
  double log_growth = 0.0;
  for (double vx = 0.01; vx < 0.12; vx += 0.02)
    for (double vy = 0.02; vy < 0.12; vy += 0.02) {
      const std::vector<double> t = step_ends(model, m, Vec2(vx, vy));
      if (t.size() < 4) continue;  // t[0] is the takeoff; a hop of one or two steps says nothing of the ramp
      ++takeoffs;
      const double h0 = flight::takeoff_step(m, vx / m.U, vy / m.U);
      as_proposed += std::abs(t[1] - h0) <= 1e-12 * h0;  // no rejection: the first step ends at h0
      log_growth += std::log((t[2] - t[1]) / (t[1] - t[0]));
    }
  REQUIRE(takeoffs >= 25);
  CHECK(as_proposed >= 0.9 * takeoffs);
  // The controller's next step is on average within 3x of the first (a fixed 0.05 D/U grew ~6x here).
  CHECK(std::exp(log_growth / takeoffs) < 3.0);
  CHECK(std::exp(log_growth / takeoffs) > 1.0 / 3.0);
}

TEST_CASE("takeoff step: scales as rtol^(1/5) and with the takeoff speed, falls back without weight", "[flight][steps]") {
  Scene s = testing::sand_log_law();
  s.integrator.rtol = 1e-4;
  const flight::FlightSetup m4 = flight::make_flight_setup(s);
  s.integrator.rtol = 1e-9;
  const flight::FlightSetup m9 = flight::make_flight_setup(s);
  CHECK(flight::takeoff_step(m9, 1.0, 2.0) == Approx(0.1 * flight::takeoff_step(m4, 1.0, 2.0)).epsilon(1e-12));
  CHECK(flight::takeoff_step(m4, 2.0, 4.0) == Approx(2.0 * flight::takeoff_step(m4, 1.0, 2.0)).epsilon(1e-12));
  CHECK(flight::takeoff_step(m4, 0.0, 0.0) == 0.05);
}
