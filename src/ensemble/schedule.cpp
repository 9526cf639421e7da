#include "schedule.hpp"

#include <omp.h>

#include <map>
#include <optional>

#include <fmt/format.h>

#include "grain_walk.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/core/progress.hpp"
#include "saltation/ensemble/parallel.hpp"

namespace saltation::detail {

FlightEngine choose_engine(const flight::FlightSetup& setup) {
  const int requested = setup.scene.integrator.lanes;
  int width = requested == 0 ? flight::widest_lanes() : requested;
  // Lanes left idle cost as much as busy ones: with few grains (a study of one grain's hops) auto goes narrower.
  if (requested == 0)
    while (width > 1 && setup.scene.ensemble.grains < 2 * static_cast<std::uint64_t>(width)) width /= 2;
  FlightEngine e{flight::make_lane_runner(setup, width), ""};
  e.description = fmt::format("lanes: {} ({}){}", width, flight::lane_isa(width),
                              e.lanes->specialised() ? "" : ", composed terms");
  return e;
}

namespace {
// One thread's work: the grains of the batches it claims, in order, W at a time. A grain's hops wait until every
// earlier grain of its batch is recorded, and are then recorded in grain order: the batch moments, so every
// result, do not depend on the width or on the threads. The batch's next grain records as it flies, so only
// grains ahead of it are held (a one-grain batch holds none).
class LaneBatches final : public flight::LaneFeeder {
 public:
  LaneBatches(BatchRun& run, std::size_t thread) : run_(run), thread_(thread) {}

  bool next(int lane, flight::FlightJob& job) override {
    Grain& g = grains_[lane];
    for (;;) {
      if (g.walk && g.walk->wants_hop() && !run_.stopping()) {
        job = {g.walk->takeoff(), &g.engine, &g.walk->fluid(), g.walk->place()};
        job.spheres = &g.walk->spheres();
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
    g.walk->land(flight, g.hops);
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
                   run_.model.start_fluid(g.engine), run_.model.bed_level());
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
    g.walk->finish(g.hops);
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
  } catch (const Interrupted&) {
    // A signal within a hop (the engine checks between steps): an interruption, not a failure of this rank;
    // stop_if_failed reports it on every rank.
  } catch (...) {
#pragma omp critical(saltation_ensemble_error)
    if (!run.error) run.error = std::current_exception();
    run.failed.store(true);
  }
}
}  // namespace

void fly_batches(BatchRun& run, int threads) {
#pragma omp parallel num_threads(threads)
  fly_lanes(run, static_cast<std::size_t>(omp_get_thread_num()));
}

}  // namespace saltation::detail
