#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/core/constants.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/ensemble/rolling.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/physics/bed_row.hpp"
#include "saltation/physics/pocket.hpp"

using namespace saltation;

namespace {
Scene scene_of(const std::string& file, std::vector<std::string> extra) {
  extra.push_back("bed.entrainment=moment-balance");
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/" + file, extra);
}
// Still water over the pockets: the uniform profile at zero velocity, no turbulence.
Scene still_scene() {
  return scene_of("default.toml", {"flow.profile=uniform", "flow.velocity=0", "flow.turbulence=none"});
}

// The rests of `grains` grains at rest in pockets drawn from their streams (as run_ensemble's grains): how many
// leave their pocket within bed.max_rest_time_D_ustar, the moments of the rest time (s, capped there) and of the
// lift-off speed (m/s).
struct Rests {
  int grains = 0, left = 0, lifted = 0;
  double time = 0.0, time2 = 0.0, speed = 0.0, speed2 = 0.0;
  double fraction() const { return static_cast<double>(left) / grains; }
  double mean_time() const { return time / grains; }
  double time_error() const { return std::sqrt((time2 / grains - mean_time() * mean_time()) / grains); }
  double mean_speed() const { return speed / lifted; }
  double speed_error() const { return std::sqrt((speed2 / lifted - mean_speed() * mean_speed()) / lifted); }
};
Rests rests(const Scene& scene, int grains) {
  const SaltationModel model(scene);
  const PocketBed bed(scene, model.turbulence());
  Rests r;
  r.grains = grains;
  for (int i = 0; i < grains; ++i) {
    Engine engine = make_stream(scene.ensemble.seed, static_cast<std::uint64_t>(i));
    FluidPath fluid = model.start_fluid(engine);
    // A pocket of the scene's bed: on the random bed, over sphere 1 of a bed drawn for the grain.
    const PocketSite site{draw_bed_key(scene.bed.law.geometry, engine), 1};
    const BedPhase phase = bed.run(*bed.settles(Vec2(0.0, 0.0), false, site, engine), fluid, engine);
    r.left += !phase.steps.empty() || phase.lifted_off;
    r.time += phase.rest_time;
    r.time2 += phase.rest_time * phase.rest_time;
    if (phase.lifted_off) {
      ++r.lifted;
      r.speed += phase.velocity.norm();
      r.speed2 += phase.velocity.squaredNorm();
    }
  }
  return r;
}
int leaving(const Scene& scene, int grains) { return rests(scene, grains).left; }
}  // namespace

TEST_CASE("pockets: pivot angles from the truncated normal, its mean and spread", "[rolling]") {
  const PocketLaw law{60.0, 10.0, 10.0, 85.0};
  Engine engine = make_stream(3, 0);
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double phi = draw_pivot_angle(law, engine) / deg;
    REQUIRE(phi >= 10.0);
    REQUIRE(phi <= 85.0);
    sum += phi;
    sum2 += phi * phi;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(mean == Approx(59.9).margin(0.3));  // the truncation at 85 (2.5 sd) lowers the mean by 0.18
  CHECK(sd == Approx(9.7).margin(0.3));
  CHECK(draw_pivot_angle({30.0, 0.0, 10.0, 85.0}, engine) == Approx(30.0 * deg));
}

TEST_CASE("pockets: a grain at rest in still water never leaves its pocket", "[rolling]") {
  const Scene scene = still_scene();
  const PocketBed bed(scene, nullptr);
  Engine engine = make_stream(1, 0);
  for (double phi_deg : {10.0, 30.0, 60.0, 85.0}) {
    FluidPath fluid;
    const BedPhase phase = bed.run(ArcState{phi_deg * deg, phi_deg * deg, 0.0}, fluid, engine);
    CHECK_FALSE(phase.lifted_off);
    CHECK(phase.rested);
    CHECK(phase.steps.empty());
    CHECK(phase.end.beta == phi_deg * deg);
  }
}

