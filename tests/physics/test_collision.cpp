// Binary collisions (eqs 3-12), the eq 15 mean impulses, the mean free time (eq 2) and the regime.
// Property tests draw thousands of random cases from a fixed seed (docs/collisions.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <boost/random/uniform_real_distribution.hpp>

#include "saltation/physics/collision.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/numerics/random.hpp"

using namespace saltation;

namespace {
constexpr double pi = M_PI;
constexpr double deg = pi / 180.0;
constexpr int kCases = 5000;

struct Case {
  Vec2 v1, v2;
  double m1, m2, alpha;
  ContactLaw contact;
};

// Velocities in [-2, 2]^2, masses log-uniform over [0.01, 100], alpha in [0, 2 pi), e in [0, 1], f in [0, 1].
Case random_case(Engine& rng, FrictionLaw law) {
  boost::random::uniform_real_distribution<double> u(-2.0, 2.0), logm(-2.0, 2.0), a(0.0, 2 * pi), unit(0.0, 1.0);
  Case c;
  c.v1 = Vec2(u(rng), u(rng));
  c.v2 = Vec2(u(rng), u(rng));
  c.m1 = std::pow(10.0, logm(rng));
  c.m2 = std::pow(10.0, logm(rng));
  c.alpha = a(rng);
  c.contact = ContactLaw{unit(rng), unit(rng), law};
  return c;
}

double kinetic(const Vec2& v1, const Vec2& v2, double m1, double m2) {
  return 0.5 * m1 * v1.squaredNorm() + 0.5 * m2 * v2.squaredNorm();
}

Vec2 rot90(const Vec2& v) { return Vec2(-v.y(), v.x()); }
}  // namespace

TEST_CASE("collide: momentum is conserved to round-off under both laws", "[collision]") {
  for (FrictionLaw law : {FrictionLaw::Paper, FrictionLaw::Coulomb}) {
    Engine rng = make_stream(11, law == FrictionLaw::Paper ? 0 : 1);
    double worst = 0.0;
    int approached = 0;
    for (int i = 0; i < kCases; ++i) {
      const Case c = random_case(rng, law);
      const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
      approached += o.approaching;
      const Vec2 p0 = c.m1 * c.v1 + c.m2 * c.v2, p1 = c.m1 * o.v1 + c.m2 * o.v2;
      const double scale = c.m1 * c.v1.norm() + c.m2 * c.v2.norm();
      worst = std::max(worst, (p1 - p0).norm() / scale);
      // Eq 3: the impulse on 1 is the change of its momentum.
      REQUIRE((c.m1 * (o.v1 - c.v1) - o.impulse.total).norm() <= 1e-12 * (scale + o.impulse.total.norm()));
    }
    CHECK(worst < 1e-13);
    CHECK(approached > kCases / 3);  // both branches were exercised
    CHECK(approached < 2 * kCases / 3);
  }
}

TEST_CASE("collide: the normal relative velocity obeys eq 5 under both laws", "[collision]") {
  for (FrictionLaw law : {FrictionLaw::Paper, FrictionLaw::Coulomb}) {
    Engine rng = make_stream(12, 0);
    for (int i = 0; i < kCases; ++i) {
      const Case c = random_case(rng, law);
      const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
      if (!o.approaching) continue;
      const Vec2 n = contact_normal(c.alpha);
      const double before = n.dot(c.v1 - c.v2), after = n.dot(o.v1 - o.v2);
      REQUIRE(after == Approx(-c.contact.restitution * before).margin(1e-12 * (c.v1 - c.v2).norm()));
    }
  }
}

TEST_CASE("collide: the Coulomb law never gains kinetic energy", "[collision]") {
  Engine rng = make_stream(13, 0);
  double largest_gain = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < kCases; ++i) {
    Case c = random_case(rng, FrictionLaw::Coulomb);
    if (i % 4 == 0) c.contact.friction *= 20.0;  // deep in the sticking regime too
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    if (!o.approaching) continue;
    const double k0 = kinetic(c.v1, c.v2, c.m1, c.m2);
    largest_gain = std::max(largest_gain, (kinetic(o.v1, o.v2, c.m1, c.m2) - k0) / k0);
  }
  CHECK(largest_gain <= 1e-13);
}

