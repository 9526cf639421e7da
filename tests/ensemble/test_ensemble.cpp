#include <catch2/catch.hpp>

#include <stdlib.h>

#include <atomic>
#include <csignal>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "saltation/config/quantities.hpp"
#include "saltation/core/constants.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/ensemble/parallel.hpp"
#include "saltation/config/scene.hpp"

using namespace saltation;

namespace {
const double kDeg = 180.0 / M_PI;

// The default scene on the paper's regular bed with turbulent entrainment, at a small size.
Scene small_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"bed.geometry=regular", "bed.entrainment=turbulent", "ensemble.grains=24",
                                        "ensemble.hops=20", "ensemble.burn_in=3"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml", overrides);
}

std::uint64_t sum(const std::array<std::uint64_t, kOutcomeCount>& a) {
  std::uint64_t s = 0;
  for (auto v : a) s += v;
  return s;
}

std::uint64_t count(const EnsembleResult& r, Outcome o) { return r.outcomes[static_cast<int>(o)]; }
}  // namespace

TEST_CASE("same seed gives bit-identical counts and moments for 1, 2 and 3 threads", "[ensemble]") {
  const Scene scene = small_scene();
  RunOptions one, two, three;
  one.threads = 1;
  two.threads = 2;
  three.threads = 3;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two), c = run_ensemble(scene, three);
  for (const EnsembleResult* other : {&b, &c}) {
    CHECK(a.outcomes == other->outcomes);
    CHECK(a.hops_flown == other->hops_flown);
    CHECK(a.rhs_evaluations == other->rhs_evaluations);
    for (int q = 0; q < kQuantityCount; ++q) {
      const QuantityStats &x = a.quantities[q], &y = other->quantities[q];
      CHECK(x.histogram.counts() == y.histogram.counts());
      CHECK(x.histogram.underflow() == y.histogram.underflow());
      CHECK(x.histogram.overflow() == y.histogram.overflow());
      CHECK(x.moments.n == y.moments.n);
      // Bitwise, not approximately.
      CHECK(std::memcmp(&x.moments.mean, &y.moments.mean, sizeof(double)) == 0);
      CHECK(std::memcmp(&x.moments.m2, &y.moments.m2, sizeof(double)) == 0);
      CHECK(std::memcmp(&x.stderr_of_mean, &y.stderr_of_mean, sizeof(double)) == 0);
    }
  }
  // A different seed gives a different ensemble.
  Scene other_seed = scene;
  other_seed.ensemble.seed += 1;
  CHECK(run_ensemble(other_seed, one).stats(Quantity::Length).moments.mean != a.stats(Quantity::Length).moments.mean);
}

TEST_CASE("the parallel ensemble equals a serial loop over the grains' own streams", "[ensemble]") {
  // Against follow_grain, on width 1: the run flies at its auto width, which gives the same bits.
  const Scene scene = small_scene();
  RunOptions two;
  two.threads = 2;
  const EnsembleResult r = run_ensemble(scene, two);
  // Independent reference: each grain followed in turn on make_stream(seed, g), recorded hops summed.
  const SaltationModel model(scene);
  std::array<std::uint64_t, kOutcomeCount> outcomes{};
  std::array<double, kQuantityCount> sums{};
  std::uint64_t recorded = 0;
  for (std::uint64_t g = 0; g < scene.ensemble.grains; ++g) {
    Engine engine = make_stream(scene.ensemble.seed, g);
    follow_grain(model, initial_takeoff_velocity(scene), scene.ensemble.burn_in + scene.ensemble.hops, engine,
                 [&](const Hop& hop) {
                   ++outcomes[static_cast<int>(hop.outcome)];
                   if (hop.index < scene.ensemble.burn_in || hop.flight.status != FlightStatus::Landed) return;
                   ++recorded;
                   for (int q = 0; q < kQuantityCount; ++q) sums[q] += hop.values[q];
                 });
  }
  CHECK(r.outcomes == outcomes);
  for (int q = 0; q < kQuantityCount; ++q) {
    CHECK(r.quantities[q].moments.n == recorded);
    CHECK(r.quantities[q].moments.mean == Approx(sums[q] / static_cast<double>(recorded)).epsilon(1e-12));
  }
}

