// Run warnings, the run without recorded hops, histograms.Q.max = "auto" (pilot), and trace_grain's grain index.
#include <catch2/catch.hpp>

#include <numeric>
#include <string>
#include <vector>

#include "saltation/config/quantities.hpp"
#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/ensemble/pilot.hpp"
#include "saltation/ensemble/warnings.hpp"

using namespace saltation;

namespace {
Scene default_with(std::vector<std::string> overrides) {
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", overrides);
}

Scene small(std::vector<std::string> extra = {}) {
  extra.insert(extra.end(), {"ensemble.grains=40", "ensemble.hops=10", "ensemble.burn_in=2"});
  return default_with(extra);
}

bool contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const auto& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

// A result with one quantity whose histogram [0, 10) got `inside` values at 5, and `below`/`above` outside.
EnsembleResult one_quantity(std::uint64_t inside, std::uint64_t below, std::uint64_t above) {
  EnsembleResult r;
  QuantityStats s{Quantity::Length, Histogram(0.0, 10.0, 10), Moments{}, 0.0};
  const auto fill = [&](std::uint64_t n, double x) {
    for (std::uint64_t i = 0; i < n; ++i) s.histogram.fill(x), s.moments.add(x);
  };
  fill(inside, 5.0), fill(below, -1.0), fill(above, 30.0);
  r.quantities.push_back(s);
  return r;
}
}  // namespace

TEST_CASE("nice_ceil rounds up to 1, 2, 2.5 or 5 times a power of ten", "[warnings]") {
  CHECK(nice_ceil(152.0) == 200.0);
  CHECK(nice_ceil(0.031) == Approx(0.05));
  CHECK(nice_ceil(2.2) == 2.5);
  CHECK(nice_ceil(7.0) == 10.0);
  CHECK(nice_ceil(100.0) == 100.0);
  CHECK(nice_ceil(0.1) == Approx(0.1));
}

TEST_CASE("the default scene has no warnings, each magnitude warning fires on a scene made for it", "[warnings]") {
  CHECK(scene_warnings(default_with({})).empty());
  struct Case {
    std::vector<std::string> overrides;
    std::string text;
    std::size_t count;
  };
  const std::vector<Case> cases = {
      {{"sediment.diameter=0.5", "flow.depth=10"}, "sediment.diameter = 0.5 m is above 0.3 m", 1},
      // Silt at stage 2.5: its u* is also far above its settling velocity.
      {{"sediment.diameter=5e-6"}, "is below 10 um", 2},
      {{"flow.depth=0.0012"}, "flow.depth = 0.0012 m is below 3 D", 1},
      {{"flow.shear_velocity=1.0"}, "above 10 times the settling velocity", 1},
      {{"flow.transport_stage=0.8"}, "transport stage tau*/tau*c = 0.8 is below 1", 1},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const std::vector<std::string> w = scene_warnings(default_with(c.overrides));
    CHECK(contains(w, c.text));
    CHECK(w.size() == c.count);
  }
  // Just inside each limit: no warning.
  CHECK(scene_warnings(default_with({"flow.depth=0.0015"})).empty());
  CHECK(scene_warnings(default_with({"flow.transport_stage=1.0"})).empty());
}

TEST_CASE("a histogram warning fires above 1 % of the hops outside the range, and suggests the edge", "[warnings]") {
  CHECK(histogram_warnings(one_quantity(99, 0, 1)).empty());  // exactly 1 %
  const std::vector<std::string> over = histogram_warnings(one_quantity(98, 0, 2));
  REQUIRE(over.size() == 1);
  CHECK_THAT(over[0], Catch::Contains("histograms.length = [0, 10) D holds 98 % of the 100 recorded hops (0 below, 2 above)"));
  CHECK_THAT(over[0], Catch::Contains("set histograms.length.max >= 50"));  // mean 5.5 + 6 std 3.5 = 26.5 -> 50
  CHECK_THAT(over[0], !Catch::Contains(".min <="));
  const std::vector<std::string> both = histogram_warnings(one_quantity(90, 5, 5));
  REQUIRE(both.size() == 1);
  CHECK_THAT(both[0], Catch::Contains("histograms.length.min <= "));
  CHECK_THAT(both[0], Catch::Contains(" and histograms.length.max >= "));
  CHECK(histogram_warnings(one_quantity(0, 0, 0)).empty());
}

TEST_CASE("non-finite values of a quantity are warned about, with their count", "[warnings]") {
  EnsembleResult r = one_quantity(50, 0, 0);
  CHECK(histogram_warnings(r).empty());
  r.quantities[0].nonfinite = 3;
  const std::vector<std::string> w = histogram_warnings(r);
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0], Catch::StartsWith("3 of the recorded hops have a non-finite length"));
  CHECK_THAT(w[0], Catch::Contains("`nonfinite`"));
}

