// Grain-bed collisions (section 4): the admissible range (ray construction, closed form, eq 13),
// the rebound by eq 11 with v2 = 0, the continuation criterion and the splash draw.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <boost/math/distributions/chi_squared.hpp>

#include "saltation/physics/bed.hpp"
#include "saltation/core/errors.hpp"

using namespace saltation;

namespace {
constexpr double pi = M_PI;
constexpr double deg = pi / 180.0;
const double inf = std::numeric_limits<double>::infinity();

BedLaw law(double e, double f, FrictionLaw friction = FrictionLaw::Paper, double ratio = inf) {
  return BedLaw{{e, f, friction}, ratio, 0.0};
}
Vec2 impact(double theta_deg) { return Vec2(std::cos(theta_deg * deg), -std::sin(theta_deg * deg)); }
}  // namespace

TEST_CASE("admissible range: ray construction equals the closed form at every incidence", "[bed]") {
  for (double th = 0.5; th < 180.0; th += 2.5) {
    const AngleRange g = admissible_range_geometric(th * deg);
    const AngleRange c = admissible_range(th * deg);
    INFO("incidence " << th);
    CHECK(g.lo == Approx(c.lo).margin(1e-9));
    CHECK(g.hi == Approx(c.hi).margin(1e-9));
  }
}

TEST_CASE("admissible range: (60, 120) deg for incidence >= 30, narrower below (paper section 4.1)", "[bed]") {
  for (double th : {30.0, 35.0, 45.0, 60.0, 89.0, 90.0}) {
    const AngleRange r = admissible_range_geometric(th * deg);
    CHECK(r.lo / deg == Approx(60.0).margin(1e-7));
    CHECK(r.hi / deg == Approx(120.0).margin(1e-7));
  }
  double previous_width = 0.0;
  for (double th = 1.0; th < 30.0; th += 1.0) {
    const AngleRange r = admissible_range_geometric(th * deg);
    CHECK(r.lo / deg == Approx(90.0 - th).margin(1e-7));  // "varies linearly with the incidence angle"
    CHECK(r.lo > 60.0 * deg);
    CHECK(r.hi < 120.0 * deg);
    CHECK(r.hi - r.lo > previous_width);  // widens with the incidence angle
    previous_width = r.hi - r.lo;
  }
  // An upstream-moving grain sees the mirror image.
  const AngleRange up = admissible_range(170.0 * deg), down = admissible_range(10.0 * deg);
  CHECK(up.lo == Approx(pi - down.hi));
  CHECK(up.hi == Approx(pi - down.lo));
}

TEST_CASE("eq 13: corrected equals the ray construction exactly, as printed it gives 148-180 deg", "[bed]") {
  for (double th = 0.5; th < 30.0; th += 0.5) {
    const double geometric = admissible_range_geometric(th * deg).hi;
    CHECK(alpha_max_eq13_corrected(th * deg) == Approx(geometric).margin(1e-9));
    CHECK(alpha_max_eq13_corrected(th * deg) == Approx(pi - th * deg - std::asin(1 - std::sin(th * deg))).margin(1e-13));
    const double printed = alpha_max_eq13_printed(th * deg) / deg;
    CHECK(printed > 148.0);
    CHECK(printed < 180.0);
  }
  CHECK(alpha_max_eq13_corrected(10.0 * deg) / deg == Approx(114.274).margin(1e-3));
  CHECK(alpha_max_eq13_printed(10.0 * deg) / deg == Approx(176.022).margin(1e-3));
}

TEST_CASE("contact_reachable: neighbours shadow the contacts the closed form excludes", "[bed]") {
  CHECK(contact_reachable(90.0 * deg, 45.0 * deg));
  CHECK_FALSE(contact_reachable(125.0 * deg, 45.0 * deg));  // inside the upstream neighbour
  CHECK_FALSE(contact_reachable(55.0 * deg, 45.0 * deg));   // inside the downstream neighbour
  CHECK_FALSE(contact_reachable(117.0 * deg, 10.0 * deg));  // path blocked by the upstream neighbour
  CHECK(contact_reachable(112.0 * deg, 10.0 * deg));
  CHECK_FALSE(contact_reachable(79.0 * deg, 10.0 * deg));   // the grain would be moving away
}