TEST_CASE("ensemble bookkeeping: outcomes cover every flown hop, histograms every recorded hop", "[ensemble]") {
  const Scene scene = small_scene();
  const EnsembleResult r = run_ensemble(scene);
  const std::uint64_t planned = scene.ensemble.grains * (scene.ensemble.burn_in + scene.ensemble.hops);
  CHECK(sum(r.outcomes) == r.hops_flown);
  CHECK(r.hops_flown <= planned);
  CHECK(r.batches == 24);
  const std::uint64_t landed_recorded = r.stats(Quantity::Length).moments.n;
  CHECK(landed_recorded > 0);
  CHECK(landed_recorded <= scene.ensemble.grains * scene.ensemble.hops);
  CHECK(landed_recorded <= count(r, Outcome::Rebound) + count(r, Outcome::Deposition));
  for (const auto& s : r.quantities) {
    CHECK(s.moments.n == landed_recorded);
    CHECK(s.histogram.total() == landed_recorded);
    CHECK(std::isfinite(s.stderr_of_mean));
    CHECK(s.stderr_of_mean > 0.0);
    CHECK(s.stderr_of_mean < s.moments.std());
  }
  // Physical ranges: every recorded hop goes downstream and up (no length or height below 0), takes off
  // and lands inside (0, 90) deg, and its collision angle lies in the bed's (60, 120) deg window.
  for (Quantity q : {Quantity::Length, Quantity::Height, Quantity::Duration, Quantity::Velocity})
    CHECK(r.stats(q).histogram.underflow() == 0);
  for (Quantity q : {Quantity::TakeoffAngle, Quantity::IncidenceAngle}) {
    CHECK(r.stats(q).histogram.underflow() == 0);
    const auto& h = r.stats(q).histogram;
    const auto e = h.edges();
    for (std::size_t k = 0; k < h.counts().size(); ++k)
      if (h.counts()[k] > 0) CHECK(e[k + 1] <= 90.0 + 1e-9);
  }
  const auto& alpha = r.stats(Quantity::CollisionAngle).histogram;
  const auto edges = alpha.edges();
  for (std::size_t k = 0; k < alpha.counts().size(); ++k)
    if (alpha.counts()[k] > 0) CHECK((edges[k] >= 60.0 - 1e-9 && edges[k + 1] <= 120.0 + 1e-9));
}

TEST_CASE("deposition re-entrains the grain or stops it, per bed.on_failure", "[ensemble]") {
  // An entrainment limit above any rebound speed turns every landing into a deposition; the fixed law restarts it.
  const std::vector<std::string> always_deposit = {"bed.entrainment_limit=100", "bed.entrainment=\"fixed\""};
  auto stop_overrides = always_deposit;
  stop_overrides.push_back("bed.on_failure=\"stop\"");
  auto again_overrides = always_deposit;
  again_overrides.push_back("bed.on_failure=\"reentrain\"");
  const Scene stop_scene = small_scene(stop_overrides), again_scene = small_scene(again_overrides);
  const std::uint64_t grains = stop_scene.ensemble.grains;
  const std::uint64_t per_grain = stop_scene.ensemble.burn_in + stop_scene.ensemble.hops;

  const EnsembleResult stop = run_ensemble(stop_scene);
  CHECK(stop.hops_flown == grains);  // one hop each
  CHECK(count(stop, Outcome::Deposition) == grains);
  CHECK(stop.reentrainments == 0);
  CHECK(stop.stats(Quantity::Length).moments.n == 0);  // all inside the burn-in
  CHECK(std::isnan(stop.stats(Quantity::Length).moments.mean_or_nan()));

  const EnsembleResult again = run_ensemble(again_scene);
  CHECK(again.hops_flown == grains * per_grain);
  CHECK(count(again, Outcome::Deposition) == grains * per_grain);
  CHECK(again.reentrainments == grains * (per_grain - 1));
  CHECK(again.stats(Quantity::Length).moments.n == grains * again_scene.ensemble.hops);
  // Every hop starts from the same takeoff velocity, so its takeoff angle is that one exactly.
  const auto& v0 = again_scene.ensemble.takeoff_velocity;
  CHECK(again.stats(Quantity::TakeoffAngle).moments.mean == Approx(std::atan2(v0[1], v0[0]) * kDeg));
  CHECK(again.stats(Quantity::TakeoffAngle).moments.std() < 1e-9);
}

