#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "saltation/config/derived.hpp"
#include "saltation/config/quantities.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/ensemble/pilot.hpp"

using namespace saltation;

namespace {
// Deep water (xi ~ 0 at the bed, so the drift of w is negligible), velocities in u*, times in D/u*.
OpenChannelTurbulence deep_turbulence() { return {1.0, 0.41, 0.25, 1.0e4, 1.0 / 12.5}; }

TurbulentEntrainment law_with_threshold(double threshold, double max_rest = 1.0e4) {
  TurbulentEntrainment law;
  law.turbulence = deep_turbulence();
  law.mean_velocity = 7.6;
  law.threshold = threshold;
  law.max_rest = max_rest;
  return law;
}

// A path whose end is a stationary sample at the deposition (t = 0).
FluidPath resting_path(Engine& engine) {
  FluidPath p;
  p.to = stationary_sample(engine);
  return p;
}

// P(X > 0, Y > 0) for standard normals with correlation r (Sheppard).
double orthant(double r) { return 0.25 + std::asin(r) / (2.0 * M_PI); }

// The default scene on the regular bed at a reduced size, with turbulence in the flight and turbulent entrainment
// when `turbulent` is set, without either otherwise.
Scene default_scene_of(std::uint64_t grains, std::vector<std::string> extra = {}, bool turbulent = true) {
  std::vector<std::string> overrides = {"ensemble.grains=" + std::to_string(grains), "bed.geometry=regular",
                                        turbulent ? "flow.turbulence=nezu-nakagawa" : "flow.turbulence=none",
                                        turbulent ? "bed.entrainment=turbulent" : "bed.entrainment=fixed"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", overrides);
}

// The scene's turbulence in the flight's units (U = u*), for a model built without it.
OpenChannelTurbulence scene_turbulence(const Scene& s) {
  const double D = s.sediment.diameter;
  return {1.0, s.flow.karman, s.flow.zero_plane_depth / D, s.flow.depth / D,
          s.fluid.kinematic_viscosity / (s.flow.shear_velocity * D)};
}
}  // namespace

TEST_CASE("turbulent entrainment, threshold far below the mean: the rest ends at the first sample with v' > 0",
          "[entrainment]") {
  const TurbulentEntrainment law = law_with_threshold(-1.0e9);
  const OpenChannelTurbulence& t = law.turbulence;
  const double dt = t.sample_interval(0.5), a = std::exp(-dt / t.lagrangian_time(0.5));
  Engine engine = make_stream(7, 0);
  const int n = 40000;
  int at_once = 0, within_one = 0;
  for (int k = 0; k < n; ++k) {
    FluidPath p = resting_path(engine);
    const Restart r = law.restart(p, engine);
    REQUIRE(r.entrained);
    at_once += r.rest_time == 0.0;
    within_one += r.rest_time <= dt * (1.0 + 1e-9);
    // The takeoff is the fluid velocity of the exceeding sample, which starts the next hop's path at t = 0.
    const Vec2 u = fluctuation(t, p.from, 0.5);
    CHECK(r.velocity.y() > 0.0);
    CHECK(r.velocity.x() == law.mean_velocity + u.x());
    CHECK(r.velocity.y() == u.y());
    CHECK(p.t_from == 0.0);
    CHECK(p.t_to == Approx(dt));
  }
  // The samples are an Ornstein-Uhlenbeck process with lag correlation a: P(w0 > 0) and P(w0 > 0 or w1 > 0).
  const double sigma = 0.5 / std::sqrt(n);
  CHECK(std::abs(at_once / double(n) - 0.5) < 4.0 * sigma);
  CHECK(std::abs(within_one / double(n) - (1.0 - orthant(a))) < 4.0 * sigma);
}

TEST_CASE("turbulent entrainment at the mean: both u' > 0 and v' > 0, with the Reynolds-stress correlation",
          "[entrainment]") {
  const TurbulentEntrainment law = law_with_threshold(7.6);
  const double rho = law.turbulence.correlation(0.5);
  REQUIRE(rho < -0.1);  // ejections and sweeps: u' and v' of opposite signs
  Engine engine = make_stream(8, 0);
  const int n = 40000;
  int at_once = 0;
  for (int k = 0; k < n; ++k) {
    FluidPath p = resting_path(engine);
    const Restart r = law.restart(p, engine);
    at_once += r.rest_time == 0.0;
    CHECK(r.velocity.x() > law.threshold);
  }
  CHECK(std::abs(at_once / double(n) - orthant(rho)) < 4.0 * std::sqrt(orthant(rho) / n));
}

TEST_CASE("turbulent entrainment, threshold far above the flow: the grain stays at rest for the longest rest",
          "[entrainment]") {
  TurbulentEntrainment law = law_with_threshold(1.0e9, 50.0);
  law.velocity_scale = 0.02;
  law.time_scale = 0.025;
  Engine engine = make_stream(9, 0);
  FluidPath p = resting_path(engine);
  const Restart r = law.restart(p, engine);
  CHECK_FALSE(r.entrained);
  CHECK(r.rest_time == 50.0 * 0.025);  // in s
  CHECK(p.t_to >= 50.0);
  CHECK(p.t_to < 50.0 + law.turbulence.sample_interval(0.5) * (1.0 + 1e-9));
}

TEST_CASE("turbulent entrainment from a scene: threshold from tau*c, SI units, and it needs turbulence",
          "[entrainment]") {
  Scene s = default_scene_of(1);
  s.bed.entrainment = EntrainmentLaw::Turbulent;
  const OpenChannelTurbulence t = scene_turbulence(s);
  const TurbulentEntrainment law = turbulent_entrainment(s, t);
  // experiments/default.toml: tau*/tau*c = 2.5.
  CHECK(law.threshold / law.mean_velocity == Approx(std::sqrt(1.0 / 2.5)).epsilon(1e-12));
  CHECK(law.velocity_scale == s.flow.shear_velocity);
  CHECK(law.time_scale == Approx(s.sediment.diameter / s.flow.shear_velocity));
  CHECK(law.max_rest == s.bed.max_rest_time);
  CHECK_THROWS_AS(Entrainment(s, nullptr), InputError);
  // The fixed rule restarts at once at ensemble.takeoff_velocity_ustar and leaves the fluid path alone.
  s.bed.entrainment = EntrainmentLaw::Fixed;
  Engine engine = make_stream(1, 0);
  FluidPath p = resting_path(engine);
  const FluidPath before = p;
  const Restart r = Entrainment(s, nullptr).restart(p, engine);
  CHECK(r.entrained);
  CHECK(r.rest_time == 0.0);
  CHECK(r.velocity.x() == initial_takeoff_velocity(s).x());
  CHECK(r.velocity.y() == initial_takeoff_velocity(s).y());
  CHECK(std::memcmp(&p, &before, sizeof(FluidPath)) == 0);
}

TEST_CASE("follow_grain with turbulent entrainment: depositions rest, and the next hop takes off with the fluid",
          "[entrainment]") {
  Scene s = default_scene_of(1);
  s.bed.entrainment = EntrainmentLaw::Turbulent;
  const SaltationModel model(s);
  const Entrainment law(s, model.turbulence());
  std::vector<Hop> hops;
  for (std::uint64_t g = 0; g < 20; ++g) {
    Engine engine = make_stream(3, g);
    follow_grain(model, law, initial_takeoff_velocity(s), 30, engine, [&](const Hop& h) { hops.push_back(h); });
  }
  int depositions = 0;
  for (std::size_t k = 0; k + 1 < hops.size(); ++k) {
    const Hop &h = hops[k], &next = hops[k + 1];
    if (h.outcome != Outcome::Deposition || !h.reentrained) continue;
    ++depositions;
    CHECK(h.rest_time >= 0.0);
    CHECK(h.rest_time < s.bed.max_rest_time * s.sediment.diameter / s.flow.shear_velocity);
    CHECK(next.start == StartKind::Entrainment);
    CHECK(next.flight.takeoff_velocity.y() > 0.0);
    CHECK(next.flight.takeoff_velocity.x() != initial_takeoff_velocity(s).x());
  }
  CHECK(depositions > 20);
  // A grain that cannot leave within a very short longest rest stays at rest: it ends the grain.
  s.bed.max_rest_time = 1e-9;
  const SaltationModel short_rest(s);
  const Entrainment capped(s, short_rest.turbulence());
  int stayed = 0;
  for (std::uint64_t g = 0; g < 20; ++g) {
    Engine engine = make_stream(3, g);
    std::vector<Hop> grain;
    follow_grain(short_rest, capped, initial_takeoff_velocity(s), 30, engine,
                 [&](const Hop& h) { grain.push_back(h); });
    if (grain.back().stayed_at_rest) {
      ++stayed;
      CHECK(grain.back().outcome == Outcome::Deposition);
      CHECK_FALSE(grain.back().reentrained);
    }
  }
  CHECK(stayed > 0);
}

namespace {
// The largest ratio count / mean of its four neighbours (two on each side), over the bins that have four and
// whose neighbours hold a mean of at least 10 counts (Poisson noise in the tails cannot reach 3 there). The
// two bins at each end have no four neighbours: next to a bound (height 0) a steep density is not a spike.
double largest_spike(const std::vector<std::uint64_t>& c) {
  double worst = 0.0;
  for (std::size_t i = 2; i + 2 < c.size(); ++i) {
    const double mean = 0.25 * static_cast<double>(c[i - 2] + c[i - 1] + c[i + 1] + c[i + 2]);
    if (mean >= 10.0) worst = std::max(worst, static_cast<double>(c[i]) / mean);
  }
  return worst;
}

constexpr Quantity kSpikeQuantities[] = {Quantity::Length, Quantity::Height, Quantity::TakeoffAngle};

// The default scene's recorded hops (400 grains), with the given law, as histograms of kSpikeQuantities; the
// fixed law with the mean-flow flight, the turbulent one with turbulence in the flight when the scene has it.
std::vector<Histogram> default_scene_histograms(EntrainmentLaw entrainment) {
  // Heights from 0, the regular bed's bound (largest_spike skips the two bins at each end).
  Scene s = default_scene_of(400, {"histograms.height.min=0", "histograms.height.bins=100"},
                             entrainment == EntrainmentLaw::Turbulent);
  s.bed.entrainment = entrainment;
  const SaltationModel model(s);
  const Entrainment law(s, model.turbulence());
  std::vector<Histogram> h;
  for (Quantity q : kSpikeQuantities) h.emplace_back(histogram_spec(s, q));
  for (std::uint64_t g = 0; g < s.ensemble.grains; ++g) {
    Engine engine = make_stream(s.ensemble.seed, g);
    follow_grain(model, law, initial_takeoff_velocity(s), s.ensemble.burn_in + s.ensemble.hops, engine,
                 [&](const Hop& hop) {
                   if (hop.index < s.ensemble.burn_in || hop.flight.status != FlightStatus::Landed) return;
                   for (std::size_t k = 0; k < h.size(); ++k) h[k].fill(hop.values[static_cast<int>(kSpikeQuantities[k])]);
                 });
  }
  return h;
}
}  // namespace

// No bin of length, height or takeoff angle holds more than 3 times the mean of its four
// neighbours. The fixed restart fails it in the mean flow (every re-entrained grain flies the same hop); the
// turbulent law passes.
TEST_CASE("spike criterion: the fixed restart piles hops into one bin, turbulent entrainment does not",
          "[entrainment][spikes]") {
  const std::vector<Histogram> fixed = default_scene_histograms(EntrainmentLaw::Fixed);
  const std::vector<Histogram> turbulent = default_scene_histograms(EntrainmentLaw::Turbulent);
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    INFO(to_string(kSpikeQuantities[k]) << ": fixed " << largest_spike(fixed[k].counts()) << ", turbulent "
                                        << largest_spike(turbulent[k].counts()));
    CHECK(largest_spike(turbulent[k].counts()) <= 3.0);
    CHECK(largest_spike(fixed[k].counts()) > 3.0);
  }
}

