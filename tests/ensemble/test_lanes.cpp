#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <limits>
#include <thread>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/core/progress.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/flight/runner.hpp"

using namespace saltation;

namespace {
Scene mean_flow_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"ensemble.grains=40", "ensemble.hops=20", "ensemble.burn_in=3",
                                        "flow.turbulence=none", "bed.geometry=regular", "bed.entrainment=fixed"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", overrides);
}

EnsembleResult run_with(Scene scene, int lanes, int threads, std::uint64_t samples = 0) {
  scene.integrator.lanes = lanes;
  RunOptions o;
  o.threads = threads;
  o.samples = samples;
  return run_ensemble(scene, o);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void require_identical(const EnsembleResult& a, const EnsembleResult& b) {
  CHECK(a.outcomes == b.outcomes);
  CHECK(a.hops_flown == b.hops_flown);
  CHECK(a.steps == b.steps);
  CHECK(a.rhs_evaluations == b.rhs_evaluations);
  for (int q = 0; q < kQuantityCount; ++q) {
    const QuantityStats &x = a.quantities[q], &y = b.quantities[q];
    CHECK(x.histogram.counts() == y.histogram.counts());
    CHECK(x.moments.n == y.moments.n);
    CHECK(same_bits(x.moments.mean, y.moments.mean));
    CHECK(same_bits(x.moments.m2, y.moments.m2));
    CHECK(same_bits(x.stderr_of_mean, y.stderr_of_mean));
  }
  CHECK(same_bits(a.velocity_flux.value, b.velocity_flux.value));
}

std::string engine_of(int width) { return "lanes: " + std::to_string(width) + " (" + flight::lane_isa(width) + ")"; }

// The scene's ensemble on one thread at widths 2, 4 and 8 (those this CPU runs) against width 1.
EnsembleResult require_widths_identical(const Scene& scene) {
  const EnsembleResult one = run_with(scene, 1, 1);
  CHECK(one.engine.rfind(engine_of(1), 0) == 0);
  for (int width : {2, 4, 8}) {
    if (width > flight::widest_lanes()) continue;  // this CPU lacks the instruction set
    const EnsembleResult r = run_with(scene, width, 1);
    CHECK(r.engine.rfind(engine_of(width), 0) == 0);
    require_identical(one, r);
  }
  return one;
}
}  // namespace

TEST_CASE("lane widths 1, 2, 4 and 8 give bit-identical ensembles", "[ensemble][lanes]") {
  CHECK(require_widths_identical(mean_flow_scene()).engine == "lanes: 1 (scalar)");
}

TEST_CASE("with turbulence, lane widths 1, 2, 4 and 8 give bit-identical ensembles", "[ensemble][lanes]") {
  const Scene scene = mean_flow_scene({"flow.turbulence=nezu-nakagawa", "ensemble.grains=24"});
  const EnsembleResult one = require_widths_identical(scene);
  CHECK(one.outcomes[static_cast<int>(Outcome::Rebound)] > 0);
  require_identical(one, run_with(scene, 0, 2));  // and for threads
}

TEST_CASE("with Basset, lane widths 1, 2, 4 and 8 give bit-identical ensembles", "[ensemble][lanes][basset]") {
  // Both kernels, with and without turbulence (whose fluid-clock restarts keep the history going).
  for (const char* kernel : {"mei-adrian", "creeping"}) {
    for (const char* turbulence : {"none", "nezu-nakagawa"}) {
      INFO(kernel << ", " << turbulence);
      const Scene scene = mean_flow_scene({"forces.basset=on", std::string("forces.basset_kernel=") + kernel,
                                           std::string("flow.turbulence=") + turbulence, "ensemble.grains=16"});
      const EnsembleResult one = require_widths_identical(scene);
      CHECK(one.outcomes[static_cast<int>(Outcome::Rebound)] > 0);
      require_identical(one, run_with(scene, 0, 2));  // and for threads
    }
  }
}

TEST_CASE("landing-position, the random bed, stochastic collisions, every stepper, composed terms, camenen drag and a "
          "bed slope: the same bits at every width",
          "[ensemble][lanes]") {
  const std::vector<std::string> feature = GENERATE(
      std::vector<std::string>{"bed.collision_angle_pdf=landing-position"},
      std::vector<std::string>{"bed.collision_angle_pdf=landing-position", "forces.basset=on"},
      std::vector<std::string>{"bed.geometry=random"},
      std::vector<std::string>{"bed.geometry=random", "bed.collision_angle_pdf=landing-position"},
      std::vector<std::string>{"grain_collisions.mode=stochastic", "grain_collisions.concentration=0.05"},
      std::vector<std::string>{"integrator.stepper=tsitouras"}, std::vector<std::string>{"integrator.stepper=verner"},
      std::vector<std::string>{"forces.lift=none"},
      std::vector<std::string>{"forces.drag=camenen", "flow.bed_slope=0.05"},
      std::vector<std::string>{"forces.drag=camenen", "sediment.shape_factor=0.5", "sediment.roundness=2",
                               "flow.turbulence=nezu-nakagawa"});
  INFO(feature.front());
  std::vector<std::string> overrides = feature;
  overrides.push_back("ensemble.grains=16");
  require_widths_identical(mean_flow_scene(overrides));
}