TEST_CASE("a flight that does not land ends its grain, counted, and the run goes on", "[ensemble]") {
  // Water 2 D deep: a takeoff at 20 u* upward leaves the water on the first hop.
  const EnsembleResult shallow = run_ensemble(small_scene({"flow.depth=1e-3", "ensemble.takeoff_velocity_ustar=[2.0, 20.0]"}));
  CHECK(count(shallow, Outcome::AboveSurface) == 24);
  CHECK(shallow.hops_flown == 24);
  CHECK(shallow.stats(Quantity::Length).moments.n == 0);
  // A takeoff velocity pointing into the bed does not take off.
  Scene down = small_scene();
  down.ensemble.takeoff_velocity = {1.0, -1.0};
  const EnsembleResult none = run_ensemble(down);
  CHECK(count(none, Outcome::NoTakeoff) == 24);
  CHECK(none.hops_flown == 24);
}

TEST_CASE("a grazing impact, whose admissible range is one angle, still splashes", "[ensemble]") {
  // Boost's uniform_real_distribution(lo, lo) never returns; an ensemble hit this at Theta_in ~ 0.
  const Vec2 grazing(1.0, -1e-300);
  const AngleRange range = admissible_range(incidence_angle(grazing));
  REQUIRE(range.hi == range.lo);
  Engine engine = make_stream(1, 0);
  const Rebound r = splash(grazing, BedLaw{}, engine);
  CHECK(r.alpha == range.lo);
}

TEST_CASE("a cancelled run throws Interrupted", "[ensemble]") {
  std::atomic<bool> cancel{true};
  RunOptions options;
  options.cancel = &cancel;
  CHECK_THROWS_AS(run_ensemble(small_scene(), options), Interrupted);
}

TEST_CASE("each hop's record is consistent with its flight and splash", "[ensemble]") {
  const Scene scene = small_scene({"bed.entrainment=\"fixed\""});  // a deposition restarts at the fixed velocity
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, 5);
  std::vector<Hop> hops;
  const std::uint64_t flown =
      follow_grain(model, initial_takeoff_velocity(scene), 30, engine, [&](const Hop& h) { hops.push_back(h); });
  REQUIRE(flown == hops.size());
  const double D = scene.sediment.diameter;
  for (std::size_t k = 0; k < hops.size(); ++k) {
    const Hop& h = hops[k];
    CHECK(h.index == k);
    if (h.flight.status != FlightStatus::Landed) continue;
    const auto& v = h.values;
    CHECK(v[static_cast<int>(Quantity::Length)] == Approx(h.flight.length / D));
    CHECK(v[static_cast<int>(Quantity::Velocity)] ==
          Approx(h.flight.length / h.flight.duration / scene.flow.shear_velocity));
    const double incidence = v[static_cast<int>(Quantity::IncidenceAngle)] / kDeg;
    const AngleRange range = admissible_range(incidence);
    const double alpha = v[static_cast<int>(Quantity::CollisionAngle)] / kDeg;
    CHECK(alpha >= range.lo - 1e-12);
    CHECK(alpha <= range.hi + 1e-12);
    // A rebound is the next hop's takeoff; a deposition restarts from the scene's takeoff velocity.
    if (k + 1 < hops.size()) {
      const Vec2 next = hops[k + 1].flight.takeoff_velocity;
      const Vec2 expected = h.outcome == Outcome::Rebound ? h.rebound.velocity : initial_takeoff_velocity(scene);
      CHECK((next - expected).norm() == Approx(0.0).margin(1e-15));
      CHECK(hops[k + 1].values[static_cast<int>(Quantity::TakeoffAngle)] ==
            Approx(std::atan2(expected.y(), expected.x()) * kDeg));
    }
  }
}