TEST_CASE("collide: Coulomb friction slides opposite the tangential velocity, or sticks", "[collision]") {
  Engine rng = make_stream(14, 0);
  int sticking = 0, sliding = 0;
  for (int i = 0; i < kCases; ++i) {
    Case c = random_case(rng, FrictionLaw::Coulomb);
    c.contact.friction *= 3.0;
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    if (!o.approaching) continue;
    const Vec2 n = contact_normal(c.alpha);
    const Vec2 V0 = c.v1 - c.v2, V = o.v1 - o.v2;
    const Vec2 t0 = V0 - n.dot(V0) * n, t1 = V - n.dot(V) * n;
    const Vec2 Jt = o.impulse.total - o.impulse.normal;
    const double Jn = o.impulse.normal.norm();
    REQUIRE(Jt.norm() <= c.contact.friction * Jn * (1 + 1e-12) + 1e-15);
    REQUIRE(Jt.dot(t0) <= 1e-15);                       // opposes the sliding
    REQUIRE(t1.dot(t0) >= -1e-12 * t0.squaredNorm());   // never reverses it
    if (t1.norm() <= 1e-12 * V0.norm()) {
      ++sticking;
    } else {
      ++sliding;
      REQUIRE(Jt.norm() == Approx(c.contact.friction * Jn).epsilon(1e-12));
    }
  }
  CHECK(sticking > 100);
  CHECK(sliding > 100);
}

TEST_CASE("collide: Coulomb against an immovable partner at rest never gains energy nor reverses sliding",
          "[collision]") {
  // The engine's bed with mass_ratio = inf: only the grain moves.
  Engine rng = make_stream(19, 0);
  int approaching = 0, sticking = 0;
  for (int i = 0; i < kCases; ++i) {
    Case c = random_case(rng, FrictionLaw::Coulomb);
    c.v2 = Vec2::Zero();
    c.m2 = std::numeric_limits<double>::infinity();
    if (i % 4 == 0) c.contact.friction *= 20.0;
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    if (!o.approaching) continue;
    ++approaching;
    REQUIRE(o.v2 == Vec2::Zero());
    REQUIRE(o.v1.squaredNorm() <= c.v1.squaredNorm() * (1 + 1e-13));
    const Vec2 n = contact_normal(c.alpha);
    const Vec2 t0 = c.v1 - n.dot(c.v1) * n, t1 = o.v1 - n.dot(o.v1) * n;
    REQUIRE(t1.dot(t0) >= -1e-12 * t0.squaredNorm());
    REQUIRE(n.dot(o.v1) == Approx(-c.contact.restitution * n.dot(c.v1)).margin(1e-12));
    if (t1.norm() <= 1e-12 * c.v1.norm()) ++sticking;
  }
  CHECK(approaching > kCases / 3);
  CHECK(sticking > 100);
}

TEST_CASE("collide: e = 1, f = 0 equals textbook elastic spheres for both laws and m2 = inf", "[collision]") {
  Engine rng = make_stream(15, 0);
  for (int i = 0; i < kCases; ++i) {
    Case c = random_case(rng, i % 2 ? FrictionLaw::Paper : FrictionLaw::Coulomb);
    c.contact.restitution = 1.0;
    c.contact.friction = 0.0;
    if (i % 5 == 0) c.m2 = std::numeric_limits<double>::infinity();
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    const Vec2 n = contact_normal(c.alpha);
    const double nV = n.dot(c.v1 - c.v2);
    if (nV <= 0.0) continue;
    // v1' = v1 - 2 m2/(m1+m2) ((v1-v2).n) n, v2' = v2 + 2 m1/(m1+m2) ((v1-v2).n) n
    const double w1 = std::isinf(c.m2) ? 1.0 : c.m2 / (c.m1 + c.m2);
    const double w2 = std::isinf(c.m2) ? 0.0 : c.m1 / (c.m1 + c.m2);
    const Vec2 v1 = c.v1 - 2.0 * w1 * nV * n, v2 = c.v2 + 2.0 * w2 * nV * n;
    const double scale = c.v1.norm() + c.v2.norm();
    REQUIRE((o.v1 - v1).norm() <= 1e-13 * scale);
    REQUIRE((o.v2 - v2).norm() <= 1e-13 * scale);
    if (!std::isinf(c.m2))
      REQUIRE(kinetic(o.v1, o.v2, c.m1, c.m2) ==
              Approx(kinetic(c.v1, c.v2, c.m1, c.m2)).epsilon(1e-12));
  }
}

