#pragma once
// The one scheduler of a run (docs/architecture.md, "Ensemble"): this rank's batches, claimed by the threads in
// order, their grains flown W at a time by the engine's runner; a grain's hops are recorded once every earlier
// grain of its batch is, so every result is independent of the width, the threads and the ranks.
#include <atomic>
#include <cstdlib>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "recording.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/ensemble/parallel.hpp"
#include "saltation/flight/runner.hpp"

namespace saltation::detail {

constexpr std::uint64_t kMaxBatches = 64;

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
inline int capped_threads(int requested, const RankShare& share) {
  return static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(requested, 1)),
                                                   std::max<std::uint64_t>(1, share.last - share.first)));
}

// The engine's runner at the width of integrator.lanes (0: the widest the CPU has, narrower for few grains).
struct FlightEngine {
  std::unique_ptr<flight::LaneRunner> lanes;
  std::string description;  // "lanes: 8 (avx512)", with ", composed terms" for the runtime-composed right-hand side
};
FlightEngine choose_engine(const flight::FlightSetup& setup);

// One run's batches and what the threads share while flying them.
struct BatchRun {
  const Scene& scene;
  const RunOptions& options;
  std::uint64_t grains, batches, hops_per_grain;
  RankShare share;
  int threads;  // the requested count, at most this process's batches
  Vec2 takeoff;
  std::vector<BatchMoments> moments;
  std::vector<Tally> tallies;  // one per thread
  SaltationModel model;        // the fluid paths' start (start_fluid is const)
  Entrainment entrainment;     // shared: restart() is const and draws from the grain's stream
  flight::FlightSetup setup;   // the engine's scene constants
  FlightEngine engine;         // the runner of the chosen width
  std::atomic<std::uint64_t> next_batch{0};  // the threads claim batches in order
  std::atomic<std::uint64_t> hops_done{0};
  std::atomic<bool> failed{false};
  std::atomic<bool> peer_failed{false};  // another rank failed (its notice arrived)
  std::exception_ptr error;  // the first exception of any thread, rethrown after the loop

  BatchRun(const Scene& s, const RunOptions& o, int requested_threads)
      : scene(s), options(o), grains(s.ensemble.grains), batches(std::max<std::uint64_t>(1, std::min(grains, kMaxBatches))),
        hops_per_grain(s.ensemble.burn_in + s.ensemble.hops), share(o, batches),
        threads(capped_threads(requested_threads, share)), takeoff(initial_takeoff_velocity(s)), moments(batches),
        tallies(thread_tallies(s, threads)), model(s), entrainment(s, model.turbulence()),
        setup(flight::make_flight_setup(s)), engine(choose_engine(setup)), next_batch(share.first) {}
  bool stopping() const {
    return failed.load(std::memory_order_relaxed) || peer_failed.load(std::memory_order_relaxed) ||
           (options.cancel && options.cancel->load(std::memory_order_relaxed)) || interrupt_requested();
  }
};

// Flies every batch of this rank on `threads` threads.
void fly_batches(BatchRun& run, int threads);

}  // namespace saltation::detail