TEST_CASE("rebound: e = 1, f = 0 on an immovable bed is a mirror reflection", "[bed]") {
  // v' = v - 2 (v.n) n; the takeoff angle is 2 alpha + Theta_in - 180 deg.
  for (double th : {10.0, 30.0, 45.0, 70.0}) {
    for (double a = 90.0 - th + 0.5; a < 180.0; a += 3.0) {
      const Vec2 v = impact(th), n(std::cos(a * deg), std::sin(a * deg));
      const Rebound r = rebound(v, a * deg, law(1.0, 0.0));
      REQUIRE(r.approaching);
      CHECK((r.velocity - (v - 2 * v.dot(n) * n)).norm() < 1e-14);
      CHECK(r.takeoff_angle / deg == Approx(std::remainder(2 * a + th - 180.0, 360.0)).margin(1e-10));
      CHECK(r.velocity.norm() == Approx(1.0));
    }
  }
  // Fig 9's statements at Theta_in = 45 deg: unchanged at alpha = 45 (grazing), reversed at 135, and at 90
  // only the vertical component changes sign.
  const Vec2 v = impact(45.0);
  CHECK((rebound(v, 45.0 * deg, law(1, 0), Evaluation::Literal).velocity - v).norm() < 1e-15);
  CHECK((rebound(v, 135.0 * deg, law(1, 0)).velocity + v).norm() < 1e-15);
  CHECK((rebound(v, 90.0 * deg, law(1, 0)).velocity - Vec2(v.x(), -v.y())).norm() < 1e-15);
}

TEST_CASE("rebound: eq 11 with v2 = 0 and the mass ratio, for both laws", "[bed]") {
  for (double ratio : {1.0, 500.0, inf}) {
    for (double e : {1.0, 0.4}) {
      for (double f : {0.0, 0.6}) {
        for (double a = 65.0; a <= 175.0; a += 10.0) {
          const Vec2 v = impact(30.0);
          // Eq 11 with n from the grain (1) to the bed sphere (2): angle alpha + 180, and t = -(n rotated +90).
          const double b = (a + 180.0) * deg;
          const Vec2 n(std::cos(b), std::sin(b)), t(std::sin(b), -std::cos(b));
          const double w = std::isinf(ratio) ? 1.0 : ratio / (1.0 + ratio);
          const Vec2 eq11 = v - (n - f * t) * n.dot(v) * (1 + e) * w;
          const Rebound r = rebound(v, a * deg, law(e, f, FrictionLaw::Paper, ratio));
          INFO("ratio " << ratio << " e " << e << " f " << f << " alpha " << a);
          REQUIRE(r.approaching);
          CHECK((r.velocity - eq11).norm() < 1e-14);
          // Coulomb: the normal part is the same, the tangential one only slows the sliding, and no energy is gained.
          const Rebound c = rebound(v, a * deg, law(e, f, FrictionLaw::Coulomb, ratio));
          const Vec2 nn(std::cos(a * deg), std::sin(a * deg));
          CHECK(c.velocity.dot(nn) == Approx(eq11.dot(nn)).margin(1e-14));
          CHECK(c.velocity.norm() <= 1.0 + 1e-14);
        }
      }
    }
  }
  // The paper's 500: a 1 cm/s impact moves the bed sphere by at most 2/501 cm/s = 0.04 mm/s ("0.05 at the most").
  const CollisionOutcome bed_sphere = collide(Vec2(0, -1), Vec2::Zero(), 1.0, 500.0, 1.5 * pi, {1.0, 0.0});
  CHECK(bed_sphere.v2.norm() == Approx(2.0 / 501.0));
}

TEST_CASE("rebound: a grain not approaching the sphere is untouched unless evaluated literally", "[bed]") {
  const Vec2 v = impact(45.0);
  const Rebound r = rebound(v, 30.0 * deg, law(0.6, 0.2));
  CHECK_FALSE(r.approaching);
  CHECK(r.velocity == v);
  CHECK_FALSE(r.continues);
  const Rebound lit = rebound(v, 30.0 * deg, law(0.6, 0.2), Evaluation::Literal);
  CHECK_FALSE(lit.approaching);
  CHECK((lit.velocity - v).norm() > 0.1);
}

TEST_CASE("rebound: continuation needs v_x > 0, v_y > 0 and a speed above the entrainment limit", "[bed]") {
  const Vec2 v = impact(45.0);
  // e = 1, f = 0: takeoff = 2 alpha - 135 deg, so saltation continues for alpha in (67.5, 112.5) deg.
  CHECK_FALSE(rebound(v, 67.0 * deg, law(1, 0)).continues);
  CHECK(rebound(v, 68.0 * deg, law(1, 0)).continues);
  CHECK(rebound(v, 112.0 * deg, law(1, 0)).continues);
  CHECK_FALSE(rebound(v, 113.0 * deg, law(1, 0)).continues);
  // The speed limit: e = 0.4 at alpha = 90 leaves |v'| = sqrt(0.5 + 0.08) = 0.7616.
  BedLaw slow = law(0.4, 0.0);
  const Rebound r = rebound(v, 90.0 * deg, slow);
  CHECK(r.velocity.norm() == Approx(std::sqrt(0.5 + 0.08)));
  CHECK(r.continues);
  slow.entrainment_limit = 0.77;
  CHECK_FALSE(rebound(v, 90.0 * deg, slow).continues);
  slow.entrainment_limit = 0.76;
  CHECK(rebound(v, 90.0 * deg, slow).continues);
}

