#pragma once
// The flight engine's interface (docs/flight.md, "Engine"): flights handed to W lanes at once by a feeder, at any
// width 1, 2, 4 or 8; width 1 is the scalar engine, and every width gives the same bits. The engine itself
// (flight/engine.hpp) is compiled once per width and stepper, each unit for its instruction set.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "saltation/flight/model.hpp"
#include "saltation/flight/setup.hpp"
#include "saltation/physics/bed_row.hpp"

namespace saltation::flight {

// A flight for a lane: the takeoff (m/s, takes_off() holds), the grain's stream, its fluid path (turbulent flows:
// carried in and left at the hop's end), its place on the bed (landing-position), its random bed's spheres and an
// optional observer of the trajectory with `dense_samples` samples per step.
struct FlightJob {
  Vec2 takeoff{0.0, 0.0};
  Engine* engine = nullptr;
  FluidPath* fluid = nullptr;
  BedPlace place{};
  const TrajectoryObserver* observer = nullptr;
  int dense_samples = 0;
  const BedSphereCache* spheres = nullptr;  // the grain's random-bed spheres, kept over its hops (none: per flight)
};

// The right-hand side's terms, in summation order (a fixed array: the engine's units instantiate no container code
// outside their instruction-set namespace, docs/architecture.md).
struct TermNames {
  std::array<const char*, 8> names{};
  int count = 0;
  void add(const char* name) { names.at(static_cast<std::size_t>(count++)) = name; }
};

// Hands out flights to lanes and takes them back (implemented by the ensemble).
class LaneFeeder {
 public:
  virtual ~LaneFeeder() = default;
  // The next flight for `lane`; false: no more work for it.
  virtual bool next(int lane, FlightJob& job) = 0;
  virtual void done(int lane, const Flight& flight) = 0;
};

// Flies the feeder's flights W at a time; built once per scene, shareable between threads.
struct LaneRunner {
  virtual ~LaneRunner() = default;
  virtual void fly(const FlightSetup& m, LaneFeeder& feeder) const = 0;
  virtual int width() const = 0;
  virtual TermNames terms() const = 0;
  virtual bool specialised() const = 0;                // a compiled term set, not the runtime-composed one
};

// The widest width this CPU runs (8 with AVX-512F/DQ, 4 with AVX2 and FMA, 2 with SSE2), and its name.
int widest_lanes();
const char* lane_isa(int width);  // "avx512", "avx2", "sse2", "scalar"

// The runner of `width` (1, 2, 4 or 8; the CPU must support it) for the scene.
std::unique_ptr<LaneRunner> make_lane_runner(const FlightSetup& m, int width);

// The per-width, per-stepper builders, each in its own translation unit compiled for its instruction set.
#define SALTATION_DECLARE_RUNNERS(W)                                                  \
  std::unique_ptr<LaneRunner> make_runner_dormand_prince_##W(const FlightSetup& m); \
  std::unique_ptr<LaneRunner> make_runner_tsitouras_##W(const FlightSetup& m);      \
  std::unique_ptr<LaneRunner> make_runner_verner_##W(const FlightSetup& m);
SALTATION_DECLARE_RUNNERS(1)
SALTATION_DECLARE_RUNNERS(2)
SALTATION_DECLARE_RUNNERS(4)
SALTATION_DECLARE_RUNNERS(8)
#undef SALTATION_DECLARE_RUNNERS

}  // namespace saltation::flight
