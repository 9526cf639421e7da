#include "saltation/ensemble/ensemble.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "saltation/core/constants.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/config/derived.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/ensemble/parallel.hpp"
#include "saltation/flight/forces.hpp"
#include "saltation/flight/lanes.hpp"
#include "saltation/ensemble/pilot.hpp"

namespace saltation {

namespace {
constexpr std::uint64_t kMaxBatches = 64;

Outcome outcome_of(FlightStatus status) {
  switch (status) {
    case FlightStatus::Landed: return Outcome::Rebound;
    case FlightStatus::AboveSurface: return Outcome::AboveSurface;
    case FlightStatus::Suspended: return Outcome::Suspended;
    case FlightStatus::StepFailure: return Outcome::StepFailure;
    case FlightStatus::NoTakeoff: return Outcome::NoTakeoff;
  }
  return Outcome::StepFailure;
}

// `takeoff` = takeoff_angle(f.takeoff_velocity), radians, known to the caller (the previous rebound's).
void measure(Hop& hop, const Scene& scene, double takeoff) {
  const double D = scene.sediment.diameter, u_star = scene.flow.shear_velocity;
  const Flight& f = hop.flight;
  auto& v = hop.values;
  v[static_cast<int>(Quantity::Length)] = f.length / D;
  v[static_cast<int>(Quantity::Height)] = f.height / D;
  v[static_cast<int>(Quantity::Duration)] = f.duration;
  v[static_cast<int>(Quantity::TakeoffAngle)] = takeoff * degrees_per_radian;
  const bool splashed = f.status == FlightStatus::Landed;  // splash computed Theta_in
  v[static_cast<int>(Quantity::IncidenceAngle)] =
      (splashed ? hop.rebound.incidence : incidence_angle(f.impact_velocity)) * degrees_per_radian;
  v[static_cast<int>(Quantity::CollisionAngle)] = hop.rebound.alpha * degrees_per_radian;
  v[static_cast<int>(Quantity::Velocity)] = f.mean_velocity / u_star;
  v[static_cast<int>(Quantity::HeightCentre)] = f.height / D + 0.5;  // the centre is D/2 above the lowest point
}

// The joint statistics' quantities, in joint_name order.
constexpr std::array<std::pair<Quantity, Quantity>, kJointCount> kJointAxes = {
    {{Quantity::IncidenceAngle, Quantity::TakeoffAngle}, {Quantity::Length, Quantity::Height}}};
constexpr int kIncidenceTakeoff = 0, kLengthHeight = 1;

std::vector<JointHistogram> joint_histograms(const Scene& scene) {
  std::vector<JointHistogram> joint;
  for (const auto& [x, y] : kJointAxes) joint.emplace_back(x, y, scene);
  return joint;
}

// Bins per unit of x on `spec`.
double bin_scale(const HistogramSpec& spec) { return spec.bins / (spec.max - spec.min); }

// The bin of x on `spec` (scale = bin_scale(spec)) as Histogram::fill finds it, or -1 outside [min, max).
std::ptrdiff_t bin_of(const HistogramSpec& spec, double scale, double x) {
  if (!(x >= spec.min && x < spec.max)) return -1;
  const auto bin = static_cast<std::ptrdiff_t>((x - spec.min) * scale);
  return std::min<std::ptrdiff_t>(bin, spec.bins - 1);
}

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
                grain_collisions = 0;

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
    v.insert(v.end(), {reentrainments, stayed_at_rest, hops_flown, steps, rhs_evaluations, grain_collisions});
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
    for (std::uint64_t* c :
         {&t.reentrainments, &t.stayed_at_rest, &t.hops_flown, &t.steps, &t.rhs_evaluations, &t.grain_collisions})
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
};
struct alignas(64) BatchMoments {
  BatchStats s;
  std::vector<HopSample> samples;  // its first RunOptions::samples recorded hops
};
}  // namespace

void record_value(double x, Histogram& histogram, Moments& moments, std::uint64_t& nonfinite) {
  record_value(x, histogram, moments, nonfinite, 1.0 / static_cast<double>(moments.n + 1));
}

void record_value(double x, Histogram& histogram, Moments& moments, std::uint64_t& nonfinite, double r) {
  if (!std::isfinite(x)) {
    ++nonfinite;
    return;
  }
  histogram.fill(x);
  moments.add(x, r);
}

