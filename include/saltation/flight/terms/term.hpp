#pragma once
// What every term of eq 14 is made of (docs/flight.md, "Sub-models"). A term is a small type with
//   name                        its line in `saltation check` (ForceTerm::name)
//   select(scene, selection)    the rule that switches it on, with its reason (src/flight/forces.cpp)
//   active(setup)               whether the scene's right-hand side contains it (runtime, once per scene)
//   fits<Flow>                  false where it vanishes identically for that flow profile (not instantiated)
//   Term(params), add(p, ax, ay)  its contribution per unit rho V, scaled, added to (ax, ay)
// and, for a term with history, derivatives() (which may also finish dv/dt), reset(j, point) and started(j, point, d)
// (lane j restarted, with the right-hand side d there) and after_steps(accepted, ur_at, t0, t1).
#include <cstddef>

#include "saltation/numerics/isa.hpp"
#include "saltation/flight/setup.hpp"
#include "saltation/flight/turbulent_flow.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// The grain at one evaluation of the right-hand side, scaled; V is double, or Lane<W> for W grains at once.
template <class FlowT, class V = double>
struct Point {
  const FlowT& flow;
  const V* x;   // the full state: x, y, u, v, then history states
  V y, u, v;
  V urx, ury;   // relative velocity u_f - v_p: the fluid at the centre (with the fluctuation seen) minus the grain
  V dufx = 0.0, dufy = 0.0;  // d u_f/dt along the particle path: v dU/dy + the fluctuation's rate (Basset)
  V afx = 0.0, afy = 0.0;    // Du_f/Dt along the fluid path (Auton): 0 in the steady mean flow
  V u_prime = 0.0;           // streamwise fluctuation u' at the centre (turbulent flows; the lift rescales it)
  V t = 0.0;                 // time (a history term's stages measure it from its last step)
};

// A term with no history states and no flow restriction.
struct Memoryless {
  static constexpr std::size_t extra_states = 0;
  static constexpr bool has_history = false;
  static constexpr bool needs_fluid_acceleration = false;
  static constexpr bool has_sample_jump = false;  // a part that jumps at a fluid sample (sample_jump)
  static constexpr bool composed = false;          // several terms composed at run time (compose.hpp)
  template <class FlowT>
  static constexpr bool fits = true;
  template <class P, class V>
  [[gnu::always_inline]] void derivatives(const P&, V*) const {}
  bool sample_jumps() const { return false; }
  template <class P, class V>
  void sample_jump(const P&, V&, V&) const {}
};

// A slot of the right-hand side that holds at most one of T... (the first active one), or always T.
template <class... T>
struct Alternatives {};
template <class T>
struct Always {};
template <class... T>
struct TermList {};

SALTATION_ISA_END
}  // namespace saltation::flight