TEST_CASE("rolling in still water: the grain stops and never gains energy", "[rolling]") {
  const Scene scene = still_scene();
  const PocketBed bed(scene, nullptr);
  Engine engine = make_stream(2, 0);
  const double weight = bed.energy({0.0, 0.0, 0.0}) / 0.5;  // the centre D/2 above the crest at the top
  int rolled = 0;
  for (int i = 0; i < 200; ++i) {
    // A 30-degree pocket: from 0.9 u* the grain crosses its pivot, above 1.9 u* it flies off the arc at once.
    const double phi = 30.0 * deg, speed = 0.01 * i;
    const ArcState start{phi, phi, speed};
    FluidPath fluid;
    const BedPhase phase = bed.run(start, fluid, engine);
    ArcState end = phase.end;
    if (phase.lifted_off) end.speed = phase.velocity.norm() / bed.velocity_scale();
    // Within the arc integration's error: 0.1 % of the weight's work over one grain diameter.
    CHECK(bed.energy(end) <= bed.energy(start) + 1e-3 * weight);
    if (!phase.lifted_off) {
      CHECK(phase.rested);
      CHECK(end.speed == 0.0);
    }
    rolled += !phase.steps.empty();
  }
  CHECK(rolled > 20);  // from 0.9 u* the grains cross pockets before they stop or lift off
}

TEST_CASE("deposition: a rebound that cannot clear the next pocket's rim settles in it", "[rolling]") {
  const Scene scene = scene_of("default.toml", {});
  const SaltationModel model(scene);
  const PocketBed bed(scene, model.turbulence());
  Engine engine = make_stream(4, 0);
  const double u = scene.flow.shear_velocity;
  for (int i = 0; i < 100; ++i) {
    CHECK(bed.settles(Vec2(3.0 * u, 0.05 * u), true, {}, engine));  // rises < 0.001 D: below every rim (>= 0.015 D)
    CHECK_FALSE(bed.settles(Vec2(3.0 * u, 20.0 * u), true, {}, engine));  // rises > 30 D
    const auto s = bed.settles(Vec2(3.0 * u, 20.0 * u), false, {}, engine);  // a rebound that does not continue
    REQUIRE(s);
    CHECK(s->beta == s->pivot);
    CHECK(s->speed >= 0.0);
  }
  // The rim test itself: v_y^2 = 2 g' h D, g' with the added mass.
  const double s_ = scene.sediment.density / scene.fluid.density, cm = scene.forces.added_mass_coefficient;
  const double g = (s_ - 1.0) * scene.fluid.gravity / (s_ + cm), D = scene.sediment.diameter;
  CHECK(bed.clears(std::sqrt(2.0 * g * 0.3 * D) * 1.001, 0.3));
  CHECK_FALSE(bed.clears(std::sqrt(2.0 * g * 0.3 * D) * 0.999, 0.3));
}

TEST_CASE("takeoff from rest: the grain lifts off along its arc with the speed it gained there", "[rolling]") {
  const Scene scene = scene_of("validation/nino_garcia_1998_sand.toml", {"flow.transport_stage=3"});
  const SaltationModel model(scene);
  const PocketBed bed(scene, model.turbulence());
  int lifted = 0;
  for (int i = 0; i < 40; ++i) {
    Engine engine = make_stream(scene.ensemble.seed, static_cast<std::uint64_t>(i));
    FluidPath fluid = model.start_fluid(engine);
    const double phi = draw_pivot_angle(scene.bed.pocket, engine);
    const BedPhase phase = bed.run(ArcState{phi, phi, 0.0}, fluid, engine);
    if (!phase.lifted_off) continue;
    ++lifted;
    const Vec2 v = phase.velocity / scene.flow.shear_velocity;
    CHECK(takes_off(phase.velocity));
    CHECK(v.norm() < 7.6);  // below the fluid velocity the turbulent law gives a resting grain
  }
  CHECK(lifted > 20);
}

TEST_CASE("moment balance reproduces the threshold: 95 % stay at tau*/tau*c = 0.5, most leave at 3", "[rolling]") {
  const int grains = 40;
  std::vector<int> left;
  for (double stage : {0.5, 1.0, 3.0})
    left.push_back(leaving(scene_of("validation/nino_garcia_1998_sand.toml",
                                    {"flow.transport_stage=" + std::to_string(stage)}), grains));
  CHECK(left[0] <= grains / 20);
  CHECK(left[1] > left[0]);
  CHECK(left[2] > left[1]);
  CHECK(left[2] > grains / 2);
}

