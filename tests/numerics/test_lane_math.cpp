#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "saltation/numerics/lane_math.hpp"

using namespace saltation;

namespace {
// The distance in units in the last place between two finite doubles of the same sign.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
}

template <class F, class G>
double max_ulps(F fast, G exact, double lo, double hi, bool log_uniform) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  const double span = log_uniform ? std::log(hi) - std::log(lo) : hi - lo;  // hi / lo may overflow
  for (int i = 0; i < 200000; ++i) {
    const double x = log_uniform ? std::exp(std::log(lo) + span * u(gen)) : lo + span * u(gen);
    worst = std::max(worst, ulps(fast(x), exact(x)));
  }
  return worst;
}
}  // namespace

TEST_CASE("fast_exp is within 2 ulp of std::exp over the range the flight uses", "[numerics][lanes]") {
  const auto fast = [](double x) { return fast_exp(x); };
  const auto exact = [](double x) { return std::exp(x); };
  CHECK(max_ulps(fast, exact, -30.0, 30.0, false) <= 2.0);    // drag: 0.687 and -1.16 times ln Re
  CHECK(max_ulps(fast, exact, -700.0, 700.0, false) <= 2.0);  // the controller's err^0.17, any err
  CHECK(max_ulps(fast, exact, -0.35, 0.35, false) <= 2.0);    // the reduced range (n = 0)
  CHECK(max_ulps(fast, exact, 1e-12, 1e-3, true) <= 2.0);     // tiny arguments, both signs
  CHECK(max_ulps([&](double x) { return fast(-x); }, [&](double x) { return exact(-x); }, 1e-12, 1e-3, true) <= 2.0);
  CHECK(max_ulps(fast, exact, 705.0, 709.0, false) <= 2.0);   // up to the saturation
  CHECK(max_ulps(fast, exact, -708.0, -704.0, false) <= 2.0);
  CHECK(fast_exp(1000.0) == fast_exp(709.0));
  CHECK(fast_exp(0.0) == 1.0);
  CHECK(fast_exp(-1e300) == Approx(std::exp(-708.0)));  // saturates, finite
  CHECK(fast_exp(-std::numeric_limits<double>::infinity()) == fast_exp(-708.0));
  CHECK(fast_exp(std::numeric_limits<double>::infinity()) == fast_exp(709.0));  // the controller's err = 0
  CHECK(std::isnan(fast_exp(std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("fast_log is within 1 ulp of std::log, with its special values", "[numerics][lanes]") {
  const auto fast = [](double x) { return fast_log(x); };
  const auto exact = [](double x) { return std::log(x); };
  CHECK(max_ulps(fast, exact, 1e-300, 1e300, true) <= 1.0);
  CHECK(max_ulps(fast, exact, 0.5, 2.0, false) <= 1.0);       // near 1, where log is small
  CHECK(max_ulps(fast, exact, 1e-320, 1e-308, true) <= 1.0);  // subnormals
  CHECK(max_ulps(fast, exact, 4.9e-324, 1e-320, true) <= 1.0);
  CHECK(max_ulps(fast, exact, 1e300, 1.7976931348623157e308, true) <= 1.0);
  CHECK(max_ulps(fast, exact, 1.0 - 1.0 / 64, 1.0 + 1.0 / 32, false) <= 1.0);  // near 1, both sides
  CHECK(max_ulps(fast, exact, 1.0 - 1e-6, 1.0 + 1e-6, false) <= 1.0);
  for (const double edge : {1.0 - 1.0 / 256, 1.0 + 1.0 / 128, 0.6875, 1.375, 2.0}) {  // edges of the reduction
    double x = edge;
    for (int i = 0; i < 50; ++i) x = std::nextafter(x, 0.0);
    for (int i = 0; i < 100; ++i, x = std::nextafter(x, INFINITY)) CHECK(ulps(fast(x), exact(x)) <= 1.0);
  }
  CHECK(fast_log(std::numeric_limits<double>::denorm_min()) == Approx(std::log(4.9406564584124654e-324)));
  CHECK(fast_log(1.0) == 0.0);
  CHECK(fast_log(0.0) == -std::numeric_limits<double>::infinity());
  CHECK(std::isnan(fast_log(-1.0)));
  CHECK(std::isnan(fast_log(std::numeric_limits<double>::quiet_NaN())));
  CHECK(fast_log(std::numeric_limits<double>::infinity()) == std::numeric_limits<double>::infinity());
}

TEST_CASE("every lane of every width gives the scalar function's bits", "[numerics][lanes]") {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int rep = 0; rep < 1000; ++rep) {
    Lane<8> x8;
    Lane<4> x4;
    Lane<2> x2;
    for (int i = 0; i < 8; ++i) x8[i] = u(gen);
    for (int i = 0; i < 4; ++i) x4[i] = x8[i];
    for (int i = 0; i < 2; ++i) x2[i] = x8[i];
    const Lane<8> e8 = fast_exp(x8), l8 = fast_log(abs(x8));
    const Lane<4> e4 = fast_exp(x4);
    const Lane<2> l2 = fast_log(abs(x2));
    for (int i = 0; i < 8; ++i) {
      const double e = fast_exp(x8[i]), l = fast_log(std::abs(x8[i]));
      REQUIRE(std::memcmp(&e8.v[i], &e, sizeof e) == 0);
      REQUIRE(std::memcmp(&l8.v[i], &l, sizeof l) == 0);
      if (i < 4) REQUIRE(std::memcmp(&e4.v[i], &e, sizeof e) == 0);
      if (i < 2) REQUIRE(std::memcmp(&l2.v[i], &l, sizeof l) == 0);
    }
  }
}

TEST_CASE("every lane gives the scalar function's bits at the special values and over the whole range", "[numerics][lanes]") {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {0.0, -0.0, 4.9406564584124654e-324, 1e-310, 2.2250738585072014e-308, 1.0, -1.0, 0.6875,
                             1.375, 1.0 - 1.0 / 256, 1.0 + 1.0 / 128, 709.5, -708.5, 1e300, inf, -inf,
                             std::numeric_limits<double>::quiet_NaN(), 1.7976931348623157e308};
  std::mt19937_64 gen(5);
  std::uniform_int_distribution<int> pick(0, sizeof specials / sizeof specials[0] - 1);
  std::uniform_real_distribution<double> u(-700.0, 700.0);
  for (int rep = 0; rep < 2000; ++rep) {
    Lane<8> x8;
    for (int i = 0; i < 8; ++i) x8[i] = rep % 2 ? specials[pick(gen)] : std::exp(u(gen));  // log-uniform, wide
    const Lane<8> e8 = fast_exp(x8), l8 = fast_log(x8);
    for (int i = 0; i < 8; ++i) {
      const double e = fast_exp(x8[i]), l = fast_log(x8[i]);
      REQUIRE(std::memcmp(&e8.v[i], &e, sizeof e) == 0);
      REQUIRE(std::memcmp(&l8.v[i], &l, sizeof l) == 0);
    }
  }
}

TEST_CASE("fast_log_pair and fast_exp_pair: one division, fast_log's and fast_exp's bounds, the same bits at every width",
          "[numerics][lanes]") {
  std::mt19937_64 gen(9);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  double worst_log = 0.0, worst_exp = 0.0;
  for (int rep = 0; rep < 20000; ++rep) {
    Lane<8> a8, b8, la8, lb8, ea8, eb8;
    for (int i = 0; i < 8; ++i) a8[i] = u(gen), b8[i] = u(gen);
    fast_exp_pair(a8, b8, ea8, eb8);
    fast_log_pair(ea8, eb8, la8, lb8);  // log-uniform arguments over e^-30 .. e^30
    Lane<2> a2, b2, la2, lb2, ea2, eb2;
    for (int i = 0; i < 2; ++i) a2[i] = a8[i], b2[i] = b8[i];
    fast_exp_pair(a2, b2, ea2, eb2);
    fast_log_pair(ea2, eb2, la2, lb2);
    for (int i = 0; i < 8; ++i) {
      double la, lb, ea, eb;
      fast_exp_pair(a8[i], b8[i], ea, eb);
      fast_log_pair(ea8[i], eb8[i], la, lb);
      REQUIRE(std::memcmp(&ea8.v[i], &ea, sizeof ea) == 0);
      REQUIRE(std::memcmp(&lb8.v[i], &lb, sizeof lb) == 0);
      if (i < 2) REQUIRE(std::memcmp(&la2.v[i], &la, sizeof la) == 0);
      if (i < 2) REQUIRE(std::memcmp(&eb2.v[i], &eb, sizeof eb) == 0);
      worst_exp = std::max({worst_exp, ulps(ea, std::exp(a8[i])), ulps(eb, std::exp(b8[i]))});
      worst_log = std::max({worst_log, ulps(la, std::log(ea8[i])), ulps(lb, std::log(eb8[i]))});
    }
  }
  CHECK(worst_exp <= 2.0);
  CHECK(worst_log <= 1.0);
}

TEST_CASE("fast_log_reciprocal: ln x within fast_log's bound and 1 / x to 2 ulp from one division, every width",
          "[numerics][lanes]") {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(std::log(1e-12), std::log(1e12));
  double worst_log = 0.0, worst_inv = 0.0;
  for (int rep = 0; rep < 20000; ++rep) {
    Lane<8> x8, l8, i8;
    for (int i = 0; i < 8; ++i) x8[i] = std::exp(u(gen));
    fast_log_reciprocal(x8, l8, i8);
    Lane<4> x4, l4, i4;
    for (int i = 0; i < 4; ++i) x4[i] = x8[i];
    fast_log_reciprocal(x4, l4, i4);
    for (int i = 0; i < 8; ++i) {
      double l, r;
      fast_log_reciprocal(x8[i], l, r);
      REQUIRE(std::memcmp(&l8.v[i], &l, sizeof l) == 0);
      REQUIRE(std::memcmp(&i8.v[i], &r, sizeof r) == 0);
      if (i < 4) REQUIRE(std::memcmp(&l4.v[i], &l, sizeof l) == 0);
      worst_log = std::max(worst_log, ulps(l, std::log(x8[i])));
      worst_inv = std::max(worst_inv, ulps(r, 1.0 / x8[i]));
    }
  }
  CHECK(worst_log <= 1.0);
  CHECK(worst_inv <= 2.0);
}

TEST_CASE("fast_log_normal: fast_log's bits for positive normal numbers, finite at 0", "[numerics][lanes]") {
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> u(std::log(2.3e-308), std::log(1.7e308));
  for (int rep = 0; rep < 20000; ++rep) {
    Lane<8> x8;
    for (int i = 0; i < 8; ++i) x8[i] = std::exp(u(gen));
    const Lane<8> l8 = fast_log_normal(x8), f8 = fast_log(x8);
    for (int i = 0; i < 8; ++i) REQUIRE(std::memcmp(&l8.v[i], &f8.v[i], sizeof(double)) == 0);
  }
  for (const double x : {1.0, 2.0, 0.70710678118654752440, 2.2250738585072014e-308, 1.7976931348623157e308})
    CHECK(fast_log_normal(x) == fast_log(x));
  CHECK(fast_log_normal(0.0) == Approx(-1022.0 * std::log(2.0) - std::log(2.0)).epsilon(1e-3));  // the drag at u_r = 0
}

TEST_CASE("fast_exp_pair saturates like fast_exp", "[numerics][lanes]") {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double e1, e2;
  fast_exp_pair(1000.0, -inf, e1, e2);
  CHECK(e1 == Approx(fast_exp(709.0)));
  CHECK(e2 == Approx(fast_exp(-708.0)));
}
