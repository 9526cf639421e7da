#include "reduce.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

#include "saltation/core/errors.hpp"
#include "saltation/ensemble/parallel.hpp"

namespace saltation::detail {

namespace {
std::string error_text(const std::exception_ptr& error) {
  if (!error) return "";
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

}  // namespace

// Rethrows a failure or the interruption; with several ranks, every rank throws the lowest failed rank's error.
void stop_if_failed(const BatchRun& run) {
  const bool cancelled = (run.options.cancel && run.options.cancel->load()) || interrupt_requested();
  if (run.share.ranks == 1) {
    if (run.error) std::rethrow_exception(run.error);
    if (cancelled) throw Interrupted();
    return;
  }
  const bool mine = run.error != nullptr;
  const int failed = parallel::first_rank_with(mine);
  parallel::drain_failure_notices(parallel::count_ranks_with(mine) - (mine ? 1 : 0));
  if (failed >= 0)
    throw parallel::RankFailure(failed, "rank " + std::to_string(failed) + " of " + std::to_string(run.share.ranks) +
                                            " failed: " + parallel::broadcast(error_text(run.error), failed));
  if (parallel::first_rank_with(cancelled) >= 0) throw Interrupted();
}

// The threads' tallies merged; with several ranks, summed over the ranks (integers: exact).
Tally total_tally(const BatchRun& run) {
  Tally total(run.scene);
  for (const auto& t : run.tallies) total.merge(t);
  if (run.share.ranks == 1) return total;
  std::vector<std::uint64_t> counts = total.packed();
  parallel::sum(counts);
  return Tally::unpacked(run.scene, counts);
}

// The first `max` samples of this rank's batches, in batch (so grain) order.
std::vector<HopSample> first_samples(const BatchRun& run, std::uint64_t max) {
  std::vector<HopSample> samples;
  for (std::uint64_t b = run.share.first; b < run.share.last && samples.size() < max; ++b)
    for (const HopSample& h : run.moments[b].samples)
      if (samples.size() < max) samples.push_back(h);
  return samples;
}

// With several ranks, each rank's block of batch moments, gathered in batch order onto every rank, and
// the first samples of all ranks, in rank (so grain) order.
std::vector<HopSample> gather_moments(BatchRun& run) {
  const std::uint64_t max = run.options.samples;
  if (run.share.ranks == 1) return first_samples(run, max);
  std::vector<BatchStats> mine;
  for (std::uint64_t b = run.share.first; b < run.share.last; ++b) mine.push_back(run.moments[b].s);
  const std::vector<BatchStats> all = parallel::gather(mine);
  for (std::size_t b = 0; b < all.size(); ++b) run.moments[b].s = all[b];
  std::vector<HopSample> samples = parallel::gather(first_samples(run, max));
  if (samples.size() > max) samples.resize(max);
  return samples;
}

// Moments pooled over the batches in batch order, and their batch-means standard error.
template <class Get>
std::pair<Moments, double> pooled_moments(const BatchRun& run, Get get) {
  std::vector<Moments> per_batch;
  Moments pooled;
  for (const auto& bm : run.moments) {
    per_batch.push_back(get(bm.s));
    pooled.merge(get(bm.s));
  }
  return {pooled, batch_means_stderr(per_batch)};
}

std::vector<QuantityStats> quantity_stats(const BatchRun& run, const QuantityHistograms& h,
                                          QuantityMoments BatchStats::*moments) {
  std::vector<QuantityStats> stats;
  for (int q = 0; q < kQuantityCount; ++q) {
    const auto [pooled, stderr_of_mean] = pooled_moments(run, [&](const BatchStats& b) { return (b.*moments)[q]; });
    stats.push_back({static_cast<Quantity>(q), h.histograms[q], pooled, stderr_of_mean, h.nonfinite[q]});
  }
  return stats;
}

RestStats rest_stats(const BatchRun& run, std::uint64_t stayed_at_rest) {
  const auto [pooled, stderr_of_mean] = pooled_moments(run, [](const BatchStats& b) { return b.rest; });
  return {pooled, stderr_of_mean, stayed_at_rest, run.scene.sediment.diameter / run.scene.flow.shear_velocity};
}

// (sum of numerator / sum of denominator) over the batches with the ratio estimator's standard error
// sqrt(B/(B-1) sum_b (n_b - R d_b)^2) / d over the B batches with d_b > 0 (as batch_means_stderr).
template <class Num, class Den>
RatioStat batch_ratio(const BatchRun& run, Num num, Den den) {
  double n = 0.0, d = 0.0, filled = 0.0;
  for (const auto& bm : run.moments) {
    n += num(bm.s);
    d += den(bm.s);
    filled += den(bm.s) > 0.0;
  }
  const double ratio = n / d;
  double squares = 0.0;
  for (const auto& bm : run.moments)
    if (den(bm.s) > 0.0) squares += std::pow(num(bm.s) - ratio * den(bm.s), 2);
  const double stderr_of_ratio =
      filled < 2.0 ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(filled / (filled - 1.0) * squares) / d;
  return {ratio, stderr_of_ratio};
}

// Empty (NaN shares) unless bed.entrainment = moment-balance.
RollingStats rolling_stats(const BatchRun& run) {
  RollingStats r;
  if (run.scene.bed.entrainment != EntrainmentLaw::MomentBalance) return r;
  std::tie(r.length, r.stderr_length) = pooled_moments(run, [](const BatchStats& b) { return b.roll_length; });
  std::tie(r.duration, r.stderr_duration) = pooled_moments(run, [](const BatchStats& b) { return b.roll_duration; });
  std::tie(r.velocity, r.stderr_velocity) = pooled_moments(run, [](const BatchStats& b) { return b.roll_velocity; });
  double rest = 0.0, rolling = 0.0, flight = 0.0;
  for (const auto& bm : run.moments) {
    rest += bm.s.rest_sum;
    rolling += bm.s.roll_duration_sum;
    flight += bm.s.duration_sum;
  }
  const double total = rest + rolling + flight;
  if (total > 0.0) r.share_rest = rest / total, r.share_rolling = rolling / total, r.share_flight = flight / total;
  const double to_u_star = run.scene.sediment.diameter / run.scene.flow.shear_velocity;
  const RatioStat v = batch_ratio(
      run, [](const BatchStats& b) { return b.length_sum + b.roll_length_sum; },
      [](const BatchStats& b) { return b.duration_sum + b.roll_duration_sum; });
  r.moving_velocity = {v.value * to_u_star, v.stderr_of_value * to_u_star};
  return r;
}

// Total length / total duration over the batches, in u*.
RatioStat velocity_flux(const BatchRun& run) {
  const double to_u_star = run.scene.sediment.diameter / run.scene.flow.shear_velocity;
  const RatioStat v = batch_ratio(
      run, [](const BatchStats& b) { return b.length_sum; }, [](const BatchStats& b) { return b.duration_sum; });
  return {v.value * to_u_star, v.stderr_of_value * to_u_star};
}

// Merges the tallies and the batches' moments, in a fixed order.
EnsembleResult collect(const BatchRun& run, const Tally& total) {
  const Scene& scene = run.scene;
  EnsembleResult r;
  r.grains = run.grains;
  r.hops_per_grain = scene.ensemble.hops;
  r.burn_in = scene.ensemble.burn_in;
  r.seed = scene.ensemble.seed;
  r.batches = run.batches;
  r.threads = static_cast<int>(run.tallies.size());
  r.engine = run.engine.description;
  r.ranks = run.share.ranks;
  r.grain_collisions_skipped_dilute = grain_collisions_skipped_as_dilute(scene);
  r.quantities = quantity_stats(run, total.all, &BatchStats::q);
  r.quantities_rebound = quantity_stats(run, total.rebound, &BatchStats::rebound);
  r.rest = rest_stats(run, total.stayed_at_rest);
  r.rolling = rolling_stats(run);
  r.rolling.rocks = total.rocks;
  for (int j = 0; j < kJointCount; ++j) {
    CoMoments pooled;
    for (const auto& bm : run.moments) pooled.merge(bm.s.joint[j]);
    r.joint.push_back({total.joint[j], pooled});
  }
  r.velocity_flux = velocity_flux(run);
  r.outcomes = total.outcomes;
  r.reentrainments = total.reentrainments;
  r.hops_flown = total.hops_flown;
  r.steps = total.steps;
  r.rhs_evaluations = total.rhs_evaluations;
  r.grain_collisions = total.grain_collisions;
  return r;
}

}  // namespace saltation::detail
