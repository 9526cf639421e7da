#pragma once
// What a fluid sample changes at the start of a step (flight/engine.hpp): the right-hand side's first stage, and
// the history terms' du_r/dt there (docs/flight.md, "Turbulence").
#include <array>
#include <tuple>
#include <type_traits>

#include "saltation/flight/system.hpp"
#include "saltation/flight/turbulent_flow.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// A history term's part of the jump at a fluid sample, which falls at the start of a step (after_fluid_sample),
// and its du_r/dt's jump there (restart_history_rates).
template <class T>
void add_rate_jump(const T& term, const std::array<double, 2>& jump, double* dx) {
  if constexpr (T::has_history) term.add_rate_jump(jump[0], jump[1], dx);
}
template <class T>
void restart_rate(T& term, int lane, double dax, double day) {
  if constexpr (T::has_history) term.restart_rate(lane, dax, day);
}
// The terms' part that jumps with the path's rate (the added mass's Du_f/Dt), added to (ax, ay).
template <class T, class P>
void add_sample_jump(const T& term, const P& p, double& ax, double& ay, bool& any) {
  if constexpr (T::has_sample_jump)
    if (term.sample_jumps()) {
      term.sample_jump(p, ax, ay);
      any = true;
    }
}

// The right-hand side just after a fluid sample at (x, t) from dx, the one just before (the FSAL stage), the
// profiles l at x[1] (FluidPath::next's) and the path's rates before and after: the fluctuation seen is continuous
// at the sample, its rate enters only the added-mass term's Du_f/Dt and a history term's du_f/dt along the
// particle path, both linearly, so dx changes by those terms' change alone, without an evaluation
// (tests/flight/test_turbulent_lanes.cpp compares it with one).
template <class Sys>
void after_fluid_sample(const Sys& sys, const typename Sys::State& x, double t,
                        const OpenChannelTurbulence::Local& l, const FluidSample& before, const FluidSample& after,
                        typename Sys::State& dx) {
  if constexpr (Sys::has_sample_jump || Sys::has_history) {
    const auto jump = fluctuation_rate_jump(l, {after.w - before.w, after.c - before.c});
    if constexpr (Sys::has_sample_jump) {
      const Point<TurbulentFlow> p{sys.flow, x.data(), x[1], x[2], x[3], 0.0, 0.0, 0.0, 0.0, jump[0], jump[1], 0.0, t};
      double ax = 0.0, ay = 0.0;
      bool any = false;
      std::apply([&](const auto&... term) { (add_sample_jump(term, p, ax, ay, any), ...); }, sys.terms);
      if (any) {
        dx[2] += ax * sys.inv_mass;
        dx[3] += ay * sys.inv_mass;
      }
    }
    std::apply([&](const auto&... term) { (add_rate_jump(term, jump, dx.data()), ...); }, sys.terms);
  }
}

// After a fluid sample at the start of a step at (x, t): the history terms' du_r/dt there jumps with du_f/dt and
// dv/dt (after_fluid_sample's change, which is linear), and its slope is unknown, so their next step starts
// linear, as after a reset (lane j of the history terms).
template <class Sys>
void restart_history_rates(Sys& sys, const typename Sys::State& x, double t, const OpenChannelTurbulence::Local& l,
                           const FluidSample& before, const FluidSample& after, int lane) {
  if constexpr (Sys::has_history) {
    const auto jump = fluctuation_rate_jump(l, {after.w - before.w, after.c - before.c});
    typename Sys::State dv{};
    after_fluid_sample(sys, x, t, l, before, after, dv);
    std::apply([&](auto&... term) { (restart_rate(term, lane, jump[0] - dv[2], jump[1] - dv[3]), ...); },
               sys.terms);
  }
}
SALTATION_ISA_END
}  // namespace saltation::flight