void CoMoments::add(double x, double y) {
  ++n;
  const double dx = x - mean_x, dy = y - mean_y, r = 1.0 / static_cast<double>(n);
  mean_x += dx * r;
  mean_y += dy * r;
  m2x += dx * (x - mean_x);
  m2y += dy * (y - mean_y);
  cxy += dx * (y - mean_y);
}

void CoMoments::merge(const CoMoments& o) {
  if (o.n == 0) return;
  if (n == 0) {
    *this = o;
    return;
  }
  const double na = static_cast<double>(n), nb = static_cast<double>(o.n), total = na + nb;
  const double dx = o.mean_x - mean_x, dy = o.mean_y - mean_y, f = na * nb / total;
  m2x += o.m2x + dx * dx * f;
  m2y += o.m2y + dy * dy * f;
  cxy += o.cxy + dx * dy * f;
  mean_x += dx * nb / total;
  mean_y += dy * nb / total;
  n += o.n;
}

double CoMoments::correlation() const {
  if (n < 2 || !(m2x > 0.0) || !(m2y > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return cxy / std::sqrt(m2x * m2y);
}

JointHistogram::JointHistogram(Quantity qx, Quantity qy, const Scene& scene)
    : x(qx), y(qy), x_spec(histogram_spec(scene, qx)), y_spec(histogram_spec(scene, qy)),
      counts(static_cast<std::size_t>(x_spec.bins) * y_spec.bins, 0), x_scale(bin_scale(x_spec)),
      y_scale(bin_scale(y_spec)) {}

void JointHistogram::fill(double vx, double vy) {
  if (!std::isfinite(vx) || !std::isfinite(vy)) {
    ++nonfinite;
    return;
  }
  const std::ptrdiff_t i = bin_of(x_spec, x_scale, vx), j = bin_of(y_spec, y_scale, vy);
  if (i < 0 || j < 0) {
    ++outside;
    return;
  }
  ++counts[static_cast<std::size_t>(i) * y_spec.bins + static_cast<std::size_t>(j)];
}

void JointHistogram::merge(const JointHistogram& o) {
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] += o.counts[k];
  outside += o.outside;
  nonfinite += o.nonfinite;
}

const char* joint_name(int j) { return j == kIncidenceTakeoff ? "incidence_takeoff" : "length_height"; }

const char* to_string(StartKind k) { return k == StartKind::Rebound ? "rebound" : "entrainment"; }

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Rebound: return "rebound";
    case Outcome::Deposition: return "deposition";
    case Outcome::AboveSurface: return "above_surface";
    case Outcome::Suspended: return "suspended";
    case Outcome::StepFailure: return "step_failure";
    case Outcome::NoTakeoff: return "no_takeoff";
  }
  return "?";
}

Vec2 initial_takeoff_velocity(const Scene& scene) {
  const auto& v = scene.ensemble.takeoff_velocity;
  return Vec2(v[0], v[1]) * scene.flow.shear_velocity;
}

bool grain_collisions_skipped_as_dilute(const Scene& scene) {
  return scene.grain_collisions.mode != GrainCollisionMode::None && !select_forces(scene).grain_collisions;
}

namespace {
// The rest after a deposition; returns the takeoff velocity of the grain's next hop.
Vec2 rest(Hop& hop, const Entrainment& entrainment, FluidPath& fluid, Engine& engine) {
  const Restart restart = entrainment.restart(fluid, engine);
  hop.rest_time = restart.rest_time;
  hop.reentrained = restart.entrained;
  hop.stayed_at_rest = !restart.entrained;
  return restart.velocity;
}
}  // namespace

std::uint64_t follow_grain(const SaltationModel& model, const Vec2& takeoff, std::uint64_t hops, Engine& engine,
                           const std::function<void(const Hop&)>& on_hop, const TrajectoryObserver& observer,
                           int dense_samples, const std::atomic<bool>* cancel) {
  const Entrainment entrainment(model.scene(), model.turbulence());
  return follow_grain(model, entrainment, takeoff, hops, engine, on_hop, observer, dense_samples, cancel);
}

