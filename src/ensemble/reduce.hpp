#pragma once
// The reduction after the parallel loop (docs/architecture.md, "Ensemble"): the threads' and ranks' integer
// tallies summed (exact in any order), the batches' moments merged in batch order, and the result collected.
#include <vector>

#include "schedule.hpp"

namespace saltation::detail {

// Rethrows a failure or the interruption; with several ranks, every rank throws the lowest failed rank's error.
void stop_if_failed(const BatchRun& run);
// The threads' tallies merged; with several ranks, summed over the ranks.
Tally total_tally(const BatchRun& run);
// With several ranks, every rank's batch moments gathered in batch order; returns the first samples.
std::vector<HopSample> gather_moments(BatchRun& run);
// Merges the tallies and the batches' moments, in a fixed order.
EnsembleResult collect(const BatchRun& run, const Tally& total);

}  // namespace saltation::detail
