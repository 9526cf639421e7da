// SIGINT and SIGTERM stop a hop between integration steps: one hop can run for minutes.
#include <catch2/catch.hpp>

#include <csignal>
#include <cstdint>
#include <limits>

#include "saltation/core/progress.hpp"
#include "saltation/flight/model.hpp"
#include "../test_support.hpp"

using namespace saltation;

namespace {
// An almost weightless grain in a deep uniform flow, with no step or time limit: its one hop never ends.
Scene endless_hop() {
  Scene s = testing::uniform_stokes_flow();
  s.fluid.gravity = 1e-7;
  s.integrator.max_hop_time = std::numeric_limits<double>::max();
  s.integrator.max_steps = std::numeric_limits<std::uint64_t>::max();
  return s;
}
}  // namespace

TEST_CASE("a signal during a hop stops it at the next step with Interrupted", "[flight][interrupt]") {
  const SaltationModel model(endless_hop());
  Engine engine = make_stream(1, 0);
  const InterruptGuard guard;
  std::uint64_t steps = 0, steps_at_signal = 0;
  const TrajectoryObserver observer = [&](const TrajectorySample& sample) {
    if (!sample.step_end) return;
    if (++steps == 2000) {
      steps_at_signal = steps;
      std::raise(SIGINT);  // as Ctrl-C, mid-hop
    }
  };
  CHECK_THROWS_AS(model.fly(Vec2(0.1, 0.05), engine, observer), Interrupted);
  CHECK(steps_at_signal == 2000);
  CHECK(steps <= steps_at_signal + 1);  // stopped at the next step, not at the end of the hop
}

TEST_CASE("without a guard, or after it, an old signal does not stop a hop", "[flight][interrupt]") {
  Scene s = endless_hop();
  s.integrator.max_steps = 500;
  const SaltationModel model(s);
  Engine engine = make_stream(1, 0);
  {
    const InterruptGuard guard;
    std::raise(SIGTERM);
  }
  CHECK(model.fly(Vec2(0.1, 0.05), engine).status == FlightStatus::StepFailure);  // its step limit
}
