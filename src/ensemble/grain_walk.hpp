#pragma once
// A grain's walk over its hops on the bed (docs/model.md, "Bed"): takeoff, flight, splash or deposition and rest.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "saltation/ensemble/ensemble.hpp"
#include "saltation/ensemble/entrainment.hpp"
#include "saltation/ensemble/rolling.hpp"

namespace saltation::detail {

// The place of a grain's first takeoff: a landing-position grain over a random phase of the regular row; on the
// random bed, on the crest of the sphere highest_near(0) of a bed drawn for the grain.
BedPlace initial_place(const BedLaw& bed, Engine& engine);

// The random bed's sphere reached from sphere k by climbing to the higher neighbour until neither is higher: its
// crest lies outside every other contact circle (spheres two apart are more than D apart), so any upward takeoff
// from it leaves the bed.
std::int64_t highest_near(const BedGeometry& g, std::uint64_t key, std::int64_t k);

// One grain's walk over its hops, taken apart so that the engine's lanes can fly them (schedule.cpp): the next
// takeoff, then land() with the flight.
class GrainWalk {
 public:
  // bed_level: SaltationModel::bed_level, for the heights above the mean bed.
  GrainWalk(const Scene& scene, const Entrainment& entrainment, const Vec2& takeoff, std::uint64_t hops,
            Engine& engine, FluidPath fluid, double bed_level)
      : scene_(scene), entrainment_(entrainment), engine_(engine), fluid_(std::move(fluid)), v_(takeoff), hops_(hops),
        bed_level_(bed_level),
        place_(initial_place(scene.bed.law, engine)), spheres_(scene.bed.law.geometry, place_.key) {}
  bool wants_hop() const { return !ended_ && i_ < hops_; }
  const Vec2& takeoff() const { return v_; }
  FluidPath& fluid() { return fluid_; }
  const BedPlace& place() const { return place_; }  // the bed row under the grain
  const BedSphereCache& spheres() const { return spheres_; }  // the random bed's spheres, drawn once while near
  std::uint64_t hops_flown() const { return i_; }
  void stop() { ended_ = true; }

  // Completes a hop from its flight (the splash, a deposition's rest, the values) and appends to `completed` the
  // hops whose bed phase is over. A deposition that lifts off from a pocket of the random bed is held until the
  // next flight: one that falls back into the pocket it left is no hop but part of that bed phase (rock).
  void land(const Flight& flight, std::vector<Hop>& completed);
  // Appends the held hop, if any: after the last flight.
  void finish(std::vector<Hop>& completed);

 private:
  // The splash of a landed flight; sets place_ to where the next hop starts (the rebound's contact point, or the
  // plane or pocket of a deposit).
  Rebound splash_landed(const Flight& flight);
  // Whether the deposition `hop` at `site` ends a flight that left that same pocket (the held hop's lift-off).
  bool rocks_back(const Hop& hop, const PocketSite& site) const;
  // The flight of `hop`, a lift-off that fell back into its pocket, and the bed phase from `settled` after it,
  // added to the held hop's bed phase.
  void rock(const Hop& hop, const ArcState& settled);
  void release(std::vector<Hop>& completed);

  const Scene& scene_;
  const Entrainment& entrainment_;
  Engine& engine_;
  FluidPath fluid_;
  Vec2 v_;
  std::optional<double> takeoff_angle_;  // takeoff_angle(v_) when known
  std::uint64_t hops_, i_ = 0;
  double bed_level_;
  BedPlace place_;
  BedSphereCache spheres_;
  StartKind start_ = StartKind::Entrainment;
  bool ended_ = false;
  std::optional<Hop> held_;                // the last deposition, while a rock may still add to its bed phase
  std::optional<PocketSite> lifted_from_;  // the pocket of the last lift-off (random bed, moment-balance)
};

// Flies `walk`'s flights until it wants no hop more (or `cancel` is set, between hops), handing each flight, once
// the walk has landed it, to after_landing (when given) and the completed hops to on_hop; returns the hops flown.
std::uint64_t fly_walk(GrainWalk& walk, const SaltationModel& model, Engine& engine,
                       const std::function<void(const Hop&)>& on_hop, const TrajectoryObserver& observer,
                       int dense_samples, const std::atomic<bool>* cancel,
                       const std::function<void(const Flight&)>& after_landing = {});

}  // namespace saltation::detail
