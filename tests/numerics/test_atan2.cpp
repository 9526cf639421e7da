#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "saltation/numerics/atan2.hpp"

using namespace saltation;

namespace {
// The distance in units in the last place of b between two finite doubles.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
}
}  // namespace

TEST_CASE("fast_atan2 is within 2 ulp of std::atan2 at every angle and magnitude", "[numerics]") {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> angle(-3.141592653589793, 3.141592653589793), decade(-300.0, 300.0);
  double worst = 0.0;
  int exact = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double a = angle(gen), r = std::pow(10.0, decade(gen));
    const double x = r * std::cos(a), y = r * std::sin(a);
    const double u = ulps(fast_atan2(y, x), std::atan2(y, x));
    worst = std::max(worst, u);
    exact += u == 0.0;
  }
  CHECK(worst <= 2.0);
  CHECK(exact > n / 2);  // most results are glibc's bits
}

TEST_CASE("fast_atan2 at the octant boundaries, on the axes and at special values", "[numerics]") {
  // Both sides of tan(pi/8) and tan(3 pi/8), where the reduction changes, and the hop's angles (0 - 90 deg).
  for (double t : {0.41421356237309503, 0.41421356237309509, 2.4142135623730949, 2.4142135623730954, 1.0, 1e-8,
                   1e8, 0.1, 0.5, 3.0})
    for (double sx : {1.0, -1.0})
      for (double sy : {1.0, -1.0}) CHECK(ulps(fast_atan2(sy * t, sx), std::atan2(sy * t, sx)) <= 2.0);
  const double inf = std::numeric_limits<double>::infinity(), tiny = std::numeric_limits<double>::denorm_min();
  for (double y : {0.0, -0.0, 1.0, -1.0, inf, -inf, tiny, 1e308})
    for (double x : {0.0, -0.0, 1.0, -1.0, inf, -inf, tiny, -1e308}) {
      const double f = fast_atan2(y, x), g = std::atan2(y, x);
      CHECK(ulps(f, g) <= 2.0);
      CHECK(std::signbit(f) == std::signbit(g));
    }
  CHECK(std::isnan(fast_atan2(std::nan(""), 1.0)));
  CHECK(std::isnan(fast_atan2(1.0, std::nan(""))));
  CHECK(fast_atan2(0.0, 1.0) == 0.0);
  CHECK(fast_atan2(1.0, 1.0) == std::atan2(1.0, 1.0));
}