TEST_CASE("collide: a pair that does not approach is left untouched", "[collision]") {
  Engine rng = make_stream(16, 0);
  int checked = 0;
  for (int i = 0; i < kCases; ++i) {
    const Case c = random_case(rng, i % 2 ? FrictionLaw::Paper : FrictionLaw::Coulomb);
    if (contact_normal(c.alpha).dot(c.v1 - c.v2) > 0.0) continue;
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    ++checked;
    REQUIRE_FALSE(o.approaching);
    REQUIRE(o.v1 == c.v1);
    REQUIRE(o.v2 == c.v2);
    REQUIRE(o.impulse.total == Vec2::Zero());
    // The literal evaluation applies the formulas anyway: an impulse pulling the pair together.
    const CollisionOutcome lit = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact, Evaluation::Literal);
    REQUIRE_FALSE(lit.approaching);
    REQUIRE(lit.impulse.normal.dot(contact_normal(c.alpha)) >= 0.0);
  }
  CHECK(checked > kCases / 3);
}

TEST_CASE("collide: the paper law is eqs 11 and 12 with t = -(n rotated +90 deg)", "[collision]") {
  Engine rng = make_stream(17, 0);
  for (int i = 0; i < kCases; ++i) {
    const Case c = random_case(rng, FrictionLaw::Paper);
    const CollisionOutcome o = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact, Evaluation::Literal);
    const Vec2 n(std::cos(c.alpha), std::sin(c.alpha)), t(std::sin(c.alpha), -std::cos(c.alpha));
    const double k = n.dot(c.v1 - c.v2) * (1 + c.contact.restitution), f = c.contact.friction;
    const Vec2 v1 = c.v1 - (n - f * t) * k * c.m2 / (c.m1 + c.m2);  // eq 11
    const Vec2 v2 = c.v2 + (n - f * t) * k * c.m1 / (c.m1 + c.m2);  // eq 12
    const double scale = c.v1.norm() + c.v2.norm();
    REQUIRE((o.v1 - v1).norm() <= 1e-13 * scale);
    REQUIRE((o.v2 - v2).norm() <= 1e-13 * scale);
    // Eq 9: |J| = |J_n| sqrt(1 + f^2).
    REQUIRE(o.impulse.total.norm() == Approx(o.impulse.normal.norm() * std::sqrt(1 + f * f)).epsilon(1e-12));
  }
}

TEST_CASE("collide: the paper tangent orientation follows from the Fig 4 statement", "[collision]") {
  // Fig 4 (e = 0.6, f = 0.2): particle 2 moves downstream for alpha in (0, 80) deg. With
  // tau = (-sin a, cos a), v2_x = 0.8 (n.V0)(cos a - f sin a) changes sign at atan(1/f) = 78.69 deg;
  // the opposite tangent gives cos a + f sin a, i.e. 101.31 deg.
  const Vec2 v1(0.89, 0.45), v2(0.0, -1.0);
  const ContactLaw c{0.6, 0.2, FrictionLaw::Paper};
  double edge = -1.0;
  for (int i = 1; i <= 18000; ++i) {
    const double a = i * 0.01 * deg;
    if (collide(v1, v2, 1.0, 1.0, a, c).v2.x() <= 0.0) {
      edge = a;
      break;
    }
  }
  CHECK(edge / deg == Approx(std::atan(1.0 / 0.2) / deg).margin(0.011));
  CHECK(std::abs(edge / deg - 80.0) < 3.0);
  // The opposite tangent is the same law with f -> -f: its sign change lies far from 80 deg.
  const ContactLaw flipped{0.6, -0.2, FrictionLaw::Paper};
  double other = -1.0;
  for (int i = 1; i <= 14800 && other < 0.0; ++i)
    if (collide(v1, v2, 1.0, 1.0, i * 0.01 * deg, flipped).v2.x() <= 0.0) other = i * 0.01;
  CHECK(other == Approx(180.0 - std::atan(1.0 / 0.2) / deg).margin(0.011));
  CHECK(std::abs(other - 80.0) > 20.0);
}