TEST_CASE("a hop's takeoff and incidence angles are the atan2 of its velocities, bit for bit", "[ensemble]") {
  // They are taken from the previous rebound and the splash (not recomputed): the same atan2 of the same vectors
  // (takeoff_angle and incidence_angle, fast_atan2: tests/numerics/test_atan2.cpp bounds it against std::atan2).
  const Scene scene = small_scene({"bed.entrainment=\"fixed\""});
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, 3);
  std::vector<Hop> hops;
  follow_grain(model, initial_takeoff_velocity(scene), 40, engine, [&](const Hop& h) { hops.push_back(h); });
  for (const Hop& h : hops) {
    const Vec2 v0 = h.flight.takeoff_velocity, v1 = h.flight.impact_velocity;
    CHECK(h.values[static_cast<int>(Quantity::TakeoffAngle)] == takeoff_angle(v0) * degrees_per_radian);
    if (h.flight.status == FlightStatus::Landed)
      CHECK(h.values[static_cast<int>(Quantity::IncidenceAngle)] == incidence_angle(v1) * degrees_per_radian);
  }
}

TEST_CASE("trace_grain follows stream 0 and joins the hops into one path", "[ensemble]") {
  const Scene scene = small_scene();
  const Vec2 v0 = initial_takeoff_velocity(scene);
  const Trajectory tr = trace_grain(scene, v0, 4, 3);
  REQUIRE(tr.hops.size() == 4);
  // Same hops as grain 0 of the ensemble.
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, 0);
  std::vector<Hop> hops;
  follow_grain(model, v0, 4, engine, [&](const Hop& h) { hops.push_back(h); });
  for (std::size_t k = 0; k < hops.size(); ++k) CHECK(hops[k].values == tr.hops[k].values);

  bool saw_dense = false;
  double x_end = 0.0, t_end = 0.0;
  for (std::size_t k = 1; k < tr.points.size(); ++k) CHECK(tr.points[k].sample.t >= tr.points[k - 1].sample.t);
  for (std::size_t hop = 0; hop < tr.hops.size(); ++hop) {
    x_end += tr.hops[hop].flight.length;
    t_end += tr.hops[hop].flight.duration;
    const TrajectoryPoint* last = nullptr;
    for (const auto& p : tr.points) {
      if (p.hop != hop) continue;
      saw_dense = saw_dense || !p.sample.step_end;
      if (p.sample.step_end) last = &p;
    }
    REQUIRE(last != nullptr);
    // The hop's last solver step is its impact, at the accumulated length and time.
    CHECK(last->sample.position.x() == Approx(x_end).epsilon(1e-9));
    CHECK(last->sample.t == Approx(t_end).epsilon(1e-9));
    CHECK(last->sample.position.y() == Approx(scene.sediment.diameter / 2).epsilon(1e-6));
  }
  CHECK(saw_dense);
}

TEST_CASE("one process is rank 0 of 1: the parallel collectives return their input", "[ensemble][mpi]") {
  // Also in a SALTATION_MPI build started without mpirun: MPI is not initialised, the code path is one process.
  CHECK(parallel::rank() == 0);
  CHECK(parallel::size() == 1);
  CHECK(parallel::is_root());
  std::vector<std::uint64_t> counts{3, 0, 18446744073709551615ull};
  parallel::sum(counts);
  CHECK(counts == std::vector<std::uint64_t>{3, 0, 18446744073709551615ull});
  CHECK(parallel::first_rank_with(true) == 0);
  CHECK(parallel::first_rank_with(false) == -1);
  CHECK(parallel::broadcast("rank 0's text", 0) == "rank 0's text");
  Moments m;
  for (double x : {0.1, 0.7, 2.9}) m.add(x);
  const std::vector<Moments> back = parallel::gather(std::vector<Moments>{m, Moments{}});
  REQUIRE(back.size() == 2);
  CHECK(std::memcmp(&back[0], &m, sizeof(Moments)) == 0);  // bit for bit
  CHECK(back[1].n == 0);
  CHECK(parallel::gather_strings("a\nb") == std::vector<std::string>{"a\nb"});
}

TEST_CASE("parallel::block splits n items into contiguous blocks that cover them once", "[ensemble][mpi]") {
  for (const std::uint64_t n : {0ull, 1ull, 7ull, 64ull}) {
    for (int ranks = 1; ranks <= 5; ++ranks) {
      std::uint64_t next = 0;
      for (int r = 0; r < ranks; ++r) {
        const parallel::Block b = parallel::block(n, r, ranks);
        CHECK(b.first == next);
        CHECK(b.last - b.first <= n / ranks + 1);
        next = b.last;
      }
      CHECK(next == n);
    }
  }
  CHECK(parallel::block(64, 1, 3).first == 21);
  CHECK(parallel::block(64, 1, 3).last == 42);
}

