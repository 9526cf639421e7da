#pragma once
// The Monte Carlo ensemble: many grains, each hopping along the bed on its own random stream.
// Per hop, a flight (SaltationModel::fly) ends at an impact, and the splash step (bed.hpp)
// draws the collision angle and the rebound. Statistics are kept as histograms, moments and co-moments
// (per hop only for the first RunOptions::samples hops), and reduced in a fixed order: results are
// bit-identical for any thread count.
#include <array>
#include <cmath>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltation/physics/bed.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/config/quantities.hpp"
#include "saltation/numerics/histogram.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/core/progress.hpp"
#include "saltation/config/scene.hpp"

namespace saltation {

// How a hop ended. Rebound and Deposition are landed hops; the others end the grain.
enum class Outcome { Rebound, Deposition, AboveSurface, Suspended, StepFailure, NoTakeoff };
constexpr int kOutcomeCount = 6;
const char* to_string(Outcome o);  // "rebound", "deposition", "above_surface", ...

// How a hop started: with the rebound of the hop before, or with the restart of a grain at rest (the first
// hop, or the takeoff after a deposition), called entrainment.
enum class StartKind { Rebound, Entrainment };
const char* to_string(StartKind k);  // "rebound" or "entrainment"

// One hop and what it measured. The quantities are meaningful for landed hops only.
struct Hop {
  std::uint64_t index = 0;  // 0-based, burn-in included
  StartKind start = StartKind::Entrainment;
  Flight flight;
  Rebound rebound{};     // the splash that ended a landed hop
  Outcome outcome = Outcome::Rebound;
  bool reentrained = false;  // a deposition after which the grain restarted (bed.on_failure = reentrain)
  // A deposition followed by a rest (bed.on_failure = reentrain): its length in s (0 for bed.entrainment =
  // fixed), and whether the grain was still at rest after bed.max_rest_time_D_ustar (it stays there).
  double rest_time = std::numeric_limits<double>::quiet_NaN();
  bool stayed_at_rest = false;
  // bed.entrainment = moment-balance: the rolling steps after the landing (rest_time is NaN unless it rested).
  std::vector<RollingStep> rolling;
  // Lift-offs of the bed phase that fell back into the pocket they left (random bed): no hops, but part of the
  // rest (their flight time is in rest_time), and the flights' cost.
  struct Rocks {
    std::uint64_t count = 0, steps = 0, rhs_evaluations = 0, grain_collisions = 0;
  } rocks;
  // In the units of units_of(Quantity), indexed by Quantity.
  std::array<double, kQuantityCount> values{};
};

// Follows one grain for up to `hops` hops, starting with `takeoff` (m/s), and calls on_hop for each.
// After a deposition the grain rests and is re-entrained by the scene's law (bed.entrainment), or stops
// (bed.on_failure = stop, or still at rest after the longest rest); a flight that does not land (above the
// surface, suspended, step failure, no takeoff) ends the grain. The fluid seen is carried from hop to hop
// through the rests. Stops early, between hops, once `cancel` is set. Returns the number of hops flown.
std::uint64_t follow_grain(const SaltationModel& model, const Vec2& takeoff, std::uint64_t hops, Engine& engine,
                           const std::function<void(const Hop&)>& on_hop, const TrajectoryObserver& observer = {},
                           int dense_samples = 0, const std::atomic<bool>* cancel = nullptr);
// The same with the entrainment law given (the one above builds Entrainment(scene, model.turbulence())).
std::uint64_t follow_grain(const SaltationModel& model, const Entrainment& entrainment, const Vec2& takeoff,
                           std::uint64_t hops, Engine& engine, const std::function<void(const Hop&)>& on_hop,
                           const TrajectoryObserver& observer = {}, int dense_samples = 0,
                           const std::atomic<bool>* cancel = nullptr);

// The ensemble's takeoff velocity for the first hop and for re-entrainment by the fixed law, m/s.
Vec2 initial_takeoff_velocity(const Scene& scene);

// True when the scene asks for grain-grain collisions but the regime is dilute (C < 1e-3), so they are skipped.
bool grain_collisions_skipped_as_dilute(const Scene& scene);

struct QuantityStats {
  Quantity quantity;
  Histogram histogram;  // finite values only
  Moments moments;      // finite values only
  double stderr_of_mean;  // from batch means, docs/analysis.md "What a run writes"
  std::uint64_t nonfinite = 0;  // NaN or infinite values: in neither the histogram nor the moments
};

// Adds a recorded value to its histogram and moments, or counts it in `nonfinite` when it is NaN or infinite.
void record_value(double x, Histogram& histogram, Moments& moments, std::uint64_t& nonfinite);
// The same with r = 1 / (moments.n + 1) given (Moments::add).
inline void record_value(double x, Histogram& histogram, Moments& moments, std::uint64_t& nonfinite, double r) {
  if (!std::isfinite(x)) {
    ++nonfinite;
    return;
  }
  histogram.fill(x);
  moments.add(x, r);
}

// Streaming co-moments of pairs (x, y) for Pearson's r; merge() is Chan's pairwise update, so merging
// batches in a fixed order gives the same bits for any split of the work.
struct CoMoments {
  std::uint64_t n = 0;
  double mean_x = 0.0, mean_y = 0.0, m2x = 0.0, m2y = 0.0, cxy = 0.0;