TEST_CASE("bed law validation names the key and its range", "[bed]") {
  BedLaw b = law(1, 0);
  CHECK_NOTHROW(validate(b, "bed."));
  b.mass_ratio = 0.0;
  CHECK_THROWS_WITH(validate(b, "bed."), Catch::Contains("bed.mass_ratio") && Catch::Contains("inf allowed"));
  b.mass_ratio = inf;
  b.entrainment_limit = -1.0;
  CHECK_THROWS_WITH(validate(b, "bed."), Catch::Contains("bed.entrainment_limit"));
  b.entrainment_limit = 0.0;
  b.contact.restitution = 1.01;
  CHECK_THROWS_AS(validate(b, "bed."), InputError);
}

TEST_CASE("splash: a given (seed, index) always yields the same stream, indices differ", "[bed][splash]") {
  const Vec2 v = impact(20.0);
  const BedLaw b = law(0.8, 0.1, FrictionLaw::Coulomb, 500.0);
  Engine a = make_stream(7, 3), again = make_stream(7, 3), other = make_stream(7, 4), seed = make_stream(8, 3);
  int differ_index = 0, differ_seed = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = splash(v, b, a).alpha;
    REQUIRE(splash(v, b, again).alpha == x);
    differ_index += splash(v, b, other).alpha != x;
    differ_seed += splash(v, b, seed).alpha != x;
  }
  CHECK(differ_index == 100);
  CHECK(differ_seed == 100);
}

TEST_CASE("splash: alpha is uniform on the admissible range (KS and chi-square, fixed seed)", "[bed][splash]") {
  for (double th : {10.0, 45.0}) {
    const Vec2 v = impact(th);
    const AngleRange range = admissible_range(th * deg);
    const BedLaw b = law(1.0, 0.0, FrictionLaw::Paper, 500.0);
    Engine rng = make_stream(2024, th == 10.0 ? 0 : 1);
    const int n = 20000, bins = 20;
    std::vector<double> u;
    std::vector<int> counts(bins, 0);
    for (int i = 0; i < n; ++i) {
      const Rebound r = splash(v, b, rng);
      REQUIRE(r.alpha >= range.lo);
      REQUIRE(r.alpha <= range.hi);
      REQUIRE(r.approaching);
      REQUIRE((r.velocity - rebound(v, r.alpha, b).velocity).norm() == 0.0);
      const double x = (r.alpha - range.lo) / (range.hi - range.lo);
      u.push_back(x);
      ++counts[std::min(bins - 1, static_cast<int>(x * bins))];
    }
    std::sort(u.begin(), u.end());
    double d = 0.0;
    for (int i = 0; i < n; ++i) d = std::max({d, (i + 1.0) / n - u[i], u[i] - double(i) / n});
    CHECK(d * std::sqrt(double(n)) < 1.63);  // Kolmogorov critical value at the 1 % level
    double chi2 = 0.0;
    for (int c : counts) chi2 += (c - n / double(bins)) * (c - n / double(bins)) / (n / double(bins));
    const boost::math::chi_squared dist(bins - 1);
    CHECK(chi2 < boost::math::quantile(dist, 0.99));
  }
}

TEST_CASE("splash: a grazing impact (range shrunk to one angle) returns that angle", "[bed][splash]") {
  const Vec2 v(1.0, -1e-17);  // Theta_in = 1e-17 rad: alpha_min = alpha_max = 90 deg to round-off
  const AngleRange range = admissible_range(incidence_angle(v));
  REQUIRE(range.hi - range.lo < 1e-12);
  Engine rng = make_stream(1, 0);
  const Rebound r = splash(v, law(1.0, 0.0), rng);
  CHECK(r.alpha == Approx(pi / 2).margin(1e-12));
}

