// The flight with the turbulence seen (flight/turbulent_flow.hpp) and the Auton fluid-acceleration form.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "saltation/ensemble/ensemble.hpp"
#include "saltation/flight/compose.hpp"
#include "saltation/flight/model.hpp"
#include "../test_support.hpp"
#include "flight_support.hpp"

using namespace saltation;
using namespace saltation::flight;

namespace {
Scene turbulent_sand() {
  Scene s = testing::sand_log_law();
  s.flow.turbulence = Turbulence::NezuNakagawa;
  return s;
}

// The right-hand side of a state under two systems.
template <class A, class B>
void same_rhs(const A& a, const B& b, const typename A::State& x, double t) {
  typename A::State da{}, db{};
  a(x, da, t);
  b(x, db, t);
  for (std::size_t i = 0; i < 4; ++i) CHECK(da[i] == Approx(db[i]).epsilon(1e-14).margin(1e-15));
}
}  // namespace

TEST_CASE("Auton form, steady uniform flow: a grain at rest relaxes as U (1 - exp(-t / tau))", "[flight][turbulence]") {
  Scene s = testing::uniform_stokes_flow();
  s.integrator.rtol = 1e-11;
  s.integrator.atol = 1e-14;
  const double ratio = s.sediment.density / s.fluid.density, cm = s.forces.added_mass_coefficient;
  const double D = s.sediment.diameter, U = s.flow.velocity;
  const double tau = (ratio + cm) * D * D / (18.0 * s.fluid.kinematic_viscosity);
  const double w = (ratio - 1.0) * s.fluid.gravity * tau / (ratio + cm);  // vertical terminal velocity
  const double v0 = 0.5;
  Engine engine = make_stream(1, 0);
  double worst_u = 0.0, worst_v = 0.0;
  int samples = 0;
  const Flight f = SaltationModel(s).fly(Vec2(0.0, v0), engine, [&](const TrajectorySample& p) {
    const double decay = std::exp(-p.t / tau);
    worst_u = std::max(worst_u, std::abs(p.velocity.x() - U * (1.0 - decay)) / U);
    worst_v = std::max(worst_v, std::abs(p.velocity.y() - (-w + (v0 + w) * decay)) / w);
    ++samples;
  }, 3);
  REQUIRE(f.status == FlightStatus::Landed);
  CHECK(f.duration > 2.0 * tau);
  CHECK(samples > 40);
  CHECK(worst_u < 1e-6);
  CHECK(worst_v < 1e-6);
}

TEST_CASE("Auton form: the steady mean log-law flow contributes no fluid-acceleration force", "[flight][turbulence]") {
  const Scene mean_scene = testing::sand_log_law(), turbulent = turbulent_sand();
  const FlightSetup m = make_flight_setup(mean_scene), mt = make_flight_setup(turbulent);
  CHECK(m.params.fluid_accel == 0.0);
  CHECK(mt.params.fluid_accel == 1.0 + turbulent.forces.added_mass_coefficient);
  STATIC_REQUIRE_FALSE(FluidAcceleration::fits<LogLawFlow>);
  using Mean = System<LogLawFlow, SubmergedWeight, StandardDrag, WibergSmithLift>;
  using Turb = System<TurbulentFlow, SubmergedWeight, StandardDrag, WibergSmithLift, FluidAcceleration>;
  FluidPath quiet;  // zero fluctuation, zero rate: the turbulent system is the mean one, its added-mass term 0
  quiet.t_to = 1.0;
  TurbulentFlow flow{make_log_law(turbulent, mt.U), make_turbulence(turbulent, mt.U), &quiet};
  const Mean mean = testing::make_system<Mean>(make_log_law(mean_scene, m.U), m.params);
  const Turb turb = testing::make_system<Turb>(flow, mt.params);
  for (const auto& x : {Mean::State{0.0, 0.7, 3.0, 0.4}, Mean::State{2.0, 4.0, 9.0, -1.0}})
    same_rhs(mean, turb, x, 0.3);
}

TEST_CASE("turbulent flight: the fluid acceleration is the rate of the fluctuation seen along the path",
          "[flight][turbulence]") {
  const Scene s = turbulent_sand();
  const FlightSetup m = make_flight_setup(s);
  FluidPath path;
  path.from = {0.8, -0.4};
  path.to = {-0.3, 1.1};
  path.t_from = 0.0;
  path.t_to = 0.5;
  const TurbulentFlow flow{make_log_law(s, m.U), make_turbulence(s, m.U), &path};
  const double y0 = 2.0, v = 0.7, t0 = 0.2, h = 1e-6;
  const auto seen = [&](double t) { return fluctuation_seen(flow, y0 + v * (t - t0), v, t); };
  const Fluctuation f = seen(t0);
  CHECK(f.du == Approx((seen(t0 + h).u - seen(t0 - h).u) / (2 * h)).epsilon(1e-6));
  CHECK(f.dv == Approx((seen(t0 + h).v - seen(t0 - h).v) / (2 * h)).epsilon(1e-6));
  // ... and the state at t maps to (u', v') of physics/turbulence.hpp.
  const Vec2 direct = fluctuation(flow.turbulence, path.at(t0), y0);
  CHECK(f.u == Approx(direct.x()));
  CHECK(f.v == Approx(direct.y()));
  // The Auton term adds (1 + C_m) Du'/Dt: the difference to the same system without it.
  using Without = System<TurbulentFlow, SubmergedWeight, StandardDrag>;
  using With = System<TurbulentFlow, SubmergedWeight, StandardDrag, FluidAcceleration>;
  const typename With::State x{0.0, y0, 3.0, v};
  typename With::State a{}, b{};
  testing::make_system<Without>(flow, m.params)(x, a, t0);
  testing::make_system<With>(flow, m.params)(x, b, t0);
  CHECK((b[2] - a[2]) / m.params.inv_mass == Approx(1.5 * f.du).epsilon(1e-10));
  CHECK((b[3] - a[3]) / m.params.inv_mass == Approx(1.5 * f.dv).epsilon(1e-10));
}