TEST_CASE("collide: the paper law can gain kinetic energy", "[collision]") {
  // e = 1, n = (1, 0), tau = (0, 1), V0 = (1, -1), m1 = m2 = 1 (mu = 1/2): J_n = -1, J = (-1, -f),
  // Delta KE = J.V0 + |J|^2 / (2 mu) = 2 mu f (1 + f) > 0.
  const double f = 0.2;
  const CollisionOutcome o = collide(Vec2(1, -1), Vec2::Zero(), 1.0, 1.0, 0.0, {1.0, f, FrictionLaw::Paper});
  REQUIRE(o.approaching);
  const double k0 = kinetic(Vec2(1, -1), Vec2::Zero(), 1, 1), k1 = kinetic(o.v1, o.v2, 1, 1);
  CHECK(k1 - k0 == Approx(2 * 0.5 * f * (1 + f)).epsilon(1e-12));
  const CollisionOutcome coulomb = collide(Vec2(1, -1), Vec2::Zero(), 1.0, 1.0, 0.0, {1.0, f, FrictionLaw::Coulomb});
  CHECK(kinetic(coulomb.v1, coulomb.v2, 1, 1) < k0);

  // And it does so in a sizeable share of random approaching collisions.
  Engine rng = make_stream(18, 0);
  int approaching = 0, gaining = 0;
  for (int i = 0; i < kCases; ++i) {
    const Case c = random_case(rng, FrictionLaw::Paper);
    const CollisionOutcome r = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
    if (!r.approaching) continue;
    ++approaching;
    const double e0 = kinetic(c.v1, c.v2, c.m1, c.m2);
    gaining += kinetic(r.v1, r.v2, c.m1, c.m2) > e0 * (1 + 1e-12);
  }
  CHECK(gaining > approaching / 20);
}

// The measurement tabulated in docs/collisions.md (to its printed digits): share of approaching random collisions in which the
// paper law gains kinetic energy, and the largest relative gain; e or f < 0 means drawn from U[0, 1].
// With f = 0 no collision may gain; the Coulomb law never gains on the same cases.
TEST_CASE("paper law energy gain over random collisions matches docs/collisions.md", "[collision][energy]") {
  struct Row {
    double e, f, share, worst;
  };
  const Row rows[] = {{-1, -1, 0.428, 4.21}, {-1, 0.2, 0.273, 0.48}, {-1, 0.6, 0.508, 2.08}, {1, -1, 0.638, 4.71},
                      {1, 0.2, 0.561, 0.49},  {1, 0.6, 0.671, 2.11},  {0.6, 0.2, 0.278, 0.15}, {0.6, 0.6, 0.544, 1.11},
                      {0, 0.2, 0.125, 0.040}, {0, 0.6, 0.343, 0.36},  {1, 0, 0.0, 0.0},       {0.6, 0, 0.0, 0.0}};
  for (const Row& row : rows) {
    Engine rng = make_stream(19, 0);
    int approaching = 0, gaining = 0, coulomb_gaining = 0;
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
      Case c = random_case(rng, FrictionLaw::Paper);
      if (row.e >= 0) c.contact.restitution = row.e;
      if (row.f >= 0) c.contact.friction = row.f;
      const CollisionOutcome r = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
      if (!r.approaching) continue;
      ++approaching;
      const double e0 = kinetic(c.v1, c.v2, c.m1, c.m2), gain = (kinetic(r.v1, r.v2, c.m1, c.m2) - e0) / e0;
      gaining += gain > 1e-12;
      worst = std::max(worst, gain);
      c.contact.law = FrictionLaw::Coulomb;
      const CollisionOutcome k = collide(c.v1, c.v2, c.m1, c.m2, c.alpha, c.contact);
      coulomb_gaining += kinetic(k.v1, k.v2, c.m1, c.m2) > e0 * (1 + 1e-12);
    }
    INFO("e " << row.e << " f " << row.f << ": gaining " << gaining << " of " << approaching);
    CHECK(approaching == 99793);
    CHECK(double(gaining) / approaching == Approx(row.share).margin(0.0005));
    CHECK(std::max(worst, 0.0) == Approx(row.worst).epsilon(0.01).margin(1e-12));
    CHECK(coulomb_gaining == 0);
  }
}

TEST_CASE("the formulas at a non-approaching alpha give the physical impulse at alpha + pi", "[collision][eq15]") {
  // Why eq 15 taken literally over [0, pi] is the uniform mean over all contact directions.
  Engine rng = make_stream(22, 0);
  for (int i = 0; i < kCases; ++i) {
    const Case c = random_case(rng, i % 2 ? FrictionLaw::Paper : FrictionLaw::Coulomb);
    const double a = contact_normal(c.alpha).dot(c.v1 - c.v2) > 0.0 ? c.alpha + pi : c.alpha;
    const Impulse lit = impulse_formula(c.v1, c.v2, c.m1, c.m2, a, c.contact);
    const Impulse phys = collide(c.v1, c.v2, c.m1, c.m2, a + pi, c.contact).impulse;
    const double scale = c.m1 * c.m2 / (c.m1 + c.m2) * (c.v1 - c.v2).norm() * (1 + c.contact.friction);
    REQUIRE((lit.total - phys.total).norm() <= 1e-12 * scale);
    REQUIRE((lit.normal - phys.normal).norm() <= 1e-12 * scale);
  }
}

