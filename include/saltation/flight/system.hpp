#pragma once
// The right-hand side of eq 14 composed at compile time from the active terms (docs/flight.md).
// It sees only the scene's terms: no flags, no virtual calls, nothing allocates.
#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "saltation/flight/terms.hpp"

namespace saltation::flight {

template <class FlowT, class... Terms>
struct System {
  static constexpr std::size_t N = 4 + (std::size_t{0} + ... + Terms::extra_states);
  static_assert(((Terms::extra_states == 0 ? 0 : 1) + ... + 0) <= 1, "history states start at 4: one term may own them");
  static constexpr bool needs_fluid_acceleration = (false || ... || Terms::needs_fluid_acceleration);
  static constexpr bool has_history = (false || ... || Terms::has_history);
  using State = std::array<double, N>;
  using Flow = FlowT;

  FlowT flow;
  double inv_mass;
  std::tuple<Terms...> terms;

  System(const FlightSetup& m, const FlowT& f) : flow(f), inv_mass(m.params.inv_mass), terms(Terms(m.params)...) {}
  // The same flow with terms built from o's (the lanes' variants of history terms, flight/lanes.hpp).
  template <class... Others>
  explicit System(const System<FlowT, Others...>& o) : flow(o.flow), inv_mass(o.inv_mass), terms(o.terms) {}

  // The sum starts at zero and adds the terms in RhsSlots order; then dv/dt = sum / (s + C_m + ...).
  // The time t places the fluctuation seen on the fluid path (turbulent flows only). V is double, or
  // Lane<W> for W grains at once (flight/lanes.hpp; memoryless terms in a mean flow only).
  template <class V>
  void operator()(const std::array<V, N>& s, std::array<V, N>& d, V t) const {
    const Point<FlowT, V> p = point(s, t);
    V ax = 0.0, ay = 0.0;
    add_terms(p, ax, ay, Indices{});
    d[0] = p.u;
    d[1] = p.v;
    d[2] = ax * inv_mass;
    d[3] = ay * inv_mass;
    history_derivatives(p, d.data(), Indices{});
  }

  // Starts every history afresh at time t (takeoff, grain collision).
  void reset_history(State& s, double t = 0.0) {
    const Point<FlowT> p = point(s, t);
    std::apply([&](auto&... term) { (term.reset(p, s.data()), ...); }, terms);
    if constexpr (has_history) {
      State d;
      (*this)(s, d, t);
      std::apply([&](auto&... term) { (term.started(p, d.data()), ...); }, terms);
    }
  }

  // After each accepted step [t0, t1] (flight/loop.hpp): histories kept outside the state advance along the
  // step's dense output of the relative velocity (with the fluctuation seen, for turbulent flows).
  template <class Stepper>
  void after_step(const Stepper& st, double t0, double t1) {
    if constexpr (has_history) {
      const auto relative_velocity = [&](double t) {
        State s{};
        for (std::size_t i = 0; i < N; ++i) s[i] = st.dense(t, i);
        return relative_velocity_at(s, t);
      };
      each_history_term([&](auto& term) { term.after_step(relative_velocity, t0, t1); });
    }
  }
  // The same for the lanes (flight/lanes.hpp: lane variants, all lanes at once): the lanes `accepted` advance
  // over their steps of the lane stepper st, the others keep their histories.
  template <class LaneStepper, class Mask>
  void after_lane_steps(const LaneStepper& st, const Mask& accepted) {
    if constexpr (has_history) {
      using L = typename LaneStepper::L;
      const auto relative_velocity = [&](const L& t) {
        typename LaneStepper::State s;
        st.dense_lanes(t, s);
        return relative_velocity_at(s, t);
      };
      each_history_term(
          [&](auto& term) { term.after_steps(accepted, relative_velocity, st.previous_times(), st.current_times()); });
    }
  }

  // Lane j's histories (lane variants, flight/lanes.hpp) restarted at time t on state s, then told the
  // right-hand side d there: reset_history's two halves.
  void reset_lane_history(int j, const State& s, double t) {
    const Point<FlowT> p = point(s, t);
    each_history_term([&](auto& term) { term.reset(j, p); });
  }
  void start_lane_history(int j, const State& s, const State& d, double t) {
    const Point<FlowT> p = point(s, t);
    each_history_term([&](auto& term) { term.started(j, p, d.data()); });
  }

  static std::vector<std::string> names() { return {Terms::name...}; }

 private:
  // Forced inline: the loop's instantiations are large enough that GCC would otherwise call each term.
  using Indices = std::index_sequence_for<Terms...>;
  template <class V>
  [[gnu::always_inline]] Point<FlowT, V> point(const std::array<V, N>& s, V t) const {
    const V y = s[1], u = s[2], v = s[3];
    if constexpr (is_turbulent_v<FlowT>) {
      const auto f = fluctuation_seen(flow, y, v, t);
      V uf, dudy;
      flow.velocity_gradient(y, uf, dudy);
      const V mean_rate = v * dudy;
      return {flow, s.data(), y, u, v, uf + f.u - u, f.v - v, mean_rate + f.du, f.dv, f.du, f.dv, f.u, t};
    } else if constexpr (needs_fluid_acceleration) {
      V uf, dudy;
      flow.velocity_gradient(y, uf, dudy);
      return {flow, s.data(), y, u, v, uf - u, -v, v * dudy, 0.0, 0.0, 0.0, 0.0, t};
    } else {
      return {flow, s.data(), y, u, v, flow.velocity(y) - u, -v, V(0.0), 0.0, 0.0, 0.0, 0.0, t};
    }
  }
  template <class V>
  [[gnu::always_inline]] std::array<V, 2> relative_velocity_at(const std::array<V, N>& s, V t) const {
    const Point<FlowT, V> p = point(s, t);
    return {p.urx, p.ury};
  }
  template <class V, std::size_t... I>
  [[gnu::always_inline]] void add_terms(const Point<FlowT, V>& p, V& ax, V& ay, std::index_sequence<I...>) const {
    (std::get<I>(terms).add(p, ax, ay), ...);
  }
  template <class F>
  void each_history_term(F&& f) {
    std::apply([&](auto&... term) { (each_if_history(f, term), ...); }, terms);
  }
  template <class F, class T>
  static void each_if_history(F& f, T& term) {
    if constexpr (T::has_history) f(term);
  }
  template <class V, std::size_t... I>
  [[gnu::always_inline]] void history_derivatives(const Point<FlowT, V>& p, V* d, std::index_sequence<I...>) const {
    (std::get<I>(terms).derivatives(p, d), ...);
  }
};

}  // namespace saltation::flight