TEST_CASE("SALTATION_TEST_FAIL_RANK fails the named rank's grains, and split_over_ranks=false flies them all",
          "[ensemble][mpi]") {
  const Scene scene = small_scene();
  RunOptions alone;
  alone.split_over_ranks = false;
  const EnsembleResult split = run_ensemble(scene), whole = run_ensemble(scene, alone);
  CHECK(whole.ranks == 1);
  CHECK(whole.outcomes == split.outcomes);
  CHECK(whole.stats(Quantity::Length).histogram.counts() == split.stats(Quantity::Length).histogram.counts());
  ::setenv("SALTATION_TEST_FAIL_RANK", "1", 1);  // no rank 1 in one process: the run succeeds
  CHECK(run_ensemble(scene).outcomes == split.outcomes);
  ::setenv("SALTATION_TEST_FAIL_RANK", "0", 1);
  CHECK_THROWS_WITH(run_ensemble(scene), "failure injected by SALTATION_TEST_FAIL_RANK");
  ::unsetenv("SALTATION_TEST_FAIL_RANK");
}

namespace {
// Every grain of the scene followed in turn on its own stream, as run_ensemble flies them.
void for_each_hop(const Scene& scene, const std::function<void(std::uint64_t, const Hop&)>& on_hop) {
  const SaltationModel model(scene);
  for (std::uint64_t g = 0; g < scene.ensemble.grains; ++g) {
    Engine engine = make_stream(scene.ensemble.seed, g);
    follow_grain(model, initial_takeoff_velocity(scene), scene.ensemble.burn_in + scene.ensemble.hops, engine,
                 [&](const Hop& hop) { on_hop(g, hop); });
  }
}

bool recorded(const Scene& scene, const Hop& hop) {
  return hop.index >= scene.ensemble.burn_in && hop.flight.status == FlightStatus::Landed;
}

double value(const Hop& hop, Quantity q) { return hop.values[static_cast<int>(q)]; }

// Two-pass Pearson r, independent of CoMoments.
double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(y.size());
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}
}  // namespace

TEST_CASE("a non-finite value is counted in nonfinite, never in the histogram's overflow nor in the moments",
          "[ensemble]") {
  Hop hop;
  hop.values.fill(1.5);
  hop.values[static_cast<int>(Quantity::Length)] = std::numeric_limits<double>::quiet_NaN();
  hop.values[static_cast<int>(Quantity::Height)] = std::numeric_limits<double>::infinity();
  std::vector<Histogram> histograms(kQuantityCount, Histogram(0.0, 1.0, 4));  // 1.5 overflows
  std::array<Moments, kQuantityCount> moments{};
  std::array<std::uint64_t, kQuantityCount> nonfinite{};
  for (int q = 0; q < kQuantityCount; ++q) record_value(hop.values[q], histograms[q], moments[q], nonfinite[q]);
  for (Quantity q : {Quantity::Length, Quantity::Height}) {
    const auto k = static_cast<int>(q);
    CHECK(nonfinite[k] == 1);
    CHECK(histograms[k].overflow() == 0);
    CHECK(histograms[k].total() == 0);
    CHECK(moments[k].n == 0);
  }
  const auto d = static_cast<int>(Quantity::Duration);
  CHECK(nonfinite[d] == 0);
  CHECK(histograms[d].overflow() == 1);
  CHECK(moments[d].n == 1);
  CHECK(moments[d].mean == 1.5);
  // A pair with a non-finite member goes to the joint histogram's nonfinite count only.
  JointHistogram joint(Quantity::Length, Quantity::Height, small_scene());
  joint.fill(std::numeric_limits<double>::quiet_NaN(), 1.0);
  joint.fill(1.0, 1e9);
  joint.fill(1.0, 1.0);
  CHECK(joint.nonfinite == 1);
  CHECK(joint.outside == 1);
  CHECK(std::accumulate(joint.counts.begin(), joint.counts.end(), std::uint64_t{0}) == 1);
}