TEST_CASE("moment balance in the ensemble: rolling steps and time shares, every flight takes off", "[rolling]") {
  // At the threshold of motion, where grains roll (at the default stage most motions lift off).
  Scene scene = scene_of("default.toml", {"ensemble.grains=50", "ensemble.hops=8", "bed.max_rest_time_D_ustar=1000",
                                          "flow.transport_stage=1"});
  const EnsembleResult r = run_ensemble(scene);
  CHECK(r.outcomes[static_cast<int>(Outcome::NoTakeoff)] == 0);
  CHECK(r.rolling.length.n > 0);
  CHECK(r.rolling.length.mean_or_nan() >= 1.0);
  CHECK(r.rolling.velocity.mean_or_nan() > 0.0);
  CHECK(r.rolling.share_rest + r.rolling.share_rolling + r.rolling.share_flight == Approx(1.0));
  CHECK(r.rolling.share_rolling > 0.0);
  CHECK(r.rolling.moving_velocity.value > 0.0);
  CHECK(r.rolling.moving_velocity.value < r.velocity_flux.value);  // rolling is slower than flight
}

TEST_CASE("pockets on the random bed: the pivot is a bed sphere, lift-offs start outside the row", "[rolling]") {
  const Scene scene = scene_of("default.toml", {"bed.geometry=random", "flow.transport_stage=4"});
  const SaltationModel model(scene);
  const PocketBed bed(scene, model.turbulence());
  const BedGeometry& g = scene.bed.law.geometry;
  int lifted = 0;
  for (int i = 0; i < 200; ++i) {
    Engine engine = make_stream(scene.ensemble.seed, static_cast<std::uint64_t>(i));
    FluidPath fluid = model.start_fluid(engine);
    const PocketSite site{draw_bed_key(g, engine), 1};
    const auto state = bed.settles(Vec2(0.0, 0.0), false, site, engine);
    REQUIRE(state);
    CHECK(state->base == Approx(random_bed_sphere(g, site.key, 1).y + 0.5));
    const BedPhase phase = bed.run(*state, fluid, engine);
    if (!phase.lifted_off) continue;
    ++lifted;
    // The lift-off centre: on or outside the contact circle of every sphere near it (a start inside one would
    // land at once), and over the pivot the grain rolled to.
    const Vec2 c = bed.centre(phase.end);
    for (std::int64_t k = phase.end.sphere - 2; k <= phase.end.sphere + 2; ++k) {
      const BedSphere s = random_bed_sphere(g, site.key, k);
      CHECK(std::hypot(c.x() - s.x, c.y() - s.y) >= 1.0 - 1e-9);
    }
    CHECK(phase.end.sphere >= 1);
    CHECK(phase.end.base == Approx(random_bed_sphere(g, site.key, phase.end.sphere).y + 0.5));
  }
  CHECK(lifted > 20);
}

TEST_CASE("moment-balance on the random bed: flights start off the bed", "[rolling]") {
  const Scene scene = scene_of("default.toml", {"bed.geometry=random", "ensemble.grains=100", "ensemble.hops=10"});
  const EnsembleResult r = run_ensemble(scene, {});
  const auto count = [&](Outcome o) { return r.outcomes[static_cast<int>(o)]; };
  INFO("no_takeoff " << count(Outcome::NoTakeoff) << " of " << r.hops_flown);
  CHECK(count(Outcome::NoTakeoff) * 100 <= r.hops_flown);  // at most 1 % never leave the bed
  CHECK(count(Outcome::Deposition) > 0);
}

// The arc's force is the flight's (drag, lift and the fluid's acceleration): a grain that the arc lets lift off flies,
// not strikes its own pivot again at once (with the fluid's acceleration left out of the arc, 3.6 % of the default
// scene's lift-off flights lasted under 1e-4 D/u*).
TEST_CASE("moment-balance: a lift-off from the arc starts a flight, not a touch of the pivot", "[rolling]") {
  const Scene s = scene_of("default.toml", {});
  const SaltationModel model(s);
  const Entrainment law(s, model.turbulence());
  const double instant = 1e-4 * s.sediment.diameter / s.flow.shear_velocity;  // s
  int lift_offs = 0, instants = 0;
  for (std::uint64_t g = 0; g < 150; ++g) {
    Engine engine = make_stream(5, g);
    follow_grain(model, law, initial_takeoff_velocity(s), 12, engine, [&](const Hop& h) {
      if (h.start != StartKind::Entrainment || h.index == 0) return;
      ++lift_offs;
      instants += h.flight.duration < instant;
    });
  }
  INFO(instants << " of " << lift_offs << " lift-off flights last under 1e-4 D/u*");
  CHECK(lift_offs > 300);
  CHECK(instants * 500 <= lift_offs);  // at most 0.2 %
}

