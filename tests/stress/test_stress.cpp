// The stress suite (ctest -L stress): the engine over the corners of its accepted inputs.
// Nowhere a NaN or Inf, no hang (every hop ends within its step limit), every hop counted in one outcome,
// and no energy gained at a coulomb contact. SALTATION_STRESS_SCALE (default 1) scales the sizes; the
// sanitizer build runs a tenth of them.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "saltation/core/constants.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/physics/collision.hpp"

using namespace saltation;

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr double kBuildScale = 0.1;
#else
constexpr double kBuildScale = 1.0;
#endif

double scale() {
  const char* text = std::getenv("SALTATION_STRESS_SCALE");
  return kBuildScale * (text ? std::max(0.001, std::atof(text)) : 1.0);
}
std::uint64_t scaled(double n) { return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(n * scale())); }

const std::string kDefault = std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml";

// One stress scene: the default scene with `overrides`, a deep enough flow for any grain, a small ensemble.
Scene stress_scene(double diameter_mm, std::vector<std::string> overrides) {
  const double D = diameter_mm * 1e-3;
  overrides.push_back(fmt::format("sediment.diameter={}", D));
  overrides.push_back(fmt::format("flow.depth={}", std::max(0.05, 40.0 * D)));
  overrides.push_back("ensemble.seed=7");
  return load_scene(kDefault, overrides);
}

// The checks every ensemble meets: outcomes add up, hops and steps bounded, statistics finite.
void check_ensemble(const Scene& scene, const EnsembleResult& r) {
  const std::uint64_t planned = scene.ensemble.grains * (scene.ensemble.burn_in + scene.ensemble.hops);
  CHECK(std::accumulate(r.outcomes.begin(), r.outcomes.end(), std::uint64_t{0}) == r.hops_flown);
  CHECK(r.hops_flown <= planned);
  // A grain ends early only with an outcome that ends it (at most one per grain): above the surface,
  // suspended, a step failure, no takeoff, a deposition under bed.on_failure = "stop", or a deposited grain that
  // stays at rest.
  std::uint64_t ending = r.hops_flown - r.outcomes[static_cast<int>(Outcome::Rebound)];
  if (scene.bed.on_failure == FailurePolicy::Reentrain)
    ending -= r.outcomes[static_cast<int>(Outcome::Deposition)] - r.rest.stayed_at_rest;
  CHECK(ending <= scene.ensemble.grains);
  CHECK((r.hops_flown == planned || ending > 0));
  CHECK(r.steps <= r.hops_flown * scene.integrator.max_steps);
  for (const QuantityStats& q : r.quantities) {
    INFO(to_string(q.quantity));
    CHECK(q.nonfinite == 0);
    if (q.moments.n > 0) CHECK(std::isfinite(q.moments.mean_or_nan()));
    if (q.moments.n > 1) CHECK(std::isfinite(q.moments.std()));
    CHECK(q.histogram.total() == q.moments.n);
  }
  if (r.hops_flown > 0 && r.velocity_flux.value == r.velocity_flux.value) CHECK(std::isfinite(r.velocity_flux.value));
}
}  // namespace

