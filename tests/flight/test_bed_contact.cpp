// The landing-position impact: the first contact of the grain's path with a bed sphere (BedContactEvent),
// against analytic ray-circle and parabola-circle contacts, and its alpha against the straight-approach law.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>
#include <boost/random/uniform_real_distribution.hpp>

#include "saltation/config/scene.hpp"
#include "saltation/core/constants.hpp"
#include "saltation/flight/events.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/physics/bed_row.hpp"
#include "saltation/physics/landing.hpp"
#include "../test_support.hpp"

using namespace saltation;

namespace {
// A straight path at unit speed, x = p + t d, in the shape of a stepper's dense output.
struct LinePath {
  Vec2 p, d;
  double dense(double t, std::size_t i) const {
    switch (i) {
      case 0: return p.x() + t * d.x();
      case 1: return p.y() + t * d.y();
      case 2: return d.x();
      default: return d.y();
    }
  }
  Vec2 at(double t) const { return p + t * d; }
  // No step: its ends never match a time asked for, so value_at takes every value from dense().
  double previous_time() const { return std::numeric_limits<double>::quiet_NaN(); }
  double current_time() const { return std::numeric_limits<double>::quiet_NaN(); }
  std::array<double, 4> state() const { return {}; }
  std::array<double, 4> previous_state() const { return {}; }
};

// Distance from q to the nearest bed sphere centre (phase + k, -1/2), by brute force over k.
double centre_distance(const Vec2& q, double phase) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = -20; k <= 60; ++k) best = std::min(best, (q - Vec2(phase + k, -0.5)).norm());
  return best;
}

// First s > 0 where the ray p + s d enters the unit circle about c, or +infinity.
double ray_entry(const Vec2& p, const Vec2& d, const Vec2& c) {
  const Vec2 r = p - c;
  const double b = r.dot(d), disc = b * b - (r.squaredNorm() - 1.0);
  if (disc <= 0.0) return std::numeric_limits<double>::infinity();
  const double s = -b - std::sqrt(disc);
  return s > 1e-12 ? s : std::numeric_limits<double>::infinity();
}

// The mean flow: these tests compare one deterministic path flown twice.
Scene landing_scene() {
  Scene s = load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml",
                       {"bed.geometry=regular", "bed.collision_angle_pdf=landing-position", "flow.turbulence=none"});
  return s;
}
}  // namespace

TEST_CASE("bed contact: a straight path touches where the ray-sphere intersection says", "[flight][landing]") {
  Engine engine = make_stream(7, 0);
  boost::random::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const double incidence : {3.0, 14.0, 30.0, 45.0, 70.0, 100.0, 150.0}) {
    const Vec2 d(std::cos(incidence * deg), -std::sin(incidence * deg));
    for (int i = 0; i < 200; ++i) {
      const double phase = uniform(engine), x_cross = 0.3;
      const LinePath line{Vec2(x_cross, 0.5) - 2.0 / std::sin(incidence * deg) * d, d};  // starts at y = 2.5
      flight::BedContactEvent event(BedPlace{line.p.y(), phase});
      const flight::ImpactEvent hit = event.locate_in(line, 0.0, 40.0);
      REQUIRE(hit.landed);
      const Vec2 q = line.at(hit.t);
      CHECK(std::abs(centre_distance(q, phase) - 1.0) < 1e-9);
      CHECK(bed_contact_alpha(q.x(), q.y(), phase) == Approx(ray_cast_alpha(incidence * deg, x_cross - phase)).margin(1e-9));
    }
  }
}