namespace {
// One grain's walk over its hops: follow_grain's loop taken apart, so that the lanes can fly its hops
// (fly_lanes below). land() completes a hop from its flight: the splash, a deposition's rest, the values.
class GrainWalk {
 public:
  GrainWalk(const Scene& scene, const Entrainment& entrainment, const Vec2& takeoff, std::uint64_t hops,
            Engine& engine, FluidPath fluid)
      : scene_(scene), entrainment_(entrainment), engine_(engine), fluid_(std::move(fluid)), v_(takeoff), hops_(hops),
        place_(scene.bed.law.angle_pdf == CollisionAnglePdf::LandingPosition ? random_bed_place(engine)
                                                                                : BedPlace{}) {}
  bool wants_hop() const { return !ended_ && i_ < hops_; }
  const Vec2& takeoff() const { return v_; }
  FluidPath& fluid() { return fluid_; }
  const BedPlace& place() const { return place_; }  // the bed row under the grain
  std::uint64_t hops_flown() const { return i_; }
  void stop() { ended_ = true; }

  Hop land(const Flight& flight) {
    Hop hop;
    hop.index = i_++;
    hop.start = start_;
    hop.flight = flight;
    hop.outcome = outcome_of(hop.flight.status);
    ended_ = hop.outcome != Outcome::Rebound;
    // The previous rebound's Theta_out when this flight started from it (the same atan2), else computed.
    const double takeoff =
        takeoff_angle_ && flight.takeoff_velocity == v_ ? *takeoff_angle_ : takeoff_angle(flight.takeoff_velocity);
    takeoff_angle_.reset();
    if (hop.flight.status == FlightStatus::Landed) {
      hop.rebound = splash(hop.flight.impact_velocity, hop.flight.contact_alpha, scene_.bed.law, engine_);
      start_ = hop.rebound.continues ? StartKind::Rebound : StartKind::Entrainment;
      place_ = hop.rebound.continues ? hop.flight.end : BedPlace{0.5, hop.flight.end.phase};  // a deposit: the plane
      if (hop.rebound.continues) {
        v_ = hop.rebound.velocity;
        takeoff_angle_ = hop.rebound.takeoff_angle;
      } else {
        hop.outcome = Outcome::Deposition;
        if (scene_.bed.on_failure == FailurePolicy::Reentrain && i_ < hops_) v_ = rest(hop, entrainment_, fluid_, engine_);
        ended_ = !hop.reentrained;
      }
    }
    measure(hop, scene_, takeoff);
    return hop;
  }

 private:
  const Scene& scene_;
  const Entrainment& entrainment_;
  Engine& engine_;
  FluidPath fluid_;
  Vec2 v_;
  std::optional<double> takeoff_angle_;  // takeoff_angle(v_) when known
  std::uint64_t hops_, i_ = 0;
  BedPlace place_;
  StartKind start_ = StartKind::Entrainment;
  bool ended_ = false;
};
}  // namespace

std::uint64_t follow_grain(const SaltationModel& model, const Entrainment& entrainment, const Vec2& takeoff,
                           std::uint64_t hops, Engine& engine, const std::function<void(const Hop&)>& on_hop,
                           const TrajectoryObserver& observer, int dense_samples, const std::atomic<bool>* cancel) {
  GrainWalk walk(model.scene(), entrainment, takeoff, hops, engine, model.start_fluid(engine));
  while (walk.wants_hop()) {
    if (cancel && cancel->load(std::memory_order_relaxed)) break;
    on_hop(walk.land(model.fly(walk.takeoff(), engine, walk.fluid(), observer, dense_samples, walk.place())));
  }
  return walk.hops_flown();
}

namespace {
// This process's share of the batches: all of them, or rank r's contiguous block of K.
struct RankShare {
  int rank = 0, ranks = 1;
  std::uint64_t first = 0, last = 0;  // batches [first, last)
  bool fails = false;                 // SALTATION_TEST_FAIL_RANK names this rank

  RankShare(const RunOptions& o, std::uint64_t batches) {
    if (o.split_over_ranks) {
      rank = parallel::rank();
      ranks = parallel::size();
    }
    const parallel::Block mine = parallel::block(batches, rank, ranks);
    first = mine.first;
    last = mine.last;
    const char* fail = std::getenv("SALTATION_TEST_FAIL_RANK");
    fails = fail && std::string(fail) == std::to_string(rank);
  }
};

// A thread beyond this process's batch count would only hold an idle copy of the histograms.
int capped_threads(int requested, const RankShare& share) {
  return static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(requested, 1)),
                                                   std::max<std::uint64_t>(1, share.last - share.first)));
}

