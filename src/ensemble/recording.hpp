#pragma once
// Recording a run's hops (docs/architecture.md, "Ensemble"): per-thread integer tallies (histograms and
// counters, merged in any order) and per-batch moments (merged in batch order), and the recorder of one grain.
#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "saltation/ensemble/ensemble.hpp"

namespace saltation::detail {

// The joint statistics' quantities, in joint_name order.
constexpr std::array<std::pair<Quantity, Quantity>, kJointCount> kJointAxes = {
    {{Quantity::IncidenceAngle, Quantity::TakeoffAngle}, {Quantity::Length, Quantity::Height}}};
constexpr int kIncidenceTakeoff = 0, kLengthHeight = 1;

std::vector<JointHistogram> joint_histograms(const Scene& scene);

using QuantityMoments = std::array<Moments, kQuantityCount>;

// One histogram per quantity and its count of non-finite values.
struct QuantityHistograms {
  std::vector<Histogram> histograms;
  std::array<std::uint64_t, kQuantityCount> nonfinite{};

  explicit QuantityHistograms(const Scene& scene) {
    for (int q = 0; q < kQuantityCount; ++q) histograms.emplace_back(histogram_spec(scene, static_cast<Quantity>(q)));
  }
  // The quantities' moments count alike (but after a non-finite value): one division for all of them.
  void record(const std::array<double, kQuantityCount>& v, QuantityMoments& moments) {
    const std::uint64_t n = moments[0].n;
    const double r = 1.0 / static_cast<double>(n + 1);
    for (int q = 0; q < kQuantityCount; ++q)
      record_value(v[q], histograms[q], moments[q], nonfinite[q],
                   moments[q].n == n ? r : 1.0 / static_cast<double>(moments[q].n + 1));
  }
  void merge(const QuantityHistograms& o) {
    for (int q = 0; q < kQuantityCount; ++q) histograms[q].merge(o.histograms[q]);
    for (int q = 0; q < kQuantityCount; ++q) nonfinite[q] += o.nonfinite[q];
  }
  void pack(std::vector<std::uint64_t>& v) const {
    for (const Histogram& h : histograms) {
      v.insert(v.end(), h.counts().begin(), h.counts().end());
      v.push_back(h.underflow());
      v.push_back(h.overflow());
    }
    v.insert(v.end(), nonfinite.begin(), nonfinite.end());
  }
  void unpack(std::vector<std::uint64_t>::const_iterator& at) {
    for (Histogram& h : histograms) {
      const auto bins = static_cast<std::ptrdiff_t>(h.counts().size());
      h.add_counts(std::vector<std::uint64_t>(at, at + bins), at[bins], at[bins + 1]);
      at += bins + 2;
    }
    for (auto& n : nonfinite) n = *at++;
  }
};

// Per-thread histograms and counters: integers, so their merge order is free.
// Cache-line aligned so that threads do not share lines (false sharing).
struct alignas(64) Tally {
  QuantityHistograms all, rebound;  // every recorded hop, and those that started with a rebound
  std::vector<JointHistogram> joint;
  std::array<std::uint64_t, kOutcomeCount> outcomes{};
  std::uint64_t reentrainments = 0, stayed_at_rest = 0, hops_flown = 0, steps = 0, rhs_evaluations = 0,
                grain_collisions = 0, rocks = 0;