TEST_CASE("bed contact: a takeoff in contact clears its sphere and lands on the next one", "[flight][landing]") {
  const double phase = 0.25, alpha = 110.0 * deg;
  const Vec2 centre(phase, -0.5), start = centre + contact_normal(alpha);
  SECTION("leaving upstream and down, it hits the upstream neighbour where the ray does") {
    const Vec2 d(std::cos(185.0 * deg), std::sin(185.0 * deg));
    REQUIRE(contact_normal(alpha).dot(d) > 0.0);
    const LinePath line{Vec2(0.0, start.y()), d};  // the hop's own x starts at 0: phase relative to it
    flight::BedContactEvent relative(BedPlace{start.y(), phase - start.x()});
    const flight::ImpactEvent hit = relative.locate_in(line, 0.0, 5.0);
    REQUIRE(hit.landed);
    CHECK(hit.t == Approx(ray_entry(start, d, Vec2(phase - 1.0, -0.5))).epsilon(1e-12));
  }
  SECTION("moving into its sphere, it never clears and lands where it started") {
    flight::BedContactEvent event(BedPlace{start.y(), phase - start.x()});
    const LinePath line{Vec2(0.0, start.y()), -contact_normal(alpha + 0.3)};
    const flight::ImpactEvent hit = event.locate_in(line, 0.0, 0.5);
    CHECK(hit.landed);
    CHECK(hit.t < 1e-12);
  }
}

TEST_CASE("bed contact: a drag-free flight ends at the parabola's first contact", "[flight][landing]") {
  Scene s = landing_scene();
  s.forces.drag = DragLaw::None;
  s.forces.lift = LiftLaw::None;
  s.forces.added_mass_coefficient = 0.0;
  const SaltationModel model(s);
  const double D = s.sediment.diameter;
  const double g = (s.sediment.density / s.fluid.density - 1.0) / (s.sediment.density / s.fluid.density) * s.fluid.gravity;
  const Vec2 v0(0.12, 0.09);  // m/s
  Engine engine = make_stream(3, 0);
  for (const double phase : {0.0, 0.17, 0.5, 0.71, 0.93}) {
    for (const double y0 : {0.5, 0.42}) {
      if (bed_gap(0.0, y0, phase) < 0.0) continue;  // inside a sphere: not a place
      const auto path = [&](double t) { return Vec2(v0.x() * t / D, y0 + (v0.y() * t - 0.5 * g * t * t) / D); };
      // The exact first contact: the first sign change of the distance on a fine grid, bisected.
      double a = 0.0, b = 1e-6;
      while (centre_distance(path(b), phase) > 1.0) b += 1e-6;
      a = b - 1e-6;
      for (int i = 0; i < 100; ++i) {
        const double m = 0.5 * (a + b);
        (centre_distance(path(m), phase) > 1.0 ? a : b) = m;
      }
      const Flight f = model.fly(v0, engine, {}, 0, BedPlace{y0, phase});
      REQUIRE(f.status == FlightStatus::Landed);
      REQUIRE(f.contact_alpha);
      CHECK(f.duration == Approx(b).epsilon(1e-9));
      CHECK(f.length / D == Approx(path(b).x()).epsilon(1e-9));
      CHECK(std::abs(centre_distance(Vec2(f.length / D, f.end.y), phase) - 1.0) < 1e-9);
      CHECK(bed_gap(0.0, f.end.y, f.end.phase) == Approx(0.0).margin(1e-9));  // the place is relative to the end
    }
  }
}

TEST_CASE("bed contact: uniform law flies from and to the contact plane, with no contact alpha", "[flight][landing]") {
  Scene s = landing_scene();
  s.bed.law.angle_pdf = CollisionAnglePdf::Uniform;
  Engine engine = make_stream(3, 0);
  const Vec2 v0(0.12, 0.09);
  const Flight a = SaltationModel(s).fly(v0, engine), b = SaltationModel(s).fly(v0, engine, {}, 0, BedPlace{0.4, 0.3});
  CHECK(!a.contact_alpha);
  CHECK(a.length == b.length);
  CHECK(a.duration == b.duration);
  CHECK(incidence_angle(a.impact_velocity) < pi / 2);
}