TEST_CASE("stress: ensembles over grain size, stage, e, f, friction law, tolerance and the optional physics",
          "[stress]") {
  const double diameters_mm[] = {0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0};
  const double stages[] = {1.01, 1.5, 2.5, 5.0, 10.0, 20.0};
  const double unit[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const double tolerances[] = {1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  const char* laws[] = {"coulomb", "paper"};
  const char* turbulence[] = {"none", "nezu-nakagawa"};
  const char* collisions[] = {"none", "stochastic", "mean-force"};
  const std::uint64_t scenes = scaled(132);
  for (std::uint64_t k = 0; k < scenes; ++k) {
    // Strides coprime with each list's length: every value of every list comes up, in changing company.
    const double D = diameters_mm[k % 11], stage = stages[(5 * k) % 6], rtol = tolerances[(k / 11 + k) % 6];
    const bool basset = k % 7 == 3, tight = rtol < 1e-9;
    std::vector<std::string> o = {
        fmt::format("flow.transport_stage={}", stage), fmt::format("bed.restitution={}", unit[k % 5]),
        fmt::format("bed.friction={}", unit[(3 * k + 1) % 5]), fmt::format("bed.friction_law=\"{}\"", laws[k % 2]),
        fmt::format("integrator.rtol={}", rtol), fmt::format("integrator.atol={}", rtol * 1e-3),
        fmt::format("flow.turbulence=\"{}\"", turbulence[(k / 2) % 2]),
        fmt::format("grain_collisions.mode=\"{}\"", collisions[k % 3]), "grain_collisions.concentration=0.05",
        fmt::format("grain_collisions.restitution={}", unit[(2 * k) % 5]),
        fmt::format("grain_collisions.friction={}", unit[(k + 2) % 5]),
        fmt::format("grain_collisions.friction_law=\"{}\"", laws[(k / 3) % 2]),
        fmt::format("forces.basset=\"{}\"", basset ? "on" : "off"), "integrator.max_steps=20000",
        fmt::format("ensemble.grains={}", tight || basset ? 3 : 12), "ensemble.hops=8", "ensemble.burn_in=1"};
    if ((k / 2) % 2 == 0) o.push_back("bed.entrainment=\"fixed\"");
    if (k % 4 == 1) o.push_back("bed.collision_angle_pdf=\"landing-position\"");
    if (k % 5 == 2) o.push_back("bed.on_failure=\"stop\"");
    const Scene scene = stress_scene(D, o);
    INFO("scene " << k << ": D = " << D << " mm, " << fmt::format("{}", fmt::join(o, " ")));
    check_ensemble(scene, run_ensemble(scene, RunOptions{1}));
  }
}

TEST_CASE("stress: a coulomb contact never gains energy, at any angle, e, f, mass ratio or grazing incidence",
          "[stress]") {
  const double incidences_deg[] = {1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0, 30.0, 60.0, 89.0, 89.999999};
  const double masses[] = {1e-3, 1.0, 500.0, 1e6, std::numeric_limits<double>::infinity()};
  const int angles = static_cast<int>(scaled(181));
  std::uint64_t contacts = 0;
  for (double e = 0.0; e <= 1.0; e += 0.125)
    for (double f = 0.0; f <= 1.0; f += 0.125)
      for (double m : masses)
        for (double incidence : incidences_deg) {
          BedLaw bed;
          bed.contact = {e, f, FrictionLaw::Coulomb};
          bed.mass_ratio = m;
          const Vec2 v(std::cos(incidence * deg), -std::sin(incidence * deg));
          const AngleRange range = admissible_range(incidence * deg);
          REQUIRE(std::isfinite(range.lo));
          REQUIRE(std::isfinite(range.hi));
          for (int i = 0; i <= angles; ++i) {
            const double alpha = range.lo + (range.hi - range.lo) * i / angles;
            const Rebound r = rebound(v, alpha, bed);
            INFO("e " << e << " f " << f << " mass ratio " << m << " incidence " << incidence << " alpha " << alpha);
            REQUIRE(std::isfinite(r.velocity.x()));
            REQUIRE(std::isfinite(r.velocity.y()));
            REQUIRE(r.velocity.squaredNorm() <= v.squaredNorm() * (1.0 + 1e-12));  // the bed sphere at rest
            // A binary collision of equal grains: the pair's kinetic energy.
            const Vec2 v2(0.3 * std::sin(alpha), -0.2);
            const CollisionOutcome c = collide(v, v2, 1.0, m, alpha, bed.contact);
            const double before = v.squaredNorm() + (std::isinf(m) ? 0.0 : m * v2.squaredNorm());
            const double after = c.v1.squaredNorm() + (std::isinf(m) ? 0.0 : m * c.v2.squaredNorm());
            if (std::isinf(m)) REQUIRE((c.v1 - v2).squaredNorm() <= (v - v2).squaredNorm() * (1.0 + 1e-12));
            else REQUIRE(after <= before * (1.0 + 1e-12) + 1e-300);
            ++contacts;
          }
        }
  CHECK(contacts > 10000);
}

TEST_CASE("stress: single flights at tolerances 1e-3 ... 1e-12, grazing takeoffs and the extreme grains end",
          "[stress]") {
  const double diameters_mm[] = {0.05, 0.5, 64.0};
  const double tolerances[] = {1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 1e-12};
  const double takeoffs_deg[] = {1e-6, 0.01, 1.0, 45.0, 89.9};
  for (double D : diameters_mm)
    for (double rtol : tolerances)
      for (const char* basset : {"off", "on"}) {
        const Scene scene = stress_scene(D, {fmt::format("integrator.rtol={}", rtol),
                                             fmt::format("integrator.atol={}", rtol * 1e-3),
                                             fmt::format("forces.basset=\"{}\"", basset), "flow.turbulence=\"none\""});
        const SaltationModel model(scene);
        Engine engine = make_stream(3, 0);
        for (double a : takeoffs_deg) {
          const Vec2 v0 = 2.0 * scene.flow.shear_velocity * Vec2(std::cos(a * deg), std::sin(a * deg));
          const Flight f = model.fly(v0, engine);
          INFO("D " << D << " mm, rtol " << rtol << ", basset " << basset << ", takeoff " << a << " deg");
          CHECK(f.steps <= scene.integrator.max_steps);
          CHECK(std::isfinite(f.length));
          CHECK(std::isfinite(f.height));
          CHECK(std::isfinite(f.duration));
          CHECK(std::isfinite(f.impact_velocity.x()));
          CHECK(std::isfinite(f.impact_velocity.y()));
        }
      }
}

TEST_CASE("stress: 10^6 hops on one grain, every hop counted and finite", "[stress]") {
  // The paper's bed with the fixed restart: a grain may stay at rest in a pocket, and on the random bed a rebound
  // in contact with two bed grains can end it as no_takeoff (about once in 5e4 hops).
  const Scene scene = stress_scene(0.5, {"flow.turbulence=\"none\"", "integrator.rtol=1e-4", "integrator.atol=1e-7",
                                         "bed.entrainment=fixed", "bed.geometry=regular"});
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, 0);
  const std::uint64_t hops = scaled(1e6);
  std::array<std::uint64_t, kOutcomeCount> outcomes{};
  std::uint64_t nonfinite = 0, landed = 0, next_index = 0, out_of_order = 0;
  const std::uint64_t flown = follow_grain(model, initial_takeoff_velocity(scene), hops, engine, [&](const Hop& h) {
    ++outcomes[static_cast<int>(h.outcome)];
    if (h.index != next_index++) ++out_of_order;
    if (h.flight.status != FlightStatus::Landed) return;
    ++landed;
    for (double v : h.values) nonfinite += std::isfinite(v) ? 0 : 1;
  });
  CHECK(flown == hops);  // bed.on_failure = reentrain: the grain never stops
  CHECK(std::accumulate(outcomes.begin(), outcomes.end(), std::uint64_t{0}) == hops);
  CHECK(out_of_order == 0);
  CHECK(nonfinite == 0);
  CHECK(landed > hops / 2);
}