constexpr double kMaxHistogramBytes = 1024.0 * 1024.0 * 1024.0;

// One tally per thread, allocated only when they and their sum fit in kMaxHistogramBytes (uint64 bins: each
// quantity's histogram twice, all and rebound, and the joint ones, x bins times y bins); else an
// InputError naming the widest histograms.Q.bins.
std::vector<Tally> thread_tallies(const Scene& scene, int threads) {
  std::array<double, kQuantityCount> bins{};
  for (int q = 0; q < kQuantityCount; ++q) bins[q] = histogram_spec(scene, static_cast<Quantity>(q)).bins;
  double total = 0.0;
  for (double b : bins) total += 2.0 * b;
  for (const auto& [x, y] : kJointAxes) total += bins[static_cast<int>(x)] * bins[static_cast<int>(y)];
  const double bytes = 8.0 * total * (threads + 1);
  if (bytes > kMaxHistogramBytes) {
    const auto widest = std::max_element(bins.begin(), bins.end()) - bins.begin();
    throw InputError(fmt::format("histograms.{}.bins = {}: the histograms of {} thread(s) would take {:.3g} GiB "
                                 "(the joint ones have x bins times y bins), above the limit of 1 GiB; use fewer "
                                 "bins or fewer threads", to_string(static_cast<Quantity>(widest)), bins[widest],
                                 threads, bytes / kMaxHistogramBytes));
  }
  return std::vector<Tally>(static_cast<std::size_t>(threads), Tally(scene));
}

std::vector<SaltationModel> scene_models(const Scene& scene, int count) {
  std::vector<SaltationModel> models;
  for (int t = 0; t < count; ++t) models.emplace_back(scene);
  return models;
}

// The lane runner of integrator.lanes when the scene's flights fit in lanes, else none (the scalar loop).
struct FlightEngine {
  std::unique_ptr<flight::LaneRunner> lanes;
  std::string description;  // "lanes: 8 (avx512)", "scalar (stochastic grain collisions not vectorised)"
};

FlightEngine choose_engine(const flight::FlightSetup& setup) {
  const int requested = setup.scene.integrator.lanes, widest = flight::widest_lanes();
  if (requested == -1) return {nullptr, "scalar (integrator.lanes = -1)"};
  if (requested == 3 || (requested > 4 && requested < 8))
    throw InputError(fmt::format("integrator.lanes = {}: the widths are 1, 2, 4 and 8 (0: the widest, -1: scalar)",
                                 requested));
  if (requested > widest)
    throw InputError(fmt::format("integrator.lanes = {}: this CPU runs at most {} lanes ({})", requested, widest,
                                 flight::lane_isa(widest)));
  const int width = requested == 0 ? widest : requested;
  // Lanes left idle cost as much as busy ones: with few grains (a study of one grain's hops) auto keeps scalar.
  if (requested == 0 && setup.scene.ensemble.grains < 2 * static_cast<std::uint64_t>(width))
    return {nullptr, fmt::format("scalar (fewer than 2 x {} grains)", width)};
  std::string why;
  FlightEngine e{flight::make_lane_runner(setup, width, why), ""};
  e.description = e.lanes ? fmt::format("lanes: {} ({})", width, flight::lane_isa(width)) : "scalar (" + why + ")";
  return e;
}

// One run's batches and what the threads share while flying them.
struct BatchRun {
  const Scene& scene;
  const RunOptions& options;
  std::uint64_t grains, batches, hops_per_grain;
  RankShare share;
  int threads;  // the requested count, at most this process's batches
  Vec2 takeoff;
  std::vector<BatchMoments> moments;
  std::vector<Tally> tallies;          // one per thread
  std::vector<SaltationModel> models;  // one per thread: fly() need not be shareable
  Entrainment entrainment;             // shared: restart() is const and draws from the grain's stream
  flight::FlightSetup setup;           // the lanes' scene constants
  FlightEngine engine;                 // the lanes (runner set) or the scalar loop
  std::atomic<std::uint64_t> next_batch{0};  // the lanes' threads claim batches in order
  std::atomic<std::uint64_t> hops_done{0};
  std::atomic<bool> failed{false};
  std::atomic<bool> peer_failed{false};  // another rank failed (its notice arrived)
  std::exception_ptr error;  // the first exception of any thread, rethrown after the loop

