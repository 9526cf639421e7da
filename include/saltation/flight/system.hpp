#pragma once
// The right-hand side of eq 14 composed at compile time from the active terms (docs/flight.md).
// It sees only the scene's terms: no flags, no virtual calls, nothing allocates.
#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "saltation/numerics/isa.hpp"
#include "saltation/flight/runner.hpp"
#include "saltation/flight/terms.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// A term's line(s) in `saltation check`: its name, or the names of the terms it composes.
template <class T>
void term_names(const T& term, TermNames& out) {
  if constexpr (T::composed)
    term.names(out);
  else
    out.add(T::name);
}

template <class FlowT, class... Terms>
struct System {
  static constexpr std::size_t N = 4 + (std::size_t{0} + ... + Terms::extra_states);
  static_assert(((Terms::extra_states == 0 ? 0 : 1) + ... + 0) <= 1, "history states start at 4: one term may own them");
  static constexpr bool needs_fluid_acceleration = (false || ... || Terms::needs_fluid_acceleration);
  static constexpr bool has_history = (false || ... || Terms::has_history);
  static constexpr bool has_sample_jump = (false || ... || Terms::has_sample_jump);
  using State = std::array<double, N>;
  using Flow = FlowT;

  FlowT flow;
  double inv_mass;
  std::tuple<Terms...> terms;

  System(const FlowT& f, const Params& p, Terms... t) : flow(f), inv_mass(p.inv_mass), terms(std::move(t)...) {}

  // The sum starts at zero and adds the terms in RhsSlots order; then dv/dt = sum / (s + C_m + ...).
  // The time t places the fluctuation seen on the fluid path (turbulent flows only). V is double, or
  // Lane<W> for W grains at once (flight/engine.hpp; double for one lane's restart, memoryless terms only).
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

  // After each attempt (flight/engine.hpp): histories kept outside the state advance along the dense output of
  // the relative velocity, all lanes at once; the lanes `accepted` advance over their steps, the others keep theirs.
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

  // Lane j's histories restarted at time t on state s (takeoff, grain collision), then told the right-hand
  // side d there.
  void reset_lane_history(int j, const State& s, double t) {
    const Point<FlowT> p = point(s, t);
    each_history_term([&](auto& term) { term.reset(j, p); });
  }
  void start_lane_history(int j, const State& s, const State& d, double t) {
    const Point<FlowT> p = point(s, t);
    each_history_term([&](auto& term) { term.started(j, p, d.data()); });
  }

  TermNames names() const {
    TermNames out;
    std::apply([&](const auto&... term) { (term_names(term, out), ...); }, terms);
    return out;
  }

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

SALTATION_ISA_END
}  // namespace saltation::flight