TEST_CASE("CoMoments: Pearson r of a line is 1, merged halves agree with one pass and with two-pass sums",
          "[ensemble]") {
  CoMoments line, whole, first, second;
  std::vector<double> x, y;
  for (int k = 0; k < 101; ++k) {
    const double a = std::sin(0.37 * k) * 10.0, b = a * 0.5 + std::cos(1.3 * k);
    line.add(a, 3.0 - 2.0 * a);
    whole.add(a, b);
    (k < 40 ? first : second).add(a, b);
    x.push_back(a);
    y.push_back(b);
  }
  CHECK(line.correlation() == Approx(-1.0).epsilon(1e-14));
  first.merge(second);
  CHECK(first.n == whole.n);
  CHECK(first.correlation() == Approx(whole.correlation()).epsilon(1e-13));
  CHECK(whole.correlation() == Approx(pearson(x, y)).epsilon(1e-13));
  CHECK(std::isnan(CoMoments{}.correlation()));
}

TEST_CASE("height_centre is height + D/2, and velocity_flux is total length over total flight time", "[ensemble]") {
  const Scene scene = small_scene();
  double length = 0.0, duration = 0.0;
  for_each_hop(scene, [&](std::uint64_t, const Hop& hop) {
    CHECK(value(hop, Quantity::HeightCentre) == Approx(value(hop, Quantity::Height) + 0.5).epsilon(1e-14));
    if (!recorded(scene, hop)) return;
    length += value(hop, Quantity::Length) * scene.sediment.diameter;
    duration += value(hop, Quantity::Duration);
  });
  RunOptions two;
  two.threads = 2;
  const EnsembleResult r = run_ensemble(scene, two);
  const double expected = length / duration / scene.flow.shear_velocity;
  CHECK(r.velocity_flux.value == Approx(expected).epsilon(1e-12));
  // A ratio of sums, not the mean of the per-hop velocities (long hops weigh more).
  CHECK(std::abs(r.velocity_flux.value - r.stats(Quantity::Velocity).moments.mean) > 1e-3);
  CHECK(r.velocity_flux.stderr_of_value > 0.0);
  CHECK(r.velocity_flux.stderr_of_value < 0.1 * r.velocity_flux.value);
}

TEST_CASE("joint statistics: incidence of a rebound x takeoff of the grain's next hop, length x height",
          "[ensemble]") {
  const Scene scene = small_scene();
  std::vector<double> incidence, takeoff, length, height;
  std::uint64_t last_grain = ~std::uint64_t{0};
  bool pending = false;
  double pending_incidence = 0.0;
  for_each_hop(scene, [&](std::uint64_t g, const Hop& hop) {
    if (g != last_grain) pending = false;
    last_grain = g;
    if (pending) {
      incidence.push_back(pending_incidence);
      takeoff.push_back(value(hop, Quantity::TakeoffAngle));
    }
    pending = recorded(scene, hop) && hop.outcome == Outcome::Rebound;
    pending_incidence = value(hop, Quantity::IncidenceAngle);
    if (!recorded(scene, hop)) return;
    length.push_back(value(hop, Quantity::Length));
    height.push_back(value(hop, Quantity::Height));
  });
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two);
  REQUIRE(a.joint.size() == 2);
  const JointStats &it = a.joint[0], &lh = a.joint[1];
  CHECK(it.moments.n == incidence.size());
  CHECK(it.moments.n < a.stats(Quantity::Length).moments.n);  // depositions and last hops pair with nothing
  CHECK(it.moments.correlation() == Approx(pearson(incidence, takeoff)).epsilon(1e-10));
  CHECK(lh.moments.n == length.size());
  CHECK(lh.moments.correlation() == Approx(pearson(length, height)).epsilon(1e-10));
  CHECK(lh.moments.correlation() > 0.5);  // longer hops are higher
  for (const JointStats& j : a.joint) {
    const std::uint64_t in = std::accumulate(j.histogram.counts.begin(), j.histogram.counts.end(), std::uint64_t{0});
    CHECK(in + j.histogram.outside == j.moments.n);  // n: the finite pairs
    CHECK(j.histogram.nonfinite == 0);
  }
  // The first pair's cell holds it: incidence bins of 1 deg from the histogram's minimum, takeoff bins of 1 deg
  // from 0.
  const double lowest = histogram_spec(scene, Quantity::IncidenceAngle).min;
  const auto cell = static_cast<std::size_t>(incidence[0] - lowest) * 90 + static_cast<std::size_t>(takeoff[0]);
  CHECK(it.histogram.counts[cell] >= 1);
  for (int j = 0; j < kJointCount; ++j) {
    CHECK(a.joint[j].histogram.counts == b.joint[j].histogram.counts);
    const double ra = a.joint[j].moments.correlation(), rb = b.joint[j].moments.correlation();
    CHECK(std::memcmp(&ra, &rb, sizeof(double)) == 0);
  }
  CHECK(std::memcmp(&a.velocity_flux, &b.velocity_flux, sizeof(RatioStat)) == 0);
}