TEST_CASE("turbulent entrainment in run_ensemble: bit-identical for 1 and 2 threads, refused without turbulence",
          "[entrainment]") {
  Scene s = default_scene_of(24, {"ensemble.hops=20", "ensemble.burn_in=3"});
  s.bed.entrainment = EntrainmentLaw::Turbulent;
  Scene mean_flow = default_scene_of(24, {"ensemble.hops=20", "ensemble.burn_in=3"}, false);
  mean_flow.bed.entrainment = EntrainmentLaw::Turbulent;  // as built in code, past the schema's validator
  CHECK_THROWS_AS(run_ensemble(mean_flow), InputError);
  REQUIRE(SaltationModel(s).turbulence());
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const EnsembleResult a = run_ensemble(s, one), b = run_ensemble(s, two);
  REQUIRE(a.reentrainments > 0);
  CHECK(a.rest.moments.n == a.reentrainments);
  CHECK(a.rest.moments.mean > 0.0);
  CHECK(std::memcmp(&a.rest.moments, &b.rest.moments, sizeof(Moments)) == 0);
  CHECK(a.outcomes == b.outcomes);
  for (int q = 0; q < kQuantityCount; ++q) {
    CHECK(a.quantities[q].histogram.counts() == b.quantities[q].histogram.counts());
    CHECK(std::memcmp(&a.quantities[q].moments, &b.quantities[q].moments, sizeof(Moments)) == 0);
  }
}

// The default bed (random, moment-balance) on the default scene: no bin of length, height or takeoff angle holds
// more than 3 times the mean of its four neighbours.
TEST_CASE("spike criterion: the default bed piles no hops into one bin", "[entrainment][spikes]") {
  const Scene s = load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", {"ensemble.grains=300"});
  const EnsembleResult r = run_ensemble(s);
  for (Quantity q : kSpikeQuantities) {
    const double spike = largest_spike(r.stats(q).histogram.counts());
    INFO(to_string(q) << ": " << spike);
    CHECK(spike <= 3.0);
    CHECK(spike > 1.0);  // bins with enough neighbours were compared
  }
}