TEST_CASE("eq 15: the literal quadrature equals its closed form", "[collision][eq15]") {
  Engine rng = make_stream(20, 0);
  for (int i = 0; i < 200; ++i) {
    Case c = random_case(rng, FrictionLaw::Paper);
    const Vec2 q = mean_impulse_literal(c.v1, c.v2, c.m1, c.m2, c.contact);
    const Vec2 cf = mean_impulse_literal_closed_form(c.v1, c.v2, c.m1, c.m2, c.contact);
    const double mu = c.m1 * c.m2 / (c.m1 + c.m2);
    const Vec2 V0 = c.v1 - c.v2;
    const Vec2 hand = -mu * (1 + c.contact.restitution) / 2 * (V0 + c.contact.friction * rot90(V0));
    REQUIRE((cf - hand).norm() <= 1e-13 * hand.norm());
    REQUIRE((q - cf).norm() <= 1e-11 * mu * V0.norm());
    // With f = 0 the Coulomb law has the same mean.
    c.contact = {c.contact.restitution, 0.0, FrictionLaw::Coulomb};
    const Vec2 q0 = mean_impulse_literal(c.v1, c.v2, c.m1, c.m2, c.contact);
    REQUIRE((q0 - mean_impulse_literal_closed_form(c.v1, c.v2, c.m1, c.m2, c.contact)).norm() <= 1e-11 * mu * V0.norm());
  }
  // Fig 11's setting: v1 = (0.89, 0.45), v2 = (0, -0.25) m/s, m = 1 g, e = 1, f = 0: -(m/4)(1+e) V0.
  const Vec2 fig11 = mean_impulse_literal(Vec2(0.89, 0.45), Vec2(0, -0.25), 1e-3, 1e-3, {1.0, 0.0, FrictionLaw::Paper});
  CHECK(fig11.x() == Approx(-0.5e-3 * 0.89).epsilon(1e-12));
  CHECK(fig11.y() == Approx(-0.5e-3 * 0.70).epsilon(1e-12));
}

TEST_CASE("eq 15 flux-weighted: closed form for V0 straight up", "[collision][eq15]") {
  // Approaching window (0, pi) entire: mean = -(2/3) mu (1+e) [V0 + f R90 V0] for the paper law.
  for (double e : {1.0, 0.6, 0.0}) {
    for (double f : {0.0, 0.2, 0.6}) {
      const Vec2 v1(0.3, 1.2), v2(0.3, -0.5);  // V0 = (0, 1.7)
      const double m1 = 2.0, m2 = 3.0, mu = m1 * m2 / (m1 + m2);
      const Vec2 V0 = v1 - v2;
      const Vec2 got = mean_impulse_flux(v1, v2, m1, m2, {e, f, FrictionLaw::Paper});
      const Vec2 want = -(2.0 / 3.0) * mu * (1 + e) * (V0 + f * rot90(V0));
      CHECK((got - want).norm() <= 1e-12 * want.norm());
    }
  }
}

TEST_CASE("eq 15 flux-weighted: equals a brute-force Riemann sum over physical collisions", "[collision][eq15]") {
  Engine rng = make_stream(21, 0);
  const int n = 20000;
  for (int i = 0; i < 60; ++i) {
    const Case c = random_case(rng, i % 2 ? FrictionLaw::Paper : FrictionLaw::Coulomb);
    const Vec2 V0 = c.v1 - c.v2;
    Vec2 num = Vec2::Zero();
    double den = 0.0;
    for (int k = 0; k < n; ++k) {  // midpoint rule on [0, pi]
      const double a = (k + 0.5) * pi / n;
      const double flux = std::max(0.0, contact_normal(a).dot(V0));
      num += flux * collide(c.v1, c.v2, c.m1, c.m2, a, c.contact).impulse.total;
      den += flux;
    }
    const Vec2 got = mean_impulse_flux(c.v1, c.v2, c.m1, c.m2, c.contact);
    const double mu = c.m1 * c.m2 / (c.m1 + c.m2);
    if (den == 0.0) {
      CHECK(got == Vec2::Zero());
    } else {
      CHECK((got - num / den).norm() <= 1e-6 * mu * V0.norm());
    }
  }
  // No approaching configuration in [0, pi]: V0 straight down.
  CHECK(mean_impulse_flux(Vec2(0, -1), Vec2::Zero(), 1, 1, {}) == Vec2::Zero());
}