TEST_CASE("samples: the first N recorded hops in grain order, with grain, hop index and start kind", "[ensemble]") {
  const Scene scene = small_scene();
  std::vector<HopSample> expected;
  for_each_hop(scene, [&](std::uint64_t g, const Hop& hop) {
    if (hop.index == 0) CHECK(hop.start == StartKind::Entrainment);
    if (recorded(scene, hop)) expected.push_back({g, hop.index, hop.start, hop.values});
  });
  const std::uint64_t n = 70;  // more than one grain's recorded hops
  REQUIRE(expected.size() > n);
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.samples = two.samples = n;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two);
  REQUIRE(a.samples.size() == n);
  REQUIRE(b.samples.size() == n);
  std::set<StartKind> kinds;
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(a.samples[k].grain == expected[k].grain);
    CHECK(a.samples[k].hop == expected[k].hop);
    CHECK(a.samples[k].start == expected[k].start);
    CHECK(a.samples[k].values == expected[k].values);
    // Field by field: the struct's padding bytes are indeterminate.
    CHECK(std::memcmp(a.samples[k].values.data(), b.samples[k].values.data(), sizeof(a.samples[k].values)) == 0);
    CHECK(std::tie(a.samples[k].grain, a.samples[k].hop, a.samples[k].start) ==
          std::tie(b.samples[k].grain, b.samples[k].hop, b.samples[k].start));
    kinds.insert(a.samples[k].start);
  }
  CHECK(kinds.size() == 2);  // both rebounds and entrainments (after depositions) are sampled
  CHECK(std::string(to_string(StartKind::Entrainment)) == "entrainment");
  CHECK(run_ensemble(scene).samples.empty());  // none unless asked for
}

TEST_CASE("hops_rebound: the histograms of the recorded hops that started with a rebound, any thread count",
          "[ensemble]") {
  const Scene scene = small_scene({"bed.entrainment=\"fixed\""});
  std::vector<Histogram> expected;
  for (int q = 0; q < kQuantityCount; ++q) expected.emplace_back(histogram_spec(scene, static_cast<Quantity>(q)));
  std::uint64_t rebound = 0, entrained = 0, rests = 0;
  for_each_hop(scene, [&](std::uint64_t, const Hop& hop) {
    rests += std::isfinite(hop.rest_time);
    if (!recorded(scene, hop)) return;
    (hop.start == StartKind::Rebound ? rebound : entrained) += 1;
    if (hop.start == StartKind::Rebound)
      for (int q = 0; q < kQuantityCount; ++q) expected[q].fill(hop.values[q]);
  });
  REQUIRE(entrained > 0);
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, two);
  for (int q = 0; q < kQuantityCount; ++q) {
    CHECK(a.quantities_rebound[q].histogram.counts() == expected[q].counts());
    CHECK(a.quantities_rebound[q].moments.n == rebound);
    CHECK(a.quantities[q].moments.n == rebound + entrained);
    CHECK(b.quantities_rebound[q].histogram.counts() == a.quantities_rebound[q].histogram.counts());
    CHECK(std::memcmp(&a.quantities_rebound[q].moments, &b.quantities_rebound[q].moments, sizeof(Moments)) == 0);
  }
  // The fixed rule: one rest of length 0 per re-entrainment.
  CHECK(a.rest.moments.n == rests);
  CHECK(a.rest.moments.n == a.reentrainments);
  CHECK(a.rest.moments.mean == 0.0);
  CHECK(a.rest.stayed_at_rest == 0);
}

