#pragma once
// Force sub-models of eq 14 and the grain properties derived from them (docs/model.md).
#include "saltation/scene.hpp"

namespace saltation {

// Drag coefficient C_D(Re) of the chosen law (Re = |u_r| D / nu > 0).
double drag_coefficient(DragLaw law, double reynolds);

// Terminal settling velocity in still fluid: the root of submerged weight = drag, m/s.
double settling_velocity(const Scene& scene);

// Particle momentum response time t_r (docs/model.md), s.
double response_time(const Scene& scene);

}  // namespace saltation
