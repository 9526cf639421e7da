// The random bed (physics/bed_row.hpp): its spheres, pockets, bed level and the admissible window of a struck
// sphere, against the regular row's closed forms (bed.hpp) as the limit of no randomness.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "saltation/core/constants.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/physics/bed_row.hpp"

using namespace saltation;

namespace {
BedGeometry random_bed(double sd, double jitter) { return {BedGeometryKind::Random, sd, jitter}; }
}  // namespace

TEST_CASE("bed row: on the regular row the struck sphere's window is the closed-form admissible range", "[bed]") {
  const BedSphere struck{0.0, -0.5};
  std::vector<BedSphere> others;
  for (int k = 1; k <= 3; ++k) {
    others.push_back({-static_cast<double>(k), -0.5});
    others.push_back({static_cast<double>(k), -0.5});
  }
  for (double t = 2.0; t < 178.0; t += 4.0) {
    const AngleRange closed = admissible_range(t * deg);
    const AlphaWindow w = admissible_window(struck, others.data(), static_cast<int>(others.size()), t * deg);
    INFO("Theta_in = " << t << " deg");
    REQUIRE(w.count == 1);
    CHECK(w.parts[0].lo == Approx(closed.lo).margin(1e-9));
    CHECK(w.parts[0].hi == Approx(closed.hi).margin(1e-9));
    CHECK(w.measure == Approx(closed.hi - closed.lo).margin(1e-9));
  }
}

TEST_CASE("bed row: a lone sphere offers its whole front half, a buried one nothing", "[bed]") {
  const BedSphere struck{0.0, 0.0};
  const AlphaWindow lone = admissible_window(struck, nullptr, 0, 30.0 * deg);
  REQUIRE(lone.count == 1);
  CHECK(lone.measure == Approx(pi));
  CHECK(lone.parts[0].lo == Approx(pi / 2 - 30.0 * deg));
  // A sphere just below another (centres 0.2 D apart) is hidden from a vertical approach.
  const BedSphere cover{0.0, 0.2};
  CHECK(admissible_window(struck, &cover, 1, 90.0 * deg).count == 0);
}

TEST_CASE("bed row: alpha drawn uniformly stays in the window and fills it", "[bed]") {
  const BedSphere struck{0.0, -0.5};
  const std::vector<BedSphere> others{{-1.05, -0.3}, {0.95, -0.7}, {-2.0, -0.5}, {2.1, -0.4}};
  const AlphaWindow w = admissible_window(struck, others.data(), 4, 20.0 * deg);
  REQUIRE(w.count >= 1);
  Engine engine = make_stream(3, 0);
  double lo = 10.0, hi = -10.0;
  for (int i = 0; i < 20000; ++i) {
    const double a = sample_uniform_alpha(w, engine);
    bool inside = false;
    for (int p = 0; p < w.count; ++p) inside = inside || (a >= w.parts[p].lo && a <= w.parts[p].hi);
    REQUIRE(inside);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  CHECK(lo - w.parts[0].lo < 1e-3 * w.measure);
  CHECK(w.parts[w.count - 1].hi - hi < 1e-3 * w.measure);
}

TEST_CASE("bed row: random spheres are reproducible, bounded and of the asked spread", "[bed]") {
  const BedGeometry g = random_bed(0.2, 0.1);
  CHECK(random_bed_sphere(g, 42, 7).y == random_bed_sphere(g, 42, 7).y);
  CHECK(random_bed_sphere(g, 42, 7).y != random_bed_sphere(g, 43, 7).y);
  double sum = 0.0, sum2 = 0.0, largest = 0.0;
  int within_one = 0;
  const int n = 40000;
  for (int k = -n / 2; k < n / 2; ++k) {
    const BedSphere s = random_bed_sphere(g, 42, k);
    REQUIRE(std::abs(s.x - k) <= 0.1);
    REQUIRE(std::abs(s.y + 0.5) <= kElevationTruncation * 0.2 + 1e-12);
    sum += s.y + 0.5;
    sum2 += (s.y + 0.5) * (s.y + 0.5);
    largest = std::max(largest, std::abs(s.y + 0.5) / 0.2);
    within_one += std::abs(s.y + 0.5) < 0.2;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean) < 4.0 * 0.2 / std::sqrt(n));
  // The normal truncated at 3 sigma has deviation 0.9866 sigma and erf(1/sqrt 2) / erf(3/sqrt 2) of its mass
  // within 1 sigma; about 40 of the spheres lie beyond 2.9 sigma.
  CHECK(sd == Approx(0.2 * 0.98658).epsilon(0.02));
  const double p1 = std::erf(1.0 / std::sqrt(2.0)) / std::erf(3.0 / std::sqrt(2.0));
  CHECK(std::abs(static_cast<double>(within_one) / n - p1) < 4.0 * std::sqrt(p1 * (1.0 - p1) / n));
  CHECK(largest > 2.9);
  CHECK(bed_contact_top(g) == Approx(0.5 + 3.0 * 0.2));
}

TEST_CASE("bed row: a pocket touches both its spheres, above them", "[bed]") {
  const BedSphere regular = pocket_centre({0.0, -0.5}, {1.0, -0.5});
  CHECK(regular.x == Approx(0.5));
  CHECK(regular.y == Approx(std::sqrt(3.0) / 2.0 - 0.5));
  const BedSphere a{0.0, -0.7}, b{1.08, -0.35};
  const BedSphere p = pocket_centre(a, b);
  CHECK(std::hypot(p.x - a.x, p.y - a.y) == Approx(1.0).epsilon(1e-12));
  CHECK(std::hypot(p.x - b.x, p.y - b.y) == Approx(1.0).epsilon(1e-12));
  CHECK(p.y > std::max(a.y, b.y));
}

TEST_CASE("bed row: the random bed's level tends to the regular row's without randomness", "[bed]") {
  CHECK(mean_bed_level(BedGeometry{}) == Approx(pi / 8 - 0.5));
  CHECK(mean_bed_level(random_bed(0.0, 0.0)) == Approx(pi / 8 - 0.5).margin(1e-4));
  // Spacing alone opens gaps, bridged at the centres' height: the level falls below the regular row's.
  CHECK(mean_bed_level(random_bed(0.0, 0.1)) < mean_bed_level(BedGeometry{}) - 1e-3);
}

TEST_CASE("bed row: the sphere cache returns the bed's spheres whatever the order of asking", "[bed]") {
  const BedGeometry g = random_bed(0.2, 0.1);
  const BedSphereCache cache(g, 42);
  for (const std::int64_t k : {3, 19, 3, -13, 4, 20, -1, 15, -1, 3, -29}) {  // 3, 19, -13 and -29 share a slot
    const BedSphere s = cache(k), t = random_bed_sphere(g, 42, k);
    CHECK(s.x == t.x);
    CHECK(s.y == t.y);
  }
}
