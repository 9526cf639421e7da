#include "saltation/ensemble/ensemble.hpp"

#include <omp.h>

#include <chrono>
#include <utility>

#include "grain_walk.hpp"
#include "reduce.hpp"
#include "saltation/config/derived.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/ensemble/parallel.hpp"
#include "saltation/ensemble/pilot.hpp"
#include "saltation/flight/forces.hpp"

namespace saltation {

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

EnsembleResult run_ensemble(const Scene& given, const RunOptions& options) {
  if (!(given.flow.shear_velocity > 0.0))
    throw InputError("flow.shear_velocity must be > 0 for an ensemble run (takeoff velocities are in u*)");
  const Scene scene = resolve_auto_histograms(given);
  detail::BatchRun run(scene, options, options.threads > 0 ? options.threads : omp_get_max_threads());
  const auto start = std::chrono::steady_clock::now();
  detail::fly_batches(run, run.threads);
  if (run.error && run.share.ranks > 1) parallel::notify_failure();
  if (options.progress) options.progress->finish();
  detail::stop_if_failed(run);
  const detail::Tally total = detail::total_tally(run);
  std::vector<HopSample> samples = detail::gather_moments(run);
  EnsembleResult r = detail::collect(run, total);
  r.samples = std::move(samples);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string flight_engine(const Scene& scene) {
  return detail::choose_engine(flight::make_flight_setup(scene)).description;
}

std::vector<Hop> trace_grain(const Scene& scene, const Vec2& takeoff, std::uint64_t hops, int dense_samples,
                             std::uint64_t grain, const TrajectorySink& sink) {
  const SaltationModel model(scene);
  const Entrainment entrainment(scene, model.turbulence());
  Engine engine = make_stream(scene.ensemble.seed, grain);
  detail::GrainWalk walk(scene, entrainment, takeoff, hops, engine, model.start_fluid(engine), model.bed_level());
  std::vector<Hop> flown;
  std::vector<TrajectoryPoint> flight;  // the points of the flight in the air, sunk once it has landed
  double t0 = 0.0, x0 = 0.0;
  std::uint64_t next = 0;  // the index of the hop in the air
  const TrajectoryObserver observer = [&](const TrajectorySample& s) {
    TrajectoryPoint p{next, s};
    p.sample.t += t0;
    p.sample.position.x() += x0;
    flight.push_back(p);
  };
  // A flight that was no hop (a rock) belongs to the bed phase of the hop before it.
  const auto landed = [&](const Flight& f) {
    const std::uint64_t hop = walk.hops_flown() > next ? next : next - 1;
    for (TrajectoryPoint& p : flight) sink({hop, p.sample});
    flight.clear();
    next = walk.hops_flown();
    t0 += f.duration;
    x0 += f.length;
  };
  detail::fly_walk(walk, model, engine, [&](const Hop& hop) { flown.push_back(hop); }, observer, dense_samples,
                   nullptr, landed);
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
