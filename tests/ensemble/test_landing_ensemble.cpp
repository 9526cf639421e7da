// The landing-position law through follow_grain: every rebound at the located contact's alpha, the next
// hop from the contact point, and results bit-identical for any thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/physics/landing.hpp"

using namespace saltation;

namespace {
Scene landing_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"bed.geometry=regular", "bed.entrainment=turbulent",
                                        "bed.collision_angle_pdf=landing-position", "ensemble.grains=24",
                                        "ensemble.hops=20", "ensemble.burn_in=3"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", overrides);
}
}  // namespace

TEST_CASE("landing-position: each rebound is eq 11 at the contact's alpha, and the next hop starts there",
          "[ensemble][landing]") {
  Scene s = landing_scene();
  s.bed.law.mass_ratio = std::numeric_limits<double>::infinity();
  s.bed.law.contact.friction = 0.0;
  const double D = s.sediment.diameter, e = s.bed.law.contact.restitution;
  const Trajectory tr = trace_grain(s, initial_takeoff_velocity(s), 300, 0);
  REQUIRE(tr.hops.size() == 300);
  std::size_t rebounds = 0, deposits = 0;
  for (std::size_t k = 0; k + 1 < tr.hops.size(); ++k) {
    const Hop& hop = tr.hops[k];
    REQUIRE(hop.flight.status == FlightStatus::Landed);
    REQUIRE(hop.flight.contact_alpha);
    const double alpha = *hop.flight.contact_alpha;
    CHECK(bed_gap(0.0, hop.flight.end.y, hop.flight.end.phase) == Approx(0.0).margin(1e-9));
    const Rebound r = rebound(hop.flight.impact_velocity, alpha, s.bed.law);
    CHECK(hop.rebound.alpha == alpha);
    CHECK(hop.rebound.velocity == r.velocity);
    // A fixed, frictionless sphere: the normal velocity reverses times e, the tangential one is kept.
    const Vec2 n = contact_normal(alpha), v = hop.flight.impact_velocity, w = hop.rebound.velocity;
    CHECK(w.dot(n) == Approx(-e * v.dot(n)).margin(1e-12));
    CHECK(((w - w.dot(n) * n) - (v - v.dot(n) * n)).norm() < 1e-12 * v.norm());
    // The next hop starts at the contact point after a rebound, on the contact plane after a deposit.
    const Hop& next = tr.hops[k + 1];
    double x_end = 0.0, y_end = 0.0, x_next = -1.0, y_next = -1.0;
    for (const TrajectoryPoint& p : tr.points) {
      if (p.hop == k) x_end = p.sample.position.x(), y_end = p.sample.position.y();
      if (p.hop == k + 1 && x_next < 0.0) x_next = p.sample.position.x(), y_next = p.sample.position.y();
    }
    CHECK(x_next == Approx(x_end).epsilon(1e-12));
    CHECK(y_end / D == Approx(hop.flight.end.y).epsilon(1e-12));
    if (hop.rebound.continues) {
      ++rebounds;
      CHECK(next.flight.takeoff_velocity == w);
      CHECK(y_next == Approx(y_end).epsilon(1e-12));
    } else {
      ++deposits;
      CHECK(y_next == Approx(0.5 * D).epsilon(1e-12));
    }
  }
  CHECK(rebounds > 100);
  CHECK(deposits > 0);
}

TEST_CASE("landing-position: bit-identical counts and moments for 1 and 2 threads", "[ensemble][landing]") {
  const Scene scene = landing_scene();
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two);
  CHECK(a.outcomes == b.outcomes);
  CHECK(a.rhs_evaluations == b.rhs_evaluations);
  for (int q = 0; q < kQuantityCount; ++q) {
    const QuantityStats &x = a.quantities[q], &y = b.quantities[q];
    CHECK(x.histogram.counts() == y.histogram.counts());
    CHECK(std::memcmp(&x.moments.mean, &y.moments.mean, sizeof(double)) == 0);
    CHECK(std::memcmp(&x.moments.m2, &y.moments.m2, sizeof(double)) == 0);
  }
  // The bed's phase is drawn per grain: the uniform law's ensemble differs.
  Scene uniform = scene;
  uniform.bed.law.angle_pdf = CollisionAnglePdf::Uniform;
  CHECK(run_ensemble(uniform, one).stats(Quantity::Length).moments.mean != a.stats(Quantity::Length).moments.mean);
}