// Over random phases, the alpha of one fixed path (the flow does not see the bed) against the straight-line
// ray cast at its incidence at the contact plane: the same where the approach is straight over the last D,
// different where it curves (a slow, low hop).
TEST_CASE("bed contact: alpha over random phases follows the straight-approach law where the path is straight",
          "[flight][landing]") {
  const Scene s = landing_scene();
  Scene plane = s;
  plane.bed.law.angle_pdf = CollisionAnglePdf::Uniform;
  const SaltationModel model(s), plane_model(plane);
  const double u_star = s.flow.shear_velocity;
  const std::size_t n = 3000;
  struct Case {
    Vec2 v0;  // u*
    bool straight;
  };
  for (const Case& c : {Case{Vec2(6.0, 4.0), true}, Case{Vec2(2.0, 6.0), true}, Case{Vec2(0.5, 0.6), false}}) {
    Engine engine = make_stream(11, 0);
    const Flight at_plane = plane_model.fly(c.v0 * u_star, engine);
    const double incidence = incidence_angle(at_plane.impact_velocity);
    std::vector<double> alphas;
    for (std::size_t i = 0; i < n; ++i) {
      const Flight f = model.fly(c.v0 * u_star, engine, {}, 0, random_bed_place(engine));
      REQUIRE(f.contact_alpha);
      alphas.push_back(*f.contact_alpha);
    }
    const std::vector<double> straight = ray_cast_alphas(incidence, n, 5);
    const double d = ks_statistic(alphas, straight), p = ks_p_value(d, n, n);
    INFO("v0 = (" << c.v0.x() << ", " << c.v0.y() << ") u*, incidence " << incidence / deg << " deg: KS D = " << d
                  << ", p = " << p);
    if (c.straight) CHECK(p > 1e-3);
    if (!c.straight) CHECK(p < 1e-6);
  }
}

TEST_CASE("random bed: a flight ends on the contact circle of the sphere it reports struck", "[flight][landing]") {
  Scene s = landing_scene();
  s.bed.law.geometry = BedGeometry{BedGeometryKind::Random, 0.25, 0.15};
  const SaltationModel model(s);
  Engine engine = make_stream(5, 0);
  const double u_star = s.flow.shear_velocity;
  int flown = 0;
  for (int i = 0; i < 400; ++i) {
    const std::uint64_t key = draw_bed_key(s.bed.law.geometry, engine);
    const BedSphere a = random_bed_sphere(s.bed.law.geometry, key, 0), b = random_bed_sphere(s.bed.law.geometry, key, 1);
    const BedSphere pocket = pocket_centre(a, b);
    const Flight f = model.fly(Vec2(3.0, 6.0) * u_star, engine, {}, 0, BedPlace{pocket.y, -pocket.x, key});
    if (f.status == FlightStatus::NoTakeoff) continue;  // a takeoff into a sphere it touches
    REQUIRE(f.status == FlightStatus::Landed);
    REQUIRE(f.contact_alpha);
    REQUIRE(f.length != 0.0);
    ++flown;
    const BedSphere c = random_bed_sphere(s.bed.law.geometry, key, f.struck_sphere);
    // The end place is the grain's frame: the struck centre at (c.x + phase, c.y), the grain at (0, y).
    const double dx = -(c.x + f.end.phase), dy = f.end.y - c.y;
    CHECK(std::hypot(dx, dy) == Approx(1.0).epsilon(1e-9));
    CHECK(std::atan2(dy, dx) == Approx(*f.contact_alpha).margin(1e-9));
  }
  INFO(flown << " of 400 takeoffs at 63 degrees left their pocket (most: > 90 %)");
  CHECK(flown > 360);
}