  BatchRun(const Scene& s, const RunOptions& o, int requested_threads)
      : scene(s), options(o), grains(s.ensemble.grains), batches(std::max<std::uint64_t>(1, std::min(grains, kMaxBatches))),
        hops_per_grain(s.ensemble.burn_in + s.ensemble.hops), share(o, batches),
        threads(capped_threads(requested_threads, share)), takeoff(initial_takeoff_velocity(s)), moments(batches),
        tallies(thread_tallies(s, threads)), models(scene_models(s, threads)),
        entrainment(s, models.front().turbulence()), setup(flight::make_flight_setup(s)), engine(choose_engine(setup)),
        next_batch(share.first) {}
  bool stopping() const {
    return failed.load(std::memory_order_relaxed) || peer_failed.load(std::memory_order_relaxed) ||
           (options.cancel && options.cancel->load(std::memory_order_relaxed)) || interrupt_requested();
  }
};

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
  void operator()(const Hop& hop) {
    ++tally.outcomes[static_cast<int>(hop.outcome)];
    tally.reentrainments += hop.reentrained;
    tally.stayed_at_rest += hop.stayed_at_rest;
    if (std::isfinite(hop.rest_time)) batch.s.rest.add(hop.rest_time * per_D_ustar);
    tally.steps += hop.flight.steps;
    tally.rhs_evaluations += hop.flight.rhs_evaluations;
    tally.grain_collisions += hop.flight.grain_collisions;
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
    pending = hop.outcome == Outcome::Rebound;
    pending_incidence = v[static_cast<int>(Quantity::IncidenceAngle)];
    if (batch.samples.size() < max_samples) batch.samples.push_back({grain, hop.index, hop.start, v});
  }
};

// Grains of a batch run in order on one thread, so each batch's moments are deterministic.
void fly_batch(BatchRun& run, std::uint64_t b, std::size_t thread) {
  Tally& tally = run.tallies[thread];
  BatchMoments& moments = run.moments[b];
  const bool reports = run.options.progress && thread == 0;
  const std::uint64_t share_batches = run.share.last - run.share.first;  // progress scaled to the whole run
  const bool polls = thread == 0 && run.share.ranks > 1;  // thread 0 is the one that may call MPI
  for (std::uint64_t g = b * run.grains / run.batches; g < (b + 1) * run.grains / run.batches; ++g) {
    if (polls && parallel::failure_notified()) run.peer_failed.store(true);
    if (run.stopping()) break;
    try {
      if (run.share.fails) throw std::runtime_error("failure injected by SALTATION_TEST_FAIL_RANK");
      Engine engine = make_stream(run.scene.ensemble.seed, g);
      GrainRecorder recorder{tally, moments, run.scene.ensemble.burn_in, run.options.samples, g,
                             run.scene.flow.shear_velocity / run.scene.sediment.diameter};
      const auto on_hop = [&](const Hop& hop) { recorder(hop); };
      tally.hops_flown += follow_grain(run.models[thread], run.entrainment, run.takeoff, run.hops_per_grain, engine,
                                       on_hop, {}, 0, run.options.cancel);
    } catch (const Interrupted&) {
      // A signal within a hop (the flight loop checks between steps): an interruption, not a failure of this
      // rank; stop_if_failed reports it on every rank.
    } catch (...) {
#pragma omp critical(saltation_ensemble_error)
      if (!run.error) run.error = std::current_exception();
      run.failed.store(true);
    }
    const std::uint64_t done = run.hops_done.fetch_add(run.hops_per_grain) + run.hops_per_grain;
    if (reports) run.options.progress->update(done * run.batches / share_batches);
  }
}

// One thread's work in lanes: the grains of the batches it claims, in order, W at a time. A grain's hops wait
// until every earlier grain of its batch is recorded, and are then recorded as fly_batch would record them:
// the batch moments, so every result, do not depend on the width or on the threads. The batch's next grain
// records as it flies, so only grains ahead of it are held (a one-grain batch holds none).
class LaneBatches final : public flight::LaneFeeder {
 public:
  LaneBatches(BatchRun& run, std::size_t thread) : run_(run), thread_(thread) {}