  void add(double x, double y);
  void merge(const CoMoments& other);
  double correlation() const;  // Pearson r; NaN for n < 2 or a constant variable
};

// A 2-D histogram of pairs on the binning of two quantities' histograms: counts[i * y_bins + j] holds the
// pairs with x in bin i and y in bin j. Pairs with a value outside its range go to `outside`, pairs with
// a non-finite value to `nonfinite`.
struct JointHistogram {
  Quantity x, y;
  HistogramSpec x_spec, y_spec;
  std::vector<std::uint64_t> counts;
  std::uint64_t outside = 0, nonfinite = 0;
  double x_scale, y_scale;  // bins per unit of x and of y

  JointHistogram(Quantity x, Quantity y, const Scene& scene);
  void fill(double vx, double vy);
  void merge(const JointHistogram& other);  // same binning
};

// The joint statistics, in this order: incidence angle of hop k x takeoff angle of hop k+1 of the same grain
// when hop k ended in a rebound ("incidence_takeoff"), and length x height of a hop ("length_height").
constexpr int kJointCount = 2;
const char* joint_name(int j);
struct JointStats {
  JointHistogram histogram;
  CoMoments moments;  // merged over the batches in batch order
};

// A ratio of sums over the recorded hops, with its standard error from the batches' ratios.
struct RatioStat {
  double value = 0.0, stderr_of_value = 0.0;
};

// The record of one recorded hop, for `run --samples N`.
struct HopSample {
  std::uint64_t grain = 0, hop = 0;  // hop: index within the grain, burn-in included
  StartKind start = StartKind::Entrainment;
  std::array<double, kQuantityCount> values{};
};

// The rests of deposited grains before their re-entrainment, over every flown hop (burn-in included, as the
// outcomes); 0 for bed.entrainment = fixed.
struct RestStats {
  Moments moments;              // in D/u*
  double stderr_of_mean = 0.0;  // D/u*, from batch means
  std::uint64_t stayed_at_rest = 0;  // grains still at rest after bed.max_rest_time_D_ustar (they stay there)
  double time_scale = 0.0;      // D/u*, s
};

// The rolling steps of bed.entrainment = moment-balance over the recorded hops, and the time shares.
struct RollingStats {
  Moments length, duration, velocity;  // per rolling step: D, s, u*
  double stderr_length = 0.0, stderr_duration = 0.0, stderr_velocity = 0.0;  // from batch means
  // Shares of the recorded time at rest (rests that ended in a re-entrainment), rolling and in flight.
  double share_rest = std::numeric_limits<double>::quiet_NaN(), share_rolling = share_rest, share_flight = share_rest;
  // Length over time of the moving grains, flights and rolling steps together, in u* (a flume's particle velocity).
  RatioStat moving_velocity;
  std::uint64_t rocks = 0;  // lift-offs that fell back into their pocket (Hop::rocks), over every flown hop
};

struct EnsembleResult {
  std::uint64_t grains = 0, hops_per_grain = 0, burn_in = 0, seed = 0;
  std::vector<QuantityStats> quantities;             // in Quantity order
  std::vector<QuantityStats> quantities_rebound;     // the same over the hops that started with a rebound
  RestStats rest;
  RollingStats rolling;
  std::vector<JointStats> joint;                     // in joint_name order
  // Total length / total flight time of the recorded hops, in u*: the velocity that sets the bedload flux.
  RatioStat velocity_flux;
  std::vector<HopSample> samples;                    // the first RunOptions::samples recorded hops, in grain order
  std::array<std::uint64_t, kOutcomeCount> outcomes{};  // every flown hop, burn-in included
  std::uint64_t reentrainments = 0;
  std::uint64_t hops_flown = 0, steps = 0, rhs_evaluations = 0, grain_collisions = 0;
  std::uint64_t batches = 0;
  bool grain_collisions_skipped_dilute = false;
  int threads = 1;  // per rank
  std::string engine;  // the flights' engine: "lanes: W (isa)" (flight_engine)
  int ranks = 1;    // MPI ranks that shared the grains
  double wall_time_s = 0.0;