namespace {
// LaneBedClearance's rule, from the spheres themselves: the step from a to e (x, y, u, v) stays above the random
// bed when v does not turn from down to up and both ends are above the highest contact circle near them (the
// spheres centred within 1 + j of the ends' x span, while x moves one way), or above the highest one of all.
bool clear_by_definition(const BedGeometry& g, std::uint64_t key, double phase, const std::array<double, 4>& a,
                         const std::array<double, 4>& e) {
  if (a[3] < 0.0 && e[3] > 0.0) return false;
  const double top = bed_contact_top(g);
  if (a[1] > top && e[1] > top) return true;
  if ((a[2] > 0.0) != (e[2] > 0.0)) return false;
  const auto k0 = static_cast<std::int64_t>(std::floor(std::min(a[0], e[0]) - 1.0 - phase - g.spacing_jitter));
  const auto k1 = static_cast<std::int64_t>(std::floor(std::max(a[0], e[0]) + 1.0 - phase + g.spacing_jitter)) + 1;
  if (k1 - k0 > flight::BedContactEvent::kWindow) return false;
  double local = -std::numeric_limits<double>::infinity();
  for (std::int64_t k = k0; k <= k1; ++k) local = std::max(local, random_bed_sphere(g, key, k).y + 1.0);
  return a[1] > local && e[1] > local;
}

// The steps of `count` batches of W lanes, checked twice (the first check draws the lanes' rows of spheres);
// returns how many the second check cleared below the highest circle top.
template <int W>
int check_lane_clearance(const BedGeometry& g, std::uint64_t key, int count, Engine& engine) {
  boost::random::uniform_real_distribution<double> x(0.0, 40.0), dx(-0.6, 1.6), y(0.2, 1.4), w(-1.0, 1.0),
      phase(-0.5, 0.5);
  int low_clear = 0;
  for (int batch = 0; batch < count; ++batch) {
    flight::LaneBedClearance<W> clearance(g);
    std::array<Lane<W>, 4> a{}, e{};
    std::array<double, W> phases{};
    for (int j = 0; j < W; ++j) {
      phases[j] = phase(engine);
      clearance.start(j, phases[j]);
      a[0][j] = x(engine);
      e[0][j] = a[0][j] + dx(engine);
      for (int i = 1; i < 4; ++i) {
        a[i][j] = i == 1 ? y(engine) : w(engine);
        e[i][j] = i == 1 ? y(engine) : w(engine);
      }
    }
    LaneMask<W> all{};
    for (int j = 0; j < W; ++j) all.m[j] = -1;
    const auto top_of = [&](int, std::int64_t k) { return random_bed_sphere(g, key, k).y + 1.0; };
    const LaneMask<W> first = clearance.clear(a, e, all, top_of), second = clearance.clear(a, e, all, top_of);
    for (int j = 0; j < W; ++j) {
      const std::array<double, 4> aj{a[0][j], a[1][j], a[2][j], a[3][j]}, ej{e[0][j], e[1][j], e[2][j], e[3][j]};
      const bool expected = clear_by_definition(g, key, phases[j], aj, ej);
      INFO("lane " << j << " of width " << W << ": a = (" << aj[0] << ", " << aj[1] << "), e = (" << ej[0] << ", "
                   << ej[1] << ")");
      REQUIRE(second[j] == expected);
      REQUIRE((!first[j] || expected));  // before its row is drawn a lane clears only above every sphere
      low_clear += expected && !(aj[1] > bed_contact_top(g) && ej[1] > bed_contact_top(g));
    }
  }
  return low_clear;
}
}  // namespace

TEST_CASE("random bed: the lanes' clearance check clears a step exactly when its rule says, at every width",
          "[flight][landing]") {
  const BedGeometry g{BedGeometryKind::Random, 0.2, 0.1};
  Engine engine = make_stream(11, 0);
  const int low8 = check_lane_clearance<8>(g, 1234, 1000, engine);
  const int low1 = check_lane_clearance<1>(g, 1234, 8000, engine);
  INFO(low8 << " and " << low1 << " of 8000 steps cleared below the highest contact circle of the bed");
  CHECK(low8 > 400);
  CHECK(low1 > 400);
}