  bool next(int lane, flight::FlightJob& job) override {
    Grain& g = grains_[lane];
    for (;;) {
      if (g.walk && g.walk->wants_hop() && !run_.stopping()) {
        job = {g.walk->takeoff(), &g.engine, &g.walk->fluid()};
        if (takes_off(job.takeoff)) return true;
        done(lane, no_takeoff(job.takeoff));
        continue;
      }
      if (g.walk) finish_grain(g);
      if (!start_grain(g)) return false;
    }
  }
  void done(int lane, const Flight& flight) override {
    Grain& g = grains_[lane];
    g.hops.push_back(g.walk->land(flight));
    if (g.index == batches_.at(g.batch).next_record) record_held(g);
  }

 private:
  struct Grain {
    std::uint64_t index = 0, batch = 0;
    Engine engine;
    std::optional<GrainWalk> walk;
    std::vector<Hop> hops;                  // flown, not yet recorded
    std::optional<GrainRecorder> recorder;  // once every earlier grain of its batch is recorded
  };
  struct Batch {
    std::uint64_t next_grain, end, next_record;
    std::map<std::uint64_t, std::vector<Hop>> waiting;  // finished grains after next_record
  };

  // The next grain of the current batch, or of the next batch no thread has claimed; false when none is left.
  bool start_grain(Grain& g) {
    g.walk.reset();
    if (current_ == batches_.end() || current_->second.next_grain == current_->second.end) {
      const std::uint64_t b = run_.next_batch.fetch_add(1);
      if (b >= run_.share.last) return false;
      current_ = batches_.emplace(b, Batch{first_grain(b), first_grain(b + 1), first_grain(b), {}}).first;
    }
    if (thread_ == 0 && run_.share.ranks > 1 && parallel::failure_notified()) run_.peer_failed.store(true);
    if (run_.stopping()) return false;
    if (run_.share.fails) throw std::runtime_error("failure injected by SALTATION_TEST_FAIL_RANK");
    g.batch = current_->first;
    g.index = current_->second.next_grain++;
    g.engine = make_stream(run_.scene.ensemble.seed, g.index);
    g.hops.clear();
    g.walk.emplace(run_.scene, run_.entrainment, run_.takeoff, run_.hops_per_grain, g.engine,
                   run_.models[thread_].start_fluid(g.engine));
    return true;
  }
  std::uint64_t first_grain(std::uint64_t b) const { return b * run_.grains / run_.batches; }

  GrainRecorder recorder_for(std::uint64_t batch, std::uint64_t grain) {
    return {run_.tallies[thread_], run_.moments[batch], run_.scene.ensemble.burn_in, run_.options.samples, grain,
            run_.scene.flow.shear_velocity / run_.scene.sediment.diameter};
  }
  void record_held(Grain& g) {
    if (!g.recorder) g.recorder.emplace(recorder_for(g.batch, g.index));
    for (const Hop& hop : g.hops) (*g.recorder)(hop);
    g.hops.clear();
  }
  void grain_recorded(Batch& batch) {
    ++batch.next_record;
    const std::uint64_t done = run_.hops_done.fetch_add(run_.hops_per_grain) + run_.hops_per_grain;
    if (run_.options.progress && thread_ == 0)
      run_.options.progress->update(done * run_.batches / (run_.share.last - run_.share.first));
  }

  // Ends a grain: recorded now if it is its batch's next, else held; then the held grains next in order.
  void finish_grain(Grain& g) {
    run_.tallies[thread_].hops_flown += g.walk->hops_flown();
    g.walk.reset();
    const auto it = batches_.find(g.batch);
    Batch& batch = it->second;
    if (g.index == batch.next_record) {
      record_held(g);
      grain_recorded(batch);
    } else {
      batch.waiting.emplace(g.index, std::move(g.hops));
    }
    g.recorder.reset();
    for (auto w = batch.waiting.begin(); w != batch.waiting.end() && w->first == batch.next_record;
         w = batch.waiting.erase(w)) {
      GrainRecorder recorder = recorder_for(it->first, w->first);
      for (const Hop& hop : w->second) recorder(hop);
      grain_recorded(batch);
    }
    if (batch.next_record == batch.end && it != current_) batches_.erase(it);
  }

