#pragma once
// What a fluid sample changes at the start of a step (flight/loop.hpp, flight/lanes.hpp): the right-hand side's
// first stage, and the history terms' du_r/dt there (docs/flight.md, "Turbulence").
#include <array>
#include <tuple>
#include <type_traits>

#include "saltation/flight/system.hpp"
#include "saltation/flight/turbulent_flow.hpp"

namespace saltation::flight {

template <class T, class Tuple>
struct tuple_has : std::false_type {};
template <class T, class... U>
struct tuple_has<T, std::tuple<U...>> : std::bool_constant<(std::is_same_v<T, U> || ...)> {};
// A history term's part of the jump at a fluid sample, which falls at the start of a step (after_fluid_sample),
// and its du_r/dt's jump there (restart_history_rates).
template <class T>
void add_rate_jump(const T& term, const std::array<double, 2>& jump, double* dx) {
  if constexpr (T::has_history) term.add_rate_jump(jump[0], jump[1], dx);
}
template <class T, class... Lane>
void restart_rate(T& term, double dax, double day, Lane... lane) {
  if constexpr (T::has_history) term.restart_rate(lane..., dax, day);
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
  constexpr bool added_mass = tuple_has<FluidAcceleration, decltype(sys.terms)>::value;
  if constexpr (added_mass || Sys::has_history) {
    const auto jump = fluctuation_rate_jump(l, {after.w - before.w, after.c - before.c});
    if constexpr (added_mass) {
      const Point<TurbulentFlow> p{sys.flow, x.data(), x[1], x[2], x[3], 0.0, 0.0, 0.0, 0.0, jump[0], jump[1], 0.0, t};
      double ax = 0.0, ay = 0.0;
      std::get<FluidAcceleration>(sys.terms).add(p, ax, ay);
      dx[2] += ax * sys.inv_mass;
      dx[3] += ay * sys.inv_mass;
    }
    std::apply([&](const auto&... term) { (add_rate_jump(term, jump, dx.data()), ...); }, sys.terms);
  }
}

// After a fluid sample at the start of a step at (x, t): the history terms' du_r/dt there jumps with du_f/dt and
// dv/dt (after_fluid_sample's change, which is linear), and its slope is unknown, so their next step starts
// linear, as after a reset (lane...: lane j of the lanes' variants).
template <class Sys, class... Lane>
void restart_history_rates(Sys& sys, const typename Sys::State& x, double t, const OpenChannelTurbulence::Local& l,
                           const FluidSample& before, const FluidSample& after, Lane... lane) {
  if constexpr (Sys::has_history) {
    const auto jump = fluctuation_rate_jump(l, {after.w - before.w, after.c - before.c});
    typename Sys::State dv{};
    after_fluid_sample(sys, x, t, l, before, after, dv);
    std::apply([&](auto&... term) { (restart_rate(term, jump[0] - dv[2], jump[1] - dv[3], lane...), ...); },
               sys.terms);
  }
}
}  // namespace saltation::flight