TEST_CASE("turbulent flight: the path carries from hop to hop, samples end steps, hops differ from the mean flow",
          "[flight][turbulence]") {
  const Scene s = turbulent_sand();
  const SaltationModel model(s), mean(testing::sand_log_law());
  Engine engine = make_stream(5, 0);
  FluidPath fluid = model.start_fluid(engine);
  REQUIRE(model.turbulence() != nullptr);
  CHECK(mean.turbulence() == nullptr);
  const Vec2 v0(0.07, 0.07);
  int differ = 0;
  for (int hop = 0; hop < 10; ++hop) {
    const Flight f = model.fly(v0, engine, fluid);
    REQUIRE(f.status == FlightStatus::Landed);
    CHECK(f.fluid_samples > 0);
    CHECK(f.steps >= f.fluid_samples);
    // Re-based on the impact time: the next hop starts inside the current interval.
    CHECK(fluid.t_from <= 1e-12);
    CHECK(fluid.t_to >= 0.0);
    Engine e2 = make_stream(5, 1);
    differ += std::abs(f.length - mean.fly(v0, e2).length) > 1e-3 * f.length;
  }
  CHECK(differ == 10);
  // The same stream gives the same hop.
  Engine a = make_stream(9, 0), b = make_stream(9, 0);
  FluidPath pa = model.start_fluid(a), pb = model.start_fluid(b);
  const Flight fa = model.fly(v0, a, pa), fb = model.fly(v0, b, pb);
  CHECK(std::memcmp(&fa.length, &fb.length, sizeof(double)) == 0);
}

TEST_CASE("turbulent flight: the fluid seen is continuous across a sample, its rate jumps, steps end on samples",
          "[flight][turbulence]") {
  const Scene s = turbulent_sand();
  const FlightSetup m = make_flight_setup(s);
  Engine engine = make_stream(2, 0);
  const OpenChannelTurbulence turbulence = make_turbulence(s, m.U);
  FluidPath path = start_fluid_path(turbulence, 0.5, engine);
  const TurbulentFlow flow{make_log_law(s, m.U), turbulence, &path};
  const double y = 1.3, v = -0.4;
  for (int k = 0; k < 5; ++k) {
    const double t = path.t_to;
    const Fluctuation before = fluctuation_seen(flow, y, v, t);
    path.next(turbulence, y, engine);
    const Fluctuation after = fluctuation_seen(flow, y, v, t);
    CHECK(after.u == Approx(before.u).margin(1e-12));
    CHECK(after.v == Approx(before.v).margin(1e-12));
    CHECK(after.dv != before.dv);  // why a sample ends a step and restarts the stepper
  }
  // In a flight, every sample time is a step end: replay the path from the same stream at the step ends.
  const SaltationModel model(s);
  Engine fly_engine = make_stream(4, 0), replay_engine = make_stream(4, 0);
  FluidPath fluid = model.start_fluid(fly_engine), replay = model.start_fluid(replay_engine);
  std::vector<std::pair<double, double>> ends;  // (t, y) scaled
  const Flight f = model.fly(Vec2(0.07, 0.07), fly_engine, fluid, [&](const TrajectorySample& p) {
    if (p.step_end) ends.emplace_back(p.t / m.T, p.position.y() / m.D);
  });
  REQUIRE(f.fluid_samples >= 3);
  std::uint64_t matched = 0;
  for (const auto& e : ends)
    if (std::abs(e.first - replay.t_to) < 1e-9 * replay.t_to) {
      replay.next(turbulence, e.second, replay_engine);
      ++matched;
    }
  CHECK(matched == f.fluid_samples);
  CHECK(replay.to.w == Approx(fluid.to.w).epsilon(1e-12));
}

TEST_CASE("turbulent ensemble: bit-identical for 1 and 2 threads", "[flight][turbulence]") {
  Scene s = load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml",
                       {"ensemble.grains=16", "ensemble.hops=10", "ensemble.burn_in=2"});
  REQUIRE(s.flow.turbulence == Turbulence::NezuNakagawa);
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const EnsembleResult a = run_ensemble(s, one), b = run_ensemble(s, two);
  CHECK(a.outcomes == b.outcomes);
  CHECK(a.rhs_evaluations == b.rhs_evaluations);
  for (int q = 0; q < kQuantityCount; ++q) {
    CHECK(a.quantities[q].histogram.counts() == b.quantities[q].histogram.counts());
    CHECK(std::memcmp(&a.quantities[q].moments.mean, &b.quantities[q].moments.mean, sizeof(double)) == 0);
  }
  s.flow.turbulence = Turbulence::None;
  s.bed.entrainment = EntrainmentLaw::Fixed;  // the turbulent law needs turbulence
  CHECK(run_ensemble(s, one).quantities[0].moments.mean != a.quantities[0].moments.mean);
}