  BatchRun& run_;
  std::size_t thread_;
  std::array<Grain, 8> grains_{};  // one per lane
  std::map<std::uint64_t, Batch> batches_;
  std::map<std::uint64_t, Batch>::iterator current_ = batches_.end();
};

void fly_lanes(BatchRun& run, std::size_t thread) {
  try {
    LaneBatches feeder(run, thread);
    run.engine.lanes->fly(run.setup, feeder);
  } catch (...) {
#pragma omp critical(saltation_ensemble_error)
    if (!run.error) run.error = std::current_exception();
    run.failed.store(true);
  }
}

void fly_batches(BatchRun& run, int threads) {
#pragma omp parallel num_threads(threads)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    if (run.engine.lanes) {
      fly_lanes(run, thread);
    } else {
#pragma omp for schedule(dynamic, 1)
      for (std::uint64_t b = run.share.first; b < run.share.last; ++b) fly_batch(run, b, thread);
    }
  }
}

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

// Total length / total duration over the batches, in u*, with the ratio estimator's standard error
// sqrt(B/(B-1) sum_b (L_b - R T_b)^2) / T over the B batches with hops (as batch_means_stderr).
RatioStat velocity_flux(const BatchRun& run) {
  double length = 0.0, duration = 0.0, filled = 0.0;
  for (const auto& bm : run.moments) {
    length += bm.s.length_sum;
    duration += bm.s.duration_sum;
    filled += bm.s.duration_sum > 0.0;
  }
  const double to_u_star = run.scene.sediment.diameter / run.scene.flow.shear_velocity;
  const double ratio = length / duration;  // D/s
  double squares = 0.0;
  for (const auto& bm : run.moments)
    if (bm.s.duration_sum > 0.0) squares += std::pow(bm.s.length_sum - ratio * bm.s.duration_sum, 2);
  const double stderr_of_ratio = filled < 2.0 ? std::numeric_limits<double>::quiet_NaN()
                                              : std::sqrt(filled / (filled - 1.0) * squares) / duration;
  return {ratio * to_u_star, stderr_of_ratio * to_u_star};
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
}  // namespace

EnsembleResult run_ensemble(const Scene& given, const RunOptions& options) {
  if (!(given.flow.shear_velocity > 0.0))
    throw InputError("flow.shear_velocity must be > 0 for an ensemble run (takeoff velocities are in u*)");
  const Scene scene = resolve_auto_histograms(given);
  BatchRun run(scene, options, options.threads > 0 ? options.threads : omp_get_max_threads());
  const auto start = std::chrono::steady_clock::now();
  fly_batches(run, run.threads);
  if (run.error && run.share.ranks > 1) parallel::notify_failure();
  if (options.progress) options.progress->finish();
  stop_if_failed(run);
  const Tally total = total_tally(run);
  std::vector<HopSample> samples = gather_moments(run);
  EnsembleResult r = collect(run, total);
  r.samples = std::move(samples);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string flight_engine(const Scene& scene) { return choose_engine(flight::make_flight_setup(scene)).description; }

std::vector<Hop> trace_grain(const Scene& scene, const Vec2& takeoff, std::uint64_t hops, int dense_samples,
                             std::uint64_t grain, const TrajectorySink& sink) {
  const SaltationModel model(scene);
  Engine engine = make_stream(scene.ensemble.seed, grain);
  std::vector<Hop> flown;
  double t0 = 0.0, x0 = 0.0;
  const TrajectoryObserver observer = [&](const TrajectorySample& s) {
    TrajectoryPoint p{flown.size(), s};
    p.sample.t += t0;
    p.sample.position.x() += x0;
    sink(p);
  };
  follow_grain(
      model, takeoff, hops, engine,
      [&](const Hop& hop) {
        flown.push_back(hop);
        t0 += hop.flight.duration;
        x0 += hop.flight.length;
      },
      observer, dense_samples);
  return flown;
}

Trajectory trace_grain(const Scene& scene, const Vec2& takeoff, std::uint64_t hops, int dense_samples,
                       std::uint64_t grain) {
  Trajectory trajectory;
  trajectory.hops = trace_grain(scene, takeoff, hops, dense_samples, grain,
                                [&](const TrajectoryPoint& p) { trajectory.points.push_back(p); });
  return trajectory;
}

}  // namespace saltation