TEST_CASE("at a few hundred grains on 2 threads, width 1 and the widest give bit-identical ensembles",
          "[ensemble][lanes]") {
  const std::vector<std::string> extra = GENERATE(
      std::vector<std::string>{"ensemble.grains=300"},
      std::vector<std::string>{"flow.turbulence=nezu-nakagawa", "ensemble.grains=200"},
      std::vector<std::string>{"forces.basset=on", "forces.basset_kernel=mei-adrian", "ensemble.grains=300"},
      std::vector<std::string>{"forces.basset=on", "forces.basset_kernel=creeping", "ensemble.grains=300"},
      std::vector<std::string>{"forces.basset=on", "flow.turbulence=nezu-nakagawa", "ensemble.grains=100"});
  INFO(extra.front());
  const Scene s = mean_flow_scene(extra);
  require_identical(run_with(s, 1, 2), run_with(s, 0, 2));
}

TEST_CASE("the lanes' results are bit-identical for 1, 2 and 3 threads", "[ensemble][lanes]") {
  const Scene scene = mean_flow_scene();
  const EnsembleResult a = run_with(scene, 0, 1);
  require_identical(a, run_with(scene, 0, 2));
  require_identical(a, run_with(scene, 0, 3));
}

TEST_CASE("lanes refill as grains end after very different hop counts, and every hop is accounted", "[ensemble][lanes]") {
  // bed.on_failure = stop: a grain ends at its first deposition, after 1 to 23 hops.
  const Scene scene = mean_flow_scene({"bed.on_failure=stop", "ensemble.grains=64"});
  const EnsembleResult r = run_with(scene, 0, 1, 100000);
  std::map<std::uint64_t, std::uint64_t> hops_of;  // recorded hops per grain
  std::uint64_t previous = 0;
  for (const HopSample& h : r.samples) {
    CHECK(h.grain >= previous);  // recorded in grain order
    previous = h.grain;
    ++hops_of[h.grain];
  }
  std::uint64_t fewest = 1000, most = 0;
  for (const auto& [grain, n] : hops_of) {
    fewest = std::min(fewest, n);
    most = std::max(most, n);
  }
  CHECK(fewest <= 2);
  CHECK(most >= 10);  // lanes held grains of 1-2 hops and of 10 or more side by side
  std::uint64_t outcomes = 0;
  for (auto n : r.outcomes) outcomes += n;
  CHECK(outcomes == r.hops_flown);
  CHECK(r.stats(Quantity::Length).moments.n == r.samples.size());
  // Every grain ended exactly once: by a deposition, or after all its hops.
  const std::uint64_t depositions = r.outcomes[static_cast<int>(Outcome::Deposition)];
  std::uint64_t full = 0;
  for (const auto& [grain, n] : hops_of) full += n == scene.ensemble.hops;
  CHECK(depositions + full >= scene.ensemble.grains);
  require_identical(r, run_with(scene, 1, 1, 100000));
}

TEST_CASE("every scene runs on the lanes, auto narrows them for few grains, the engine names the width",
          "[ensemble][lanes]") {
  const std::string widest = engine_of(flight::widest_lanes());
  CHECK(flight_engine(mean_flow_scene()) == widest);
  CHECK(flight_engine(mean_flow_scene({"forces.basset=on"})) == widest);
  CHECK(flight_engine(mean_flow_scene({"forces.basset=on", "bed.collision_angle_pdf=landing-position"})) == widest);
  CHECK(flight_engine(mean_flow_scene({"flow.turbulence=nezu-nakagawa"})) == widest);
  CHECK(flight_engine(mean_flow_scene({"forces.lift=none"})) == widest + ", composed terms");
  // Auto halves the width while the grains are fewer than 2 per lane.
  CHECK(flight_engine(mean_flow_scene({"ensemble.grains=3"})) == "lanes: 1 (scalar)");
  if (flight::widest_lanes() >= 2) CHECK(flight_engine(mean_flow_scene({"ensemble.grains=5"})) == engine_of(2));
  Scene odd = mean_flow_scene();
  odd.integrator.lanes = 3;
  CHECK_THROWS_AS(flight_engine(odd), InputError);
  CHECK_THROWS_WITH(mean_flow_scene({"integrator.lanes=-1"}),
                    Catch::Contains("no longer accepted: the scalar engine is integrator.lanes = 1"));
}

TEST_CASE("a signal during a hop in the lanes stops the run at the next step", "[ensemble][lanes][interrupt]") {
  // Weightless grains without lift never land: only a check between steps can stop the run (a check between
  // hops would wait for ever; ctest's timeout then fails the test).
  Scene s = mean_flow_scene({"ensemble.grains=16"});
  s.fluid.gravity = 0.0;
  s.forces.lift = LiftLaw::None;
  s.integrator.max_hop_time = std::numeric_limits<double>::max();
  s.integrator.max_steps = std::numeric_limits<std::uint64_t>::max();
  s.integrator.lanes = flight::widest_lanes();
  REQUIRE(flight_engine(s).rfind("lanes: ", 0) == 0);
  const InterruptGuard guard;
  std::thread signaller([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::raise(SIGINT);
  });
  RunOptions o;
  o.threads = 1;
  CHECK_THROWS_AS(run_ensemble(s, o), Interrupted);
  signaller.join();
}