TEST_CASE("alpha of max |J_n| is where n is parallel to V0 (the paper's 58.5 deg)", "[collision]") {
  const Vec2 v1(0.89, 0.45), v2(0.0, -1.0);
  const double a = alpha_of_max_normal_impulse(v1, v2);
  CHECK(a / deg == Approx(std::atan2(1.45, 0.89) / deg).margin(1e-12));
  CHECK(std::abs(a / deg - 58.5) < 0.05);
  double best = 0.0, best_a = 0.0;
  for (int k = 0; k <= 180000; ++k) {
    const double al = k * 0.001 * deg;
    const double jn = impulse_formula(v1, v2, 1, 1, al, {}).normal.norm();
    if (jn > best) best = jn, best_a = al;
  }
  CHECK(best_a / deg == Approx(a / deg).margin(0.002));
  CHECK(alpha_of_max_normal_impulse(Vec2(0, -1), Vec2::Zero()) / deg == Approx(90.0));  // folded into [0, pi]
  CHECK(std::isnan(alpha_of_max_normal_impulse(Vec2(1, 1), Vec2(1, 1))));  // V0 = 0: every alpha gives J_n = 0
}

TEST_CASE("eq 2: mean free time from concentration, diameter and relative speed", "[collision][regime]") {
  // D = 0.5 mm, C = 1 %, |V| = 0.1 m/s: t_mft = D / (6 C |V|) = 0.08333 s.
  CHECK(mean_free_time(0.01, 0.5e-3, 0.1) == Approx(0.5e-3 / (6 * 0.01 * 0.1)).epsilon(1e-14));
  CHECK(mean_free_time(0.01, 0.5e-3, 0.1) == Approx(1.0 / 12.0).epsilon(1e-14));
  // Eq 2 itself with the number concentration n = C / (pi D^3 / 6).
  const double D = 2e-3, C = 0.05, V = 0.3, n = C / (pi * D * D * D / 6);
  CHECK(mean_free_time(C, D, V) == Approx(1.0 / (n * pi * D * D * V)).epsilon(1e-14));
  CHECK(std::isinf(mean_free_time(0.0, D, V)));
  CHECK(std::isinf(mean_free_time(C, D, 0.0)));
  CHECK_THROWS_AS(mean_free_time(C, 0.0, V), std::domain_error);
  CHECK_THROWS_AS(mean_free_time(-C, D, V), std::domain_error);
}

TEST_CASE("regime: dilute below C = 1e-3, dense when t_r / t_mft > 1", "[collision][regime]") {
  CHECK(classify_regime(0.999e-3, 100.0, 1.0) == CollisionRegime::Dilute);  // dilute whatever the times
  CHECK(classify_regime(1e-3, 0.5, 1.0) == CollisionRegime::Intermediate);
  CHECK(classify_regime(1e-3, 1.0, 1.0) == CollisionRegime::Intermediate);  // strict inequality
  CHECK(classify_regime(1e-3, 1.0 + 1e-12, 1.0) == CollisionRegime::Dense);
  // D = 0.5 mm, C = 0.05, |V| = 0.05 m/s: t_mft = 0.0333 s; t_r = 0.05 s is dense, 0.02 s is not.
  const double tm = mean_free_time(0.05, 0.5e-3, 0.05);
  CHECK(tm == Approx(1.0 / 30.0));
  CHECK(classify_regime(0.05, 0.05, tm) == CollisionRegime::Dense);
  CHECK(classify_regime(0.05, 0.02, tm) == CollisionRegime::Intermediate);
  CHECK(std::string(to_string(CollisionRegime::Dense)) == "dense");
}