TEST_CASE("threads beyond the batches are not started, histograms above 1 GiB fail before allocating",
          "[ensemble]") {
  const Scene scene = small_scene({"ensemble.grains=3", "histograms.velocity.bins=1000000"});  // 3 batches
  RunOptions one, many;
  one.threads = 1;
  many.threads = 64;  // 64 copies of the histograms before, 1 GiB
  const EnsembleResult a = run_ensemble(scene, one), b = run_ensemble(scene, many);
  CHECK(a.batches == 3);
  CHECK(b.threads == 3);
  CHECK(a.threads == 1);
  CHECK(a.outcomes == b.outcomes);
  CHECK(a.stats(Quantity::Velocity).histogram.counts() == b.stats(Quantity::Velocity).histogram.counts());
  // The joint length x height histogram has 1e6 x 100 bins: 0.75 GiB per copy, the thread's and the sum.
  const Scene wide = small_scene({"histograms.length.bins=1000000"});
  CHECK_THROWS_AS(run_ensemble(wide, one), InputError);
  CHECK_THROWS_WITH(run_ensemble(wide, one),
                    Catch::StartsWith("histograms.length.bins = 1000000: the histograms of 1 thread(s) would take 1.6") &&
                        Catch::Contains("GiB") && Catch::Contains("above the limit of 1 GiB"));
  CHECK_NOTHROW(run_ensemble(small_scene({"histograms.length.bins=10000"}), one));  // 7.5 MiB per copy
}

TEST_CASE("a signal within a hop stops run_ensemble with Interrupted, not a failure", "[ensemble][interrupt]") {
  const InterruptGuard guard;
  std::raise(SIGINT);  // before any hop: the first step of the first hop sees it
  CHECK_THROWS_AS(run_ensemble(small_scene(), RunOptions{}), Interrupted);  // no cancel pointer given
  std::atomic<bool> cancel{false};
  RunOptions options;
  options.cancel = &cancel;
  CHECK_THROWS_AS(run_ensemble(small_scene(), options), Interrupted);
}

TEST_CASE("a grazing takeoff never flies a zero-length hop: the walk recovers or ends named", "[ensemble][events]") {
  // The smallest run that showed the loop: grain 2905 of `saltation run experiments/default.toml --grains 3000
  // --hops 40 --set integrator.rtol=1e-3 --set integrator.atol=1e-6`, re-entrained at 0.037 degrees; its first
  // step dipped below the plane and rose again, so the hop landed at its takeoff and the splash, hit from below,
  // returned the same velocity for every later hop (duration 0, length 0, incidence -0.037 degrees).
  const Scene scene = load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml",
                                 {"integrator.rtol=1e-3", "integrator.atol=1e-6", "bed.geometry=regular",
                                  "bed.entrainment=\"turbulent\""});
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, 2905);
  std::vector<Hop> hops;
  follow_grain(model, initial_takeoff_velocity(scene), 45, engine, [&](const Hop& h) { hops.push_back(h); });
  const auto value = [](const Hop& h, Quantity q) { return h.values[static_cast<int>(q)]; };
  std::size_t grazing = hops.size();
  for (std::size_t k = 0; k < hops.size(); ++k) {
    const Hop& h = hops[k];
    if (grazing == hops.size() && h.flight.takeoff_velocity.y() > 0.0 && value(h, Quantity::TakeoffAngle) < 0.1)
      grazing = k;
    if (h.flight.takeoff_velocity.y() <= 0.0 || h.flight.status != FlightStatus::Landed) continue;
    INFO("hop " << k);
    CHECK(value(h, Quantity::Duration) > 0.0);
    CHECK(value(h, Quantity::Length) > 0.0);
    CHECK(value(h, Quantity::IncidenceAngle) >= 0.0);  // it lands moving down
  }
  // The case itself is still in the stream (else this reproducer needs a new grain or tolerance).
  REQUIRE(grazing < hops.size());
  INFO("grazing takeoff at hop " << grazing << ", " << value(hops[grazing], Quantity::TakeoffAngle) << " degrees");
  // After it the grain recovers (a hop of more than 1 D) or its walk ends with a named outcome.
  bool recovered = false;
  for (std::size_t k = grazing + 1; k < hops.size(); ++k) recovered = recovered || value(hops[k], Quantity::Length) > 1.0;
  CHECK((recovered || hops.back().outcome != Outcome::Rebound));
}