TEST_CASE("stokes restitution: limits, monotonicity and the published fit e/e_dry = exp(-35/St)", "[bed][restitution]") {
  const double e_dry = 0.9;
  CHECK(stokes_restitution(e_dry, 1e9) == Approx(e_dry).epsilon(1e-7));  // St -> inf: the dry value
  CHECK(stokes_restitution(e_dry, 0.0) == 0.0);
  CHECK(stokes_restitution(e_dry, 3.0) < 1e-5);  // viscous impact: no rebound
  // Legendre et al. (2006): e/e_dry = exp(-1) at St = 35, 0.705 at St = 100.
  CHECK(stokes_restitution(e_dry, 35.0) / e_dry == Approx(std::exp(-1.0)).epsilon(1e-14));
  CHECK(stokes_restitution(1.0, 100.0) == Approx(0.7047).epsilon(1e-4));
  double previous = 0.0;
  for (double st = 0.5; st < 1e5; st *= 1.3) {
    const double e = stokes_restitution(e_dry, st);
    CHECK(e > previous);
    CHECK(e < e_dry);
    previous = e;
  }
}

TEST_CASE("stokes restitution: the rebound uses e of the normal impact speed", "[bed][restitution]") {
  BedLaw b = law(0.8, 0.0);
  b.restitution_model = RestitutionModel::Stokes;
  b.stokes_per_speed = 100.0;  // St per unit normal speed
  CHECK(impact_restitution(law(0.8, 0.0), 0.01) == 0.8);  // constant: independent of the speed
  for (double speed : {0.2, 1.0, 5.0}) {
    // Head-on at alpha = 90 deg on an immovable bed: v_out = e(St) |v_in|, St = 100 |v_n|.
    const Rebound r = rebound(Vec2(0.0, -speed), pi / 2, b);
    CHECK(r.velocity.y() == Approx(0.8 * std::exp(-35.0 / (100.0 * speed)) * speed).epsilon(1e-12));
    // Oblique: only the normal component sets St.
    const Vec2 v = speed * impact(30.0);
    const double vn = std::abs(contact_normal(80.0 * deg).dot(v));
    const Rebound o = rebound(v, 80.0 * deg, b);
    const double vn_out = contact_normal(80.0 * deg).dot(o.velocity);
    CHECK(vn_out == Approx(impact_restitution(b, vn) * vn).epsilon(1e-12));
  }
}

TEST_CASE("rebound with n = -contact_normal(alpha) equals the collision at alpha + pi to round-off", "[bed]") {
  // The rebound takes one sincos for the normal; the equivalent formula evaluates collide at alpha + pi.
  for (const FrictionLaw friction : {FrictionLaw::Paper, FrictionLaw::Coulomb}) {
    const BedLaw bed = law(0.75, 0.3, friction, 500.0);
    for (const double theta : {1e-6, 0.5, 2.0, 10.0, 30.0, 60.0, 89.9, 90.0, 120.0, 179.0}) {
      const AngleRange range = admissible_range(theta * deg);
      for (int i = 1; i < 20; ++i) {  // inside the range: at its ends n.v may vanish, approaching is round-off
        const double alpha = range.lo + (range.hi - range.lo) * i / 20.0;
        const Vec2 v = 3.0 * impact(theta);
        const CollisionOutcome old = collide(v, Vec2::Zero(), 1.0, 500.0, alpha + pi, bed.contact);
        const Rebound r = rebound(v, alpha, bed);
        CHECK(r.approaching == old.approaching);
        CHECK((r.velocity - old.v1).norm() <= 1e-14 * v.norm());
      }
    }
  }
}

TEST_CASE("splash: the rebound carries the incidence angle it drew alpha for", "[bed][splash]") {
  Engine engine = make_stream(4, 0);
  for (const double theta : {0.5, 10.0, 45.0, 100.0}) {
    const Vec2 v = 2.0 * impact(theta);
    CHECK(splash(v, law(0.75, 0.1), engine).incidence == incidence_angle(v));
    CHECK(splash(v, 2.0, law(0.75, 0.1), engine).incidence == incidence_angle(v));
    CHECK(std::isnan(rebound(v, 1.5, law(0.75, 0.1)).incidence));
  }
}

TEST_CASE("admissible range from the impact velocity's sine equals the one from sin(incidence)", "[bed]") {
  // splash passes sin Theta_in = -v_y / |v| instead of sin(incidence_angle(v)): the same range to round-off,
  // upstream (mirrored) impacts included; given the same sine, the same bits.
  for (double theta = 0.01; theta < 179.99; theta += 0.37) {
    const Vec2 v = 3.0 * impact(theta);
    const double incidence = incidence_angle(v);
    const AngleRange exact = admissible_range(incidence), fast = admissible_range(incidence, -v.y() / v.norm());
    CHECK(fast.lo == Approx(exact.lo).margin(1e-14));
    CHECK(fast.hi == Approx(exact.hi).margin(1e-14));
    const AngleRange same = admissible_range(incidence, std::sin(incidence));
    CHECK((same.lo == exact.lo && same.hi == exact.hi));
  }
}