namespace {
// The rocks, lift-off flights and lift-off flights shorter than 0.25 D over 100 grains x 12 hops of `s`; checks
// that the hops' indices run on and that a hop with rocks is a deposition with a rest.
struct LiftOffs {
  std::uint64_t rocks = 0, flights = 0, short_flights = 0;
};
LiftOffs lift_offs(const Scene& s) {
  const SaltationModel model(s);
  const Entrainment law(s, model.turbulence());
  LiftOffs l;
  for (std::uint64_t g = 0; g < 100; ++g) {
    Engine engine = make_stream(8, g);
    std::uint64_t next = 0;
    follow_grain(model, law, initial_takeoff_velocity(s), 12, engine, [&](const Hop& h) {
      REQUIRE(h.index == next++);
      if (h.rocks.count > 0) {
        l.rocks += h.rocks.count;
        REQUIRE(h.outcome == Outcome::Deposition);
        REQUIRE(h.rest_time > 0.0);  // finite: at least the rocks' flights
        REQUIRE(h.rocks.steps >= h.rocks.count);
      }
      if (h.start != StartKind::Entrainment || h.index == 0) return;
      ++l.flights;
      l.short_flights += std::abs(h.flight.length) < 0.25 * s.sediment.diameter;
    });
  }
  return l;
}
}  // namespace

// A lift-off that falls back into the pocket it left (a grain rocking in its pocket; Diplas et al. 2008 count a
// grain entrained once it has left its pocket) is no hop under bed.pocket_return = rest: the hops' indices run on
// without it and its time is rest. Near the threshold (gravel at tau*/tau*c = 1.05, where 8 % of the lift-offs
// rock) 10.5 % of these lift-off flights end within 0.25 D of their start as hops (bed.pocket_return = hop), 1.6 %
// under the rule (at tau*/tau*c = 2 over 10^4 grains: 4.4 % and 0.6 %).
TEST_CASE("moment-balance: a lift-off that falls back into its pocket is no hop but part of the rest", "[rolling]") {
  const LiftOffs rest = lift_offs(scene_of("validation/nino_1994_gravel_15mm.toml", {"flow.transport_stage=1.05"}));
  INFO(rest.rocks << " rocks; " << rest.short_flights << " of " << rest.flights << " lift-off flights end within 0.25 D");
  CHECK(rest.rocks > 30);
  CHECK(rest.flights > 300);
  CHECK(rest.short_flights * 100 <= 3 * rest.flights);
  const LiftOffs hop = lift_offs(
      scene_of("validation/nino_1994_gravel_15mm.toml", {"flow.transport_stage=1.05", "bed.pocket_return=hop"}));
  INFO(hop.short_flights << " of " << hop.flights << " lift-off flights end within 0.25 D as hops");
  CHECK(hop.rocks == 0);
  CHECK(hop.short_flights * 100 > 6 * hop.flights);
}

// A rebound whose ballistic path runs into the next bed grain's face deposits in the pocket between the two: without
// that rule 1.4 % of the sand scene's hops were rebounds shorter than 0.75 D (bounces off the next grain's face).
TEST_CASE("random bed: a rebound into the next grain's face stays in the pocket", "[rolling]") {
  const Scene s = scene_of("validation/nino_garcia_1998_sand.toml", {});
  const SaltationModel model(s);
  const Entrainment law(s, model.turbulence());
  int rebounds = 0, bounces = 0;
  for (std::uint64_t g = 0; g < 150; ++g) {
    Engine engine = make_stream(6, g);
    follow_grain(model, law, initial_takeoff_velocity(s), 12, engine, [&](const Hop& h) {
      if (h.start != StartKind::Rebound) return;
      ++rebounds;
      bounces += h.flight.length > 0.0 && h.flight.length < 0.75 * s.sediment.diameter;
    });
  }
  INFO(bounces << " of " << rebounds << " rebound flights are shorter than 0.75 D");
  CHECK(rebounds > 300);
  CHECK(bounces * 100 <= rebounds);  // at most 1 % of the rebounds (2.5 % of them without the rule)
}

