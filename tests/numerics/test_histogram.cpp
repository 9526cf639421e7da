#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "saltation/numerics/histogram.hpp"
#include "saltation/core/progress.hpp"

using namespace saltation;

TEST_CASE("histogram bins are half-open, out-of-range and NaN go to under/overflow", "[histogram]") {
  Histogram h(0.0, 10.0, 5);
  const std::vector<double> edges = h.edges();
  REQUIRE(edges.size() == 6);
  CHECK(edges.front() == 0.0);
  CHECK(edges.back() == 10.0);
  CHECK(edges[2] == Approx(4.0));
  for (double x : {-0.5, 0.0, 1.999, 2.0, 9.999999, 10.0, 12.0, std::numeric_limits<double>::quiet_NaN()}) h.fill(x);
  CHECK(h.underflow() == 1);
  CHECK(h.overflow() == 3);  // 10 (upper edge excluded), 12, NaN
  CHECK(h.counts() == std::vector<std::uint64_t>{2, 1, 0, 0, 1});
  CHECK(h.total() == 8);
  // The largest double below an upper edge stays in the last bin despite rounding.
  Histogram g(0.0, 0.3, 3);
  g.fill(std::nextafter(0.3, 0.0));
  CHECK(g.counts()[2] == 1);
  CHECK(g.overflow() == 0);
}

TEST_CASE("histogram merge equals filling everything into one", "[histogram]") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(5.0, 3.0);
  Histogram all(0.0, 10.0, 37), a(0.0, 10.0, 37), b(0.0, 10.0, 37);
  for (int k = 0; k < 5000; ++k) {
    const double x = normal(rng);
    all.fill(x);
    (k % 3 ? a : b).fill(x);
  }
  a.merge(b);
  CHECK(a.counts() == all.counts());
  CHECK(a.underflow() == all.underflow());
  CHECK(a.overflow() == all.overflow());
  CHECK_THROWS(a.merge(Histogram(0.0, 10.0, 36)));
  // Counts that crossed a process boundary (MPI) add the same way.
  Histogram c(0.0, 10.0, 37);
  c.add_counts(all.counts(), all.underflow(), all.overflow());
  c.add_counts(all.counts(), all.underflow(), all.overflow());
  all.merge(all);
  CHECK(c.counts() == all.counts());
  CHECK(c.underflow() == all.underflow());
  CHECK(c.overflow() == all.overflow());
  CHECK_THROWS(c.add_counts(std::vector<std::uint64_t>(36), 0, 0));
}

TEST_CASE("invalid histogram ranges are rejected", "[histogram]") {
  CHECK_THROWS(Histogram(1.0, 1.0, 10));
  CHECK_THROWS(Histogram(0.0, 1.0, 0));
  CHECK_THROWS(Histogram(0.0, std::numeric_limits<double>::infinity(), 10));
}

TEST_CASE("streaming moments match two-pass values, and merging chunks equals one pass", "[histogram]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(1e6, 1e6 + 1.0);  // large offset: naive sum of squares fails
  std::vector<double> xs(10000);
  for (auto& x : xs) x = uniform(rng);
  double mean = 0.0;
  for (double x : xs) mean += x;
  mean /= xs.size();
  double ss = 0.0;
  for (double x : xs) ss += (x - mean) * (x - mean);
  const double var = ss / (xs.size() - 1);

  Moments one;
  for (double x : xs) one.add(x);
  CHECK(one.n == xs.size());
  CHECK(one.mean == Approx(mean).epsilon(1e-14));
  CHECK(one.variance() == Approx(var).epsilon(1e-9));
  CHECK(var == Approx(1.0 / 12.0).epsilon(0.05));

  Moments merged, empty;
  for (std::size_t start = 0; start < xs.size(); start += 777) {
    Moments chunk;
    for (std::size_t k = start; k < std::min(xs.size(), start + 777); ++k) chunk.add(xs[k]);
    merged.merge(chunk);
    merged.merge(empty);
  }
  CHECK(merged.n == one.n);
  CHECK(merged.mean == Approx(one.mean).epsilon(1e-14));
  CHECK(merged.variance() == Approx(one.variance()).epsilon(1e-9));
  CHECK(std::isnan(empty.mean_or_nan()));
  CHECK(std::isnan(empty.variance()));
}

TEST_CASE("batch-means standard error: closed form for equal batches, calibrated on iid data", "[histogram]") {
  // Equal batches of constant values: stderr = sample std of the batch means / sqrt(B).
  std::vector<Moments> batches(4);
  const double means[] = {1.0, 2.0, 4.0, 5.0};
  for (int b = 0; b < 4; ++b)
    for (int k = 0; k < 10; ++k) batches[b].add(means[b]);
  const double s = std::sqrt(((1 - 3.0) * (1 - 3.0) + 1 + 1 + 4) / 3.0);  // std of {1,2,4,5}, mean 3
  CHECK(batch_means_stderr(batches) == Approx(s / 2.0).epsilon(1e-12));
  batches.emplace_back();  // an empty batch changes nothing
  CHECK(batch_means_stderr(batches) == Approx(s / 2.0).epsilon(1e-12));
  CHECK(std::isnan(batch_means_stderr({batches[0], Moments{}})));

  // For independent data the estimate is close to sigma / sqrt(N), even with unequal batch sizes.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 2.0);
  std::vector<Moments> iid(64);
  std::uint64_t n = 0;
  for (std::size_t b = 0; b < iid.size(); ++b)
    for (std::size_t k = 0; k < 200 + 10 * b; ++k, ++n) iid[b].add(normal(rng));
  CHECK(batch_means_stderr(iid) == Approx(2.0 / std::sqrt(static_cast<double>(n))).epsilon(0.25));
}

TEST_CASE("progress line: percent, rate and ETA, reporter rate-limits its updates", "[histogram][progress]") {
  CHECK(format_progress(50, 100, 10.0) == "  50.0%  5 hops/s  ETA 10 s");
  CHECK(format_progress(0, 100, 0.0).find("ETA -") != std::string::npos);
  std::ostringstream slow_out, fast_out;
  ProgressReporter slow(slow_out, 100, 3600.0), fast(fast_out, 100, 0.0);
  for (std::uint64_t k = 1; k <= 10; ++k) {
    slow.update(k);
    fast.update(k);
  }
  slow.finish();
  fast.finish();
  CHECK(slow.lines_printed() == 0);
  CHECK(slow_out.str().empty());
  CHECK(fast.lines_printed() == 10);
  CHECK(fast_out.str().find("10.0%") != std::string::npos);
  CHECK(fast_out.str().back() == '\n');
}

TEST_CASE("moments given the reciprocal count equal the moments that divide, to round-off", "[histogram]") {
  // The ensemble's quantities share one 1 / (n + 1) (Moments::add(x, r)); add(x) is add(x, 1 / (n + 1)).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-3.0, 40.0);
  Moments shared, own;
  long double sum = 0.0L;
  for (int k = 0; k < 5000; ++k) {
    const double x = uniform(rng);
    sum += x;
    shared.add(x, 1.0 / static_cast<double>(shared.n + 1));
    own.add(x);
  }
  CHECK(shared.n == own.n);
  CHECK(shared.mean == own.mean);
  CHECK(shared.m2 == own.m2);
  CHECK(shared.mean == Approx(static_cast<double>(sum / 5000.0L)).epsilon(1e-13));
}
