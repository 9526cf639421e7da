#pragma once
#include "saltation/flight/terms/term.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// The rule for the "grain collisions" line (both modes; the stochastic one is an event, events.hpp).
struct GrainCollisions {
  static constexpr const char* name = "grain collisions";
  static void select(const Scene& scene, ForceSelection& selection);
};

// Eq 16: the mean force of grain collisions, linear in v_y (docs/flight.md).
struct MeanCollisionForce : Memoryless {
  static constexpr const char* name = "grain collisions";
  static bool active(const FlightSetup& m) {
    return m.selection.grain_collisions && m.scene.grain_collisions.mode == GrainCollisionMode::MeanForce;
  }

  Vec2 per_velocity;
  explicit MeanCollisionForce(const Params& p) : per_velocity(p.mean_force) {}
  template <class P, class T>
  [[gnu::always_inline]] void add(const P& p, T& ax, T& ay) const {
    ax += per_velocity.x() * p.v;
    ay += per_velocity.y() * p.v;
  }
};

SALTATION_ISA_END
}  // namespace saltation::flight