// bed.rest_sampling = quasi-stationary (the default) against the explicit walk, sand at three stages on both beds
// (a rest of at most 300 D/u* keeps the explicit walk cheap): the share leaving, the mean rest and the mean lift-off
// speed (the fluid state at the move) agree within 4 standard errors of their difference.
TEST_CASE("quasi-stationary rests: the explicit walk's leaving share, rest time and lift-off speed", "[rolling]") {
  const int grains = 150;
  for (const char* geometry : {"regular", "random"})
    for (double stage : {0.7, 1.5, 3.0}) {
      std::vector<std::string> keys{std::string("bed.geometry=") + geometry, "bed.max_rest_time_D_ustar=300",
                                    "flow.transport_stage=" + std::to_string(stage)};
      const Rests fast = rests(scene_of("validation/nino_garcia_1998_sand.toml", keys), grains);
      keys.push_back("bed.rest_sampling=explicit");
      const Rests walk = rests(scene_of("validation/nino_garcia_1998_sand.toml", keys), grains);
      INFO(geometry << " stage " << stage << ": leave " << fast.fraction() << " / " << walk.fraction() << ", rest "
                    << fast.mean_time() << " / " << walk.mean_time() << " s, lift-off " << fast.mean_speed() << " / "
                    << walk.mean_speed() << " m/s");
      const double pooled = (fast.left + walk.left) / (2.0 * grains);
      CHECK(std::abs(fast.fraction() - walk.fraction()) <= 4.0 * std::sqrt(2.0 * pooled * (1.0 - pooled) / grains));
      CHECK(std::abs(fast.mean_time() - walk.mean_time()) <= 4.0 * std::hypot(fast.time_error(), walk.time_error()));
      if (fast.lifted > 10 && walk.lifted > 10)
        CHECK(std::abs(fast.mean_speed() - walk.mean_speed()) <= 4.0 * std::hypot(fast.speed_error(), walk.speed_error()));
    }
}

TEST_CASE("a grain that never leaves its pocket rests bed.max_rest_time_D_ustar, in D/u*", "[rolling]") {
  // Far below the threshold no grain leaves: each rest is the longest one, converted from D/u* to seconds.
  for (const char* sampling : {"explicit", "quasi-stationary"}) {
    const Scene scene = scene_of("default.toml", {"flow.transport_stage=0.2", "bed.max_rest_time_D_ustar=200",
                                                   std::string("bed.rest_sampling=") + sampling});
    const SaltationModel model(scene);
    const PocketBed bed(scene, model.turbulence());
    const double longest = 200.0 * scene.sediment.diameter / scene.flow.shear_velocity;  // s
    for (int i = 0; i < 5; ++i) {
      Engine engine = make_stream(scene.ensemble.seed, static_cast<std::uint64_t>(i));
      FluidPath fluid = model.start_fluid(engine);
      const PocketSite site{draw_bed_key(scene.bed.law.geometry, engine), 1};
      const BedPhase phase = bed.run(*bed.settles(Vec2(0.0, 0.0), false, site, engine), fluid, engine);
      INFO(sampling << " grain " << i);
      REQUIRE_FALSE(phase.lifted_off);
      CHECK(phase.rest_time == Approx(longest).epsilon(0.02));  // within a fluid sample (T_L / 2)
    }
  }
}

// A trajectory draws every flight, the rocks too: each labelled with a hop of the file (a rock with the deposition
// whose bed phase it belongs to), in time order.
TEST_CASE("trajectory: a rock's flight belongs to the hop before it, and time runs on", "[rolling][trajectory]") {
  // Near the threshold, where a fifth of the lift-offs rock and most grains end at rest, some after a rock.
  const Scene s = scene_of("validation/nino_1994_gravel_15mm.toml", {"flow.transport_stage=0.7"});
  std::uint64_t rocks = 0, points = 0;
  for (std::uint64_t g = 0; g < 40; ++g) {
    const Trajectory t = trace_grain(s, initial_takeoff_velocity(s), 20, 0, g);
    for (const Hop& h : t.hops) rocks += h.rocks.count;
    double last = 0.0;
    for (const TrajectoryPoint& p : t.points) {
      REQUIRE(p.hop < t.hops.size());
      REQUIRE(p.sample.t >= last);
      last = p.sample.t;
      ++points;
    }
  }
  INFO(rocks << " rocks in 40 gravel grains' trajectories");
  CHECK(rocks > 0);
  CHECK(points > 1000);
}