TEST_CASE("contact law validation names the key and the range", "[collision]") {
  CHECK_THROWS_WITH(validate(ContactLaw{1.5, 0.0, FrictionLaw::Paper}, "bed."),
                    Catch::Contains("bed.restitution") && Catch::Contains("[0, 1]"));
  CHECK_THROWS_AS(validate(ContactLaw{std::nan(""), 0.0, FrictionLaw::Paper}, ""), InputError);
  CHECK_THROWS_WITH(validate(ContactLaw{0.5, -0.1, FrictionLaw::Paper}, "x."), Catch::Contains("x.friction"));
  CHECK_THROWS_AS(check_mass(0.0, "--m1", false), InputError);
  CHECK_THROWS_AS(check_mass(std::numeric_limits<double>::infinity(), "--m1", false), InputError);
  CHECK_NOTHROW(check_mass(std::numeric_limits<double>::infinity(), "--m2", true));
  CHECK_THROWS_WITH(parse_friction_law("sticky", "--friction"), Catch::Contains("paper, coulomb"));
}

TEST_CASE("approach_weighted_alpha: KS against the density max(n.V0, 0) on [0, pi], by quadrature", "[collision]") {
  const int n = 20000, grid = 20000;
  for (double phi_deg : {90.0, 30.0, 150.0, -45.0, -135.0, 180.0}) {
    const Vec2 V0 = 2.5 * contact_normal(phi_deg * deg);
    // Independent CDF: the trapezoid rule on the clipped flux, not the window formula.
    std::vector<double> cdf(grid + 1, 0.0);
    for (int i = 1; i <= grid; ++i) {
      const double a0 = pi * (i - 1) / grid, a1 = pi * i / grid;
      cdf[i] = cdf[i - 1] + 0.5 * (a1 - a0) *
                                (std::max(contact_normal(a0).dot(V0), 0.0) + std::max(contact_normal(a1).dot(V0), 0.0));
    }
    Engine rng = make_stream(77, static_cast<std::uint64_t>(phi_deg + 360.0));
    boost::random::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<double> x(n);
    for (double& a : x) {
      a = approach_weighted_alpha(V0, u01(rng));
      REQUIRE(a >= 0.0);
      REQUIRE(a <= pi);
      REQUIRE(contact_normal(a).dot(V0) >= -1e-12);
    }
    std::sort(x.begin(), x.end());
    double d = 0.0;
    for (int i = 0; i < n; ++i) {
      const double pos = x[i] / pi * grid;
      const int k = std::min(grid - 1, static_cast<int>(pos));
      const double F = (cdf[k] + (pos - k) * (cdf[k + 1] - cdf[k])) / cdf[grid];
      d = std::max({d, (i + 1.0) / n - F, F - double(i) / n});
    }
    INFO("phi = " << phi_deg << " deg, KS D sqrt(n) = " << d * std::sqrt(double(n)));
    CHECK(d * std::sqrt(double(n)) < 1.63);  // Kolmogorov critical value at the 1 % level
  }
  CHECK(std::isnan(approach_weighted_alpha(Vec2(0, -1), 0.5)));  // never approaches on [0, pi]
  CHECK(std::isnan(approach_weighted_alpha(Vec2(0, 0), 0.5)));
  // Mirror pair (V0 vertical): the density is sin(alpha) / 2, inverse CDF acos(1 - 2u).
  for (double u : {0.0, 0.1, 0.5, 0.9, 1.0})
    CHECK(approach_weighted_alpha(Vec2(0, 3), u) == Approx(std::acos(1.0 - 2.0 * u)).margin(1e-12));
}

TEST_CASE("collide_along the normal of alpha is collide at alpha, bit for bit", "[collision]") {
  for (const FrictionLaw friction : {FrictionLaw::Paper, FrictionLaw::Coulomb}) {
    const ContactLaw contact{0.6, 0.4, friction};
    for (double alpha = -3.0; alpha <= 6.5; alpha += 0.37) {
      const Vec2 v1(1.3, -0.7), v2(-0.2, 0.4);
      const CollisionOutcome a = collide(v1, v2, 1.0, 3.0, alpha, contact, Evaluation::Literal);
      const CollisionOutcome b = collide_along(v1, v2, 1.0, 3.0, contact_normal(alpha), contact, Evaluation::Literal);
      CHECK(a.v1 == b.v1);
      CHECK(a.v2 == b.v2);
      CHECK(a.approaching == b.approaching);
      CHECK(impulse_along(v1, v2, 1.0, 3.0, contact_normal(alpha), contact).total ==
            impulse_formula(v1, v2, 1.0, 3.0, alpha, contact).total);
    }
  }
}
