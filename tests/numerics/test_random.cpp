// The normal quantile (numerics/random.hpp) against Boost's erf_inv, over the centre and both tails.
#include <catch2/catch.hpp>

#include <cmath>
#include <boost/math/special_functions/erf.hpp>

#include "saltation/numerics/random.hpp"

using namespace saltation;

namespace {
// Phi^-1(1/2 + q) = sqrt(2) erf_inv(2 q), 2 q exact; Boost evaluates it in long double.
double reference_quantile(double q) { return std::sqrt(2.0) * boost::math::erf_inv(2.0 * q); }
}  // namespace

TEST_CASE("normal quantile: AS 241 agrees with erf_inv to 1e-14 on a grid and in both tails", "[random]") {
  constexpr int n = 4096;
  double worst = 0.0;
  for (int i = 1; i < n; ++i) {
    const double q = -0.5 + static_cast<double>(i) / n, z = centred_normal_quantile(q);
    if (q == 0.0) {
      CHECK(z == 0.0);
      continue;
    }
    worst = std::max(worst, std::abs(z / reference_quantile(q) - 1.0));
  }
  for (int e = 2; e <= 54; ++e)  // 1/2 - |q| down to 2^-54: r = sqrt(-ln(1/2 - |q|)) past 5, the far branch
    for (const double q : {0.5 - std::ldexp(1.0, -e), -0.5 + std::ldexp(1.0, -e)})
      worst = std::max(worst, std::abs(centred_normal_quantile(q) / reference_quantile(q) - 1.0));
  CHECK(worst < 1e-14);
  CHECK(centred_normal_quantile(0.25) == -centred_normal_quantile(-0.25));
  CHECK(centred_normal_quantile(0.3413447460685429) == Approx(1.0).epsilon(1e-14));  // Phi(1) - 1/2
}
