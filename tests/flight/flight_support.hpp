#pragma once
// Flights on the engine from a test (flight/engine.hpp): a feeder of given jobs, one flight on a runner or on a
// custom system, and a system built from its terms' parameters.
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "saltation/flight/engine.hpp"
#include "saltation/flight/runner.hpp"
#include "saltation/flight/system.hpp"

namespace saltation::testing {

// Hands out the jobs in order to whichever lane asks; keeps each job's flight at the job's index.
class Jobs final : public flight::LaneFeeder {
 public:
  explicit Jobs(std::vector<flight::FlightJob> jobs) : jobs_(std::move(jobs)), flights_(jobs_.size()) {}
  bool next(int lane, flight::FlightJob& job) override {
    if (next_ == jobs_.size()) return false;
    job_of_lane_[lane] = next_;
    job = jobs_[next_++];
    return true;
  }
  void done(int lane, const Flight& flight) override { flights_[job_of_lane_[lane]] = flight; }
  const std::vector<Flight>& flights() const { return flights_; }

 private:
  std::vector<flight::FlightJob> jobs_;
  std::vector<Flight> flights_;
  std::array<std::size_t, 8> job_of_lane_{};
  std::size_t next_ = 0;
};

inline Flight fly(const flight::LaneRunner& runner, const flight::FlightSetup& m, const flight::FlightJob& job) {
  Jobs one({job});
  runner.fly(m, one);
  return one.flights()[0];
}

// The flight on the engine of width 1 with Dormand-Prince, for a system of the test's own.
template <class Sys>
Flight fly(const flight::FlightSetup& m, const Sys& sys, const flight::FlightJob& job) {
  Jobs one({job});
  flight::Flights<DormandPrince<Sys::N, 1, 4>, Sys>(m, sys).run(one);
  return one.flights()[0];
}

// System<Flow, Terms...> with every term built from p.
template <class Sys>
struct SystemOf;
template <class FlowT, class... Terms>
struct SystemOf<flight::System<FlowT, Terms...>> {
  static flight::System<FlowT, Terms...> make(const FlowT& flow, const flight::Params& p) {
    return flight::System<FlowT, Terms...>(flow, p, Terms(p)...);
  }
};
template <class Sys>
Sys make_system(const typename Sys::Flow& flow, const flight::Params& p) {
  return SystemOf<Sys>::make(flow, p);
}

}  // namespace saltation::testing
