#pragma once
// Force sub-models of eq 14 and the grain properties derived from them (docs/flight.md).
#include <string>
#include <vector>

#include "saltation/collision.hpp"
#include "saltation/scene.hpp"

namespace saltation {

// Drag coefficient C_D(Re) of the chosen law (Re = |u_r| D / nu > 0).
double drag_coefficient(DragLaw law, double reynolds);

// Terminal settling velocity in still fluid: the root of submerged weight = drag, m/s
// (+infinity when drag is off).
double settling_velocity(const Scene& scene);

// Particle momentum response time t_r (docs/flight.md), s: the e-folding time of the
// linearised drag at the settling Reynolds number, with the added mass; +infinity when drag is off.
double response_time(const Scene& scene);

// Mean free time of eq 2 for the scene's concentration and relative speed (u* when unset), s.
double scene_mean_free_time(const Scene& scene);

// Estimate of |F_Basset| / |F_drag| for relative motion changing on the time scale t_r
// (docs/flight.md); `forces.basset = auto` includes the Basset force when it exceeds this threshold.
double basset_drag_ratio(const Scene& scene);
constexpr double basset_auto_threshold = 0.1;

// One term of eq 14 and whether the scene's right-hand side contains it.
struct ForceTerm {
  std::string name;
  bool active;
  std::string reason;
};

// The single source of truth for which terms the model integrates.
struct ForceSelection {
  bool drag = false;
  bool lift = false;
  bool added_mass = false;
  bool basset = false;
  bool grain_collisions = false;  // mean-force or stochastic, outside the dilute regime
  CollisionRegime regime = CollisionRegime::Dilute;
  std::vector<ForceTerm> terms;   // in eq 14 order, Magnus included (always off)
};
ForceSelection select_forces(const Scene& scene);
std::vector<ForceTerm> force_terms(const Scene& scene);

}  // namespace saltation