  explicit Tally(const Scene& scene) : all(scene), rebound(scene), joint(joint_histograms(scene)) {}
  void merge(const Tally& o) {
    all.merge(o.all);
    rebound.merge(o.rebound);
    for (int j = 0; j < kJointCount; ++j) joint[j].merge(o.joint[j]);
    for (int k = 0; k < kOutcomeCount; ++k) outcomes[k] += o.outcomes[k];
    reentrainments += o.reentrainments;
    stayed_at_rest += o.stayed_at_rest;
    hops_flown += o.hops_flown;
    steps += o.steps;
    rhs_evaluations += o.rhs_evaluations;
    grain_collisions += o.grain_collisions;
    rocks += o.rocks;
  }
  // Every count in one flat vector, for an exact sum over the ranks; unpacked() reads it back.
  std::vector<std::uint64_t> packed() const {
    std::vector<std::uint64_t> v;
    all.pack(v);
    rebound.pack(v);
    for (const JointHistogram& h : joint) {
      v.insert(v.end(), h.counts.begin(), h.counts.end());
      v.insert(v.end(), {h.outside, h.nonfinite});
    }
    v.insert(v.end(), outcomes.begin(), outcomes.end());
    v.insert(v.end(), {reentrainments, stayed_at_rest, hops_flown, steps, rhs_evaluations, grain_collisions, rocks});
    return v;
  }
  static Tally unpacked(const Scene& scene, const std::vector<std::uint64_t>& v) {
    Tally t(scene);
    auto at = v.cbegin();
    t.all.unpack(at);
    t.rebound.unpack(at);
    for (JointHistogram& h : t.joint) {
      for (auto& c : h.counts) c = *at++;
      h.outside = *at++;
      h.nonfinite = *at++;
    }
    for (auto& o : t.outcomes) o = *at++;
    for (std::uint64_t* c : {&t.reentrainments, &t.stayed_at_rest, &t.hops_flown, &t.steps, &t.rhs_evaluations,
                             &t.grain_collisions, &t.rocks})
      *c = *at++;
    return t;
  }
};

// A batch's floating-point statistics, merged in batch order.
struct BatchStats {
  QuantityMoments q, rebound;  // every recorded hop, and those that started with a rebound
  Moments rest;                // rest times after depositions, in D/u* (every flown hop, as the outcomes)
  std::array<CoMoments, kJointCount> joint;
  double length_sum = 0.0, duration_sum = 0.0;  // D and s, over hops with both finite (velocity_flux)
  Moments roll_length, roll_duration, roll_velocity;  // per rolling step after a recorded hop: D, s, u*
  double roll_length_sum = 0.0, roll_duration_sum = 0.0, rest_sum = 0.0;  // D, s, s (rests that ended)
};
struct alignas(64) BatchMoments {
  BatchStats s;
  std::vector<HopSample> samples;  // its first RunOptions::samples recorded hops
};

// One tally per thread, allocated only when they and their sum fit in 1 GiB; else an InputError naming the
// widest histograms.Q.bins.
std::vector<Tally> thread_tallies(const Scene& scene, int threads);

// Records one grain's hops into its thread's tally and its batch; pairs each recorded rebound's incidence
// angle with the takeoff angle of the grain's next hop.
struct GrainRecorder {
  Tally& tally;
  BatchMoments& batch;
  std::uint64_t burn_in, max_samples, grain;
  double per_D_ustar;  // u*/D: rest times in D/u*
  double pending_incidence = std::numeric_limits<double>::quiet_NaN();
  bool pending = false;

  void pair(int j, double x, double y) {
    tally.joint[j].fill(x, y);
    if (std::isfinite(x) && std::isfinite(y)) batch.s.joint[j].add(x, y);
  }
  // The rolling steps and the rest after a recorded hop.
  void record_bed(const Hop& hop) {
    BatchStats& b = batch.s;
    for (const RollingStep& r : hop.rolling) {
      b.roll_length.add(r.length);
      b.roll_duration.add(r.duration);
      b.roll_velocity.add(r.length / (r.duration * per_D_ustar));
      b.roll_length_sum += r.length;
      b.roll_duration_sum += r.duration;
    }
    if (hop.reentrained && std::isfinite(hop.rest_time)) b.rest_sum += hop.rest_time;
  }
  void operator()(const Hop& hop) {
    ++tally.outcomes[static_cast<int>(hop.outcome)];
    tally.reentrainments += hop.reentrained;
    tally.stayed_at_rest += hop.stayed_at_rest;
    if (std::isfinite(hop.rest_time)) batch.s.rest.add(hop.rest_time * per_D_ustar);
    tally.steps += hop.flight.steps + hop.rocks.steps;
    tally.rhs_evaluations += hop.flight.rhs_evaluations + hop.rocks.rhs_evaluations;
    tally.grain_collisions += hop.flight.grain_collisions + hop.rocks.grain_collisions;
    tally.rocks += hop.rocks.count;
    const auto& v = hop.values;
    if (pending) pair(kIncidenceTakeoff, pending_incidence, v[static_cast<int>(Quantity::TakeoffAngle)]);
    pending = false;
    if (hop.index < burn_in || hop.flight.status != FlightStatus::Landed) return;
    tally.all.record(v, batch.s.q);
    if (hop.start == StartKind::Rebound) tally.rebound.record(v, batch.s.rebound);
    const double length = v[static_cast<int>(Quantity::Length)], duration = v[static_cast<int>(Quantity::Duration)];
    pair(kLengthHeight, length, v[static_cast<int>(Quantity::Height)]);
    if (std::isfinite(length) && std::isfinite(duration)) {
      batch.s.length_sum += length;
      batch.s.duration_sum += duration;
    }
    record_bed(hop);
    pending = hop.outcome == Outcome::Rebound;
    pending_incidence = v[static_cast<int>(Quantity::IncidenceAngle)];
    if (batch.samples.size() < max_samples) batch.samples.push_back({grain, hop.index, hop.start, v});
  }
};

}  // namespace saltation::detail
