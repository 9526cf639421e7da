#include <catch2/catch.hpp>
#include <cmath>
#include "saltation/bed.hpp"
#include "saltation/collision.hpp"

using namespace saltation;

TEST_CASE("eq 13 corrected equals the ray construction; printed eq 13 does not", "[bed]") {
  const double deg = M_PI / 180.0;
  for (double th = 2.0; th < 30.0; th += 3.0) {
    const AngleRange g = admissible_range_geometric(th * deg);
    const AngleRange c = admissible_range(th * deg);
    CHECK(g.lo == Approx(c.lo).margin(1e-9));
    CHECK(g.hi == Approx(c.hi).margin(1e-9));
    CHECK(alpha_max_eq13_corrected(th * deg) == Approx(c.hi).margin(1e-12));
    CHECK(std::abs(alpha_max_eq13_printed(th * deg) - c.hi) > 10.0 * deg);
  }
}