  const QuantityStats& stats(Quantity q) const { return quantities[static_cast<int>(q)]; }
};

struct RunOptions {
  int threads = 0;                           // 0: OpenMP's default
  ProgressReporter* progress = nullptr;      // updated from one thread
  const std::atomic<bool>* cancel = nullptr;  // checked between hops
  // Under mpirun, split the batches over the ranks (every rank must call run_ensemble); false: this
  // process flies every grain alone, as `sweep` does when it spreads its points over the ranks.
  bool split_over_ranks = true;
  std::uint64_t samples = 0;  // keep the records of the first `samples` recorded hops (grain order)
};

// A run stopped by its cancel flag (SIGINT) throws Interrupted (core/progress.hpp).

// Grains are split into min(grains, 64) fixed batches of consecutive grains; batch moments are merged
// in batch order and give the standard error. Throws Interrupted when cancelled.
// With K MPI ranks (split_over_ranks), rank r flies batches [r B/K, (r+1) B/K) on its threads; counts are
// summed exactly and the batch moments gathered in batch order, so every rank returns the result of one
// process, bit for bit. A rank whose grains throw makes every rank throw parallel::RankFailure naming it.
// SALTATION_TEST_FAIL_RANK=r (tests only) makes rank r's first grain throw.
EnsembleResult run_ensemble(const Scene& scene, const RunOptions& options = {});

// How run_ensemble flies the scene's hops: "lanes: 8 (avx512)" (integrator.lanes, flight/runner.hpp), with
// ", composed terms" for a term set on the runtime-composed right-hand side. Throws InputError for a width this
// CPU lacks.
std::string flight_engine(const Scene& scene);

// One grain traced for `saltation trajectory`: samples have t and x from the grain's first takeoff.
struct TrajectoryPoint {
  std::uint64_t hop;
  TrajectorySample sample;
};
struct Trajectory {
  std::vector<TrajectoryPoint> points;
  std::vector<Hop> hops;
};
// Seeded by make_stream(ensemble.seed, grain), the stream of grain `grain` of run_ensemble: with the scene's
// takeoff velocity its hops are that grain's (burn-in included). The same scene always gives the same trajectory.
Trajectory trace_grain(const Scene& scene, const Vec2& takeoff, std::uint64_t hops, int dense_samples,
                       std::uint64_t grain = 0);
// The same trajectory handed to `sink` point by point as it is computed, kept nowhere: bounded memory for
// any number of hops and samples. Returns the hops.
using TrajectorySink = std::function<void(const TrajectoryPoint&)>;
std::vector<Hop> trace_grain(const Scene& scene, const Vec2& takeoff, std::uint64_t hops, int dense_samples,
                             std::uint64_t grain, const TrajectorySink& sink);

}  // namespace saltation