TEST_CASE("a run's histogram warnings: none on the default scene, one for a range set too short", "[warnings]") {
  RunOptions two;
  two.threads = 2;
  const Scene plain = small();
  CHECK(run_warnings(run_ensemble(plain, two), plain).empty());
  const Scene narrow = small({"histograms.length.max=5"});
  const std::vector<std::string> w = run_warnings(run_ensemble(narrow, two), narrow);
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0], Catch::StartsWith("histograms.length = [-2, 5) D holds"));
}

TEST_CASE("a run whose grains all leave the water records no hop and says why, with the outcomes", "[warnings]") {
  // The mean flow: with the turbulence seen a few first hops come down before the grain leaves.
  const Scene scene = small({"flow.depth=0.0011", "flow.transport_stage=20", "flow.turbulence=none",
                             "bed.geometry=regular", "bed.entrainment=fixed"});
  const EnsembleResult r = run_ensemble(scene);
  REQUIRE(r.outcomes[static_cast<int>(Outcome::AboveSurface)] == 40);
  CHECK_THROWS_WITH(require_recorded_hops(r), Catch::Contains("the grains left the water") &&
                                                  Catch::Contains("above_surface=40") &&
                                                  Catch::Contains("rebound=0"));
  CHECK_NOTHROW(require_recorded_hops(run_ensemble(small())));
}

TEST_CASE("auto_histogram_max: 1.5 x the 99.9 % quantile above min, rounded up", "[warnings][pilot]") {
  std::vector<double> v(1000);
  std::iota(v.begin(), v.end(), 1.0);             // 1..1000: the 99.9 % quantile (nearest rank) is 999
  CHECK(auto_histogram_max(v, 0.0, 7.0) == 2000.0);  // 1498.5 -> 2000
  CHECK(auto_histogram_max(v, 500.0, 7.0) == 500.0 + 1000.0);  // 1.5 x 499 = 748.5 -> 1000 above min
  CHECK(auto_histogram_max({-1.0, 0.0}, 0.0, 7.0) == 7.0);    // nothing above min: the fallback
}

TEST_CASE("histograms.Q.max = auto: set by the pilot, the same for a seed and any threads, shown as auto",
          "[warnings][pilot]") {
  const Scene scene = small({"histograms.length.max=auto", "histograms.length.min=0"});
  CHECK(scene.histogram_auto_max.count("length") == 1);
  const Scene resolved = resolve_auto_histograms(scene);
  const double max = resolved.histograms.at("length").max;
  CHECK(max != scene.histograms.at("length").max);
  CHECK(resolve_auto_histograms(scene).histograms.at("length").max == max);  // reproducible
  CHECK(resolved_scene_toml(resolved).find("max = \"auto\"") != std::string::npos);
  CHECK(resolved_scene_toml(default_with({})) .find("\"auto\"") == std::string::npos);
  RunOptions one, two;
  one.threads = 1, two.threads = 2;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two);
  const Histogram& h = a.stats(Quantity::Length).histogram;
  CHECK(h.edges().back() == max);
  CHECK(h.edges() == b.stats(Quantity::Length).histogram.edges());
  CHECK(h.counts() == b.stats(Quantity::Length).histogram.counts());
  CHECK(100 * (h.underflow() + h.overflow()) <= h.total());  // the auto range holds the run's hops
  CHECK(nice_ceil(max) == max);  // min = 0: the max itself is a nice number
}

TEST_CASE("trace_grain(grain I) follows grain I of run_ensemble", "[warnings][trajectory]") {
  // The first hop starts from the fixed takeoff velocity: the recorded second hop is the first that depends
  // on the grain's stream (through the first splash).
  const Scene scene = default_with({"ensemble.grains=8", "ensemble.hops=1", "ensemble.burn_in=1"});
  std::vector<double> second;
  for (std::uint64_t g = 0; g < 8; ++g) {
    const Trajectory t = trace_grain(scene, initial_takeoff_velocity(scene), 2, 0, g);
    REQUIRE(t.hops.size() == 2);
    REQUIRE(t.hops[1].flight.status == FlightStatus::Landed);
    second.push_back(t.hops[1].values[static_cast<int>(Quantity::Length)]);
  }
  CHECK(second[7] != second[0]);  // a different stream per grain
  // Grain 7's hop in the ensemble: the run of 8 grains less the run of its first 7 (the same streams 0..6).
  const Moments m8 = run_ensemble(scene).stats(Quantity::Length).moments;
  const Scene seven = default_with({"ensemble.grains=7", "ensemble.hops=1", "ensemble.burn_in=1"});
  const Moments m7 = run_ensemble(seven).stats(Quantity::Length).moments;
  REQUIRE(m8.n == 8);
  REQUIRE(m7.n == 7);
  CHECK(m8.mean * 8 - m7.mean * 7 == Approx(second[7]).epsilon(1e-9));
  CHECK(m8.mean * 8 - m7.mean * 7 != Approx(second[0]).epsilon(1e-9));
}
