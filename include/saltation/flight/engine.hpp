#pragma once
// The one integration loop (docs/flight.md, "Engine"): W flights at once, one per lane, each with its own time,
// step size, state and accept/reject (numerics/stepper.hpp), at every width, width 1 included. The right-hand
// side is evaluated on Lane<W>; the events and observers of flight/events.hpp run per lane, in scalar code, on the
// lane's dense output: the bed impact (contact plane or sphere row), the apex, the surface, the time limit, the
// grain-collision clock and the fluid samples. An event that ends a lane's step restarts that lane; a lane whose
// flight ends is refilled at once from the LaneFeeder.
#include <array>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "saltation/core/progress.hpp"
#include "saltation/flight/events.hpp"
#include "saltation/flight/fluid_sample.hpp"
#include "saltation/flight/runner.hpp"
#include "saltation/numerics/stepper.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// Lane j of a lane stepper with the interface of one stepper, for the events and observers.
template <class St>
struct LaneView {
  St& st;
  int lane;
  double dense(double t, std::size_t i) const { return st.dense(lane, t, i); }
  auto dense_poly(std::size_t i) const { return st.dense_poly(lane, i); }
  typename St::Scalar state() const { return st.state(lane); }
  typename St::Scalar previous_state() const { return st.previous_state(lane); }
  double previous_time() const { return st.previous_time(lane); }
  double current_time() const { return st.current_time(lane); }
  void limit_next_step(double h) { st.limit_next_step(lane, h); }
  std::uint64_t evaluations() const { return st.evaluations(lane); }
};

// The loop on W lanes: Stepper is a RungeKutta<T, Sys::N, W, 4> (the error norm on the position and velocity).
template <class Stepper, class Sys>
class Flights {
 public:
  static constexpr int W = Stepper::width;
  using St = Stepper;
  using State = typename Sys::State;
  Flights(const FlightSetup& m, const Sys& sys)
      : m_(m), limits_{m.scene.integrator.max_steps, m.top, m.scene.integrator.max_hop_time, m.bed_contact}, sys_(sys),
        st_(m.scene.integrator.rtol, m.scene.integrator.atol), clearance_(m.bed) {
    if constexpr (kTurbulent) sys_.flow.lanes = &lane_paths_;  // lane j sees paths_[j], as lane vectors
  }

  void run(LaneFeeder& feeder) {
    int active = 0;
    for (int j = 0; j < W; ++j) active += refill(feeder, j);
    while (active > 0) {
      if (interrupt_requested()) throw Interrupted();  // between steps: one hop may run for minutes
      for (int j = 0; j < W; ++j)
        if (lanes_[j].active && fails_before_try(j)) active -= end_flight(feeder, j, FlightStatus::StepFailure);
      if (active == 0) break;
      const LaneMask<W> accepted = st_.try_step(sys_);
      advance_histories(accepted);
      const LaneMask<W> clear = clear_of_bed(accepted);
      for (int j = 0; j < W; ++j) {
        if (!lanes_[j].active) continue;
        if (!accepted[j]) {
          ++lanes_[j].tries;
          continue;
        }
        lanes_[j].tries = 0;
        if (FlightStatus status{}; events(j, clear[j], status)) active -= end_flight(feeder, j, status);
      }
    }
  }

 private:
  static constexpr bool kTurbulent = is_turbulent_v<typename Sys::Flow>;
  struct LaneState {
    bool active = false;
    bool plain = true;  // no sphere-row bed, no grain collisions, no observer (events<false>)
    int tries = 0;  // rejected attempts of the current step
    double t_end = 0.0;
    ApexObserver apex;
    Flight f;
    FlightJob job;
    CollisionClock clock;
    BedContactEvent contact{};
    TrajectoryRecorder recorder;
  };

  // The right-hand side of lane j alone at (x, t) (a restart): scalar on its own fluid path, or for terms with
  // history one evaluation of all lanes, of which lane j's is kept (lane histories have no scalar form).
  void rhs(int j, const State& x, State& dx, double t) {
    if constexpr (Sys::has_history) {
      typename St::State xs, ds;
      for (std::size_t i = 0; i < Sys::N; ++i) xs[i] = x[i];
      sys_(xs, ds, Lane<W>(t));
      for (std::size_t i = 0; i < Sys::N; ++i) dx[i] = ds[i][j];
    } else if constexpr (kTurbulent) {
      Sys one = sys_;
      one.flow.path = &paths_[j];
      one(x, dx, t);
    } else {
      sys_(x, dx, t);
    }
  }

  // Lane j restarted at (x, t) with first step h: its histories afresh, the stepper from the right-hand side there
  // (which the restarted history leaves as it is: its modes are zero, u_r is its reference and tau = 0).
  void restart(int j, const State& x, double t, double h) {
    if constexpr (Sys::has_history) on_lane_path(j, [&] { sys_.reset_lane_history(j, x, t); });
    State dx;
    rhs(j, x, dx, t);
    if constexpr (Sys::has_history) on_lane_path(j, [&] { sys_.start_lane_history(j, x, dx, t); });
    st_.start_lane(j, x, dx, t, h);
  }
  // The active lanes just accepted advance their histories (before their events and fluid samples).
  void advance_histories(const LaneMask<W>& accepted) {
    if constexpr (Sys::has_history) {
      LaneMask<W> advance;
      for (int j = 0; j < W; ++j) advance.m[j] = lanes_[j].active && accepted[j] ? -1 : 0;
      sys_.after_lane_steps(st_, advance);
    }
  }
  template <class F>
  void on_lane_path(int j, F&& f) {
    if constexpr (kTurbulent) {
      FluidPath* const lanes_path = sys_.flow.path;  // the scalar formulas of lane j read its own path
      sys_.flow.path = &paths_[j];
      f();
      sys_.flow.path = lanes_path;
    } else {
      f();
    }
  }

  // At a fluid sample time: draw the next sample and carry on with the step size the controller proposed; only
  // the first stage changes (after_fluid_sample), no restart.
  void fluid_clock(int j) {
    if constexpr (kTurbulent) {
      FluidPath& path = paths_[j];
      const double t = st_.current_time(j);
      if (t >= path.t_to - 1e-12 * std::max(1.0, path.t_to)) {
        const State x = st_.state(j);
        const FluidSample before{lane_paths_.rate_w[j], lane_paths_.rate_c[j]};  // path.rate(), loaded
        const OpenChannelTurbulence::Local l = path.next(sys_.flow.turbulence, x[1], *lanes_[j].job.engine);
        const FluidSample after = path.rate();
        lane_paths_.load(j, path, after);
        ++lanes_[j].f.fluid_samples;
        State dx = st_.derivative(j);
        after_fluid_sample(sys_, x, t, l, before, after, dx);
        st_.set_derivative(j, dx);
        restart_history_rates(sys_, x, t, l, before, after, j);
      }
      st_.limit_next_step(j, path.t_to - t);
    }
  }

  // A stochastic collision of lane j at its clock's time: jump the velocity, restart the lane there (out of line:
  // rare, and inlined into events() it slowed every step).
  [[gnu::noinline]] void collide(int j, double last_step) {
    LaneState& l = lanes_[j];
    const double tc = l.clock.next();
    State xc;
    for (std::size_t i = 0; i < Sys::N; ++i) xc[i] = st_.dense(j, tc, i);
    stochastic_collision(xc[2], xc[3], m_.scene.grain_collisions.contact, *l.job.engine);
    ++l.f.grain_collisions;
    l.f.rhs_evaluations += st_.evaluations(j);
    restart(j, xc, tc, std::max(last_step, 1e-6));
    l.clock.advance(*l.job.engine);
  }

  // The first contact with the sphere row in [t0, te] (landing-position; out of line, as collide()).
  [[gnu::noinline]] ImpactEvent contact(int j, double t0, double te) {
    return lanes_[j].contact.locate_in(LaneView<St>{st_, j}, t0, te);
  }

  // The active lanes just accepted whose step provably stays above the sphere-row bed (none without one).
  LaneMask<W> clear_of_bed(const LaneMask<W>& accepted) {
    LaneMask<W> lanes{};
    if (!limits_.bed_contact) return lanes;
    for (int j = 0; j < W; ++j) lanes.m[j] = accepted.m[j] && lanes_[j].active ? -1 : 0;
    return clearance_.clear(st_.accepted_starts(), st_.states(), lanes,
                            [&](int j, std::int64_t k) { return lanes_[j].contact.circle_top(k); });
  }

  // The step failures: max_steps accepted steps, a step size underflow, 100 rejections in a row.
  bool fails_before_try(int j) const {
    const double h = st_.step_size(j), t = st_.current_time(j);
    return lanes_[j].f.steps >= limits_.max_steps || !(h > 1e-13 * std::max(1.0, std::abs(t))) ||
           lanes_[j].tries >= 100;
  }

  // After lane j's accepted step: the impact (within the part of the step before a collision), the apex, the
  // trajectory, the surface, the time limit, then the collision and the fluid clock; true when the flight ends.
  // `clear`: the step stays above the sphere-row bed (clear_of_bed), which then needs no search.
  // A flight without the rare events (a sphere-row bed, grain collisions, an observer) takes the loop compiled
  // without their checks.
  bool events(int j, bool clear, FlightStatus& status) {
    return lanes_[j].plain ? events<false>(j, clear, status) : events<true>(j, clear, status);
  }
  template <bool kRare>
  bool events(int j, bool clear, FlightStatus& status) {
    LaneState& l = lanes_[j];
    LaneView<St> view{st_, j};
    ++l.f.steps;
    const double t0 = view.previous_time(), t1 = view.current_time();
    const bool collides = kRare && l.clock.next() <= t1;
    const double t_stop = collides ? l.clock.next() : t1;
    const bool bed_contact = kRare && limits_.bed_contact;
    const ImpactEvent impact = !bed_contact             ? ImpactEvent::locate_in(view, t0, t_stop)
                               : clear && !collides ? l.contact.passes_above(t_stop)
                                                    : contact(j, t0, t_stop);
    l.t_end = impact.t;
    l.apex.observe(view, t0, l.t_end);
    if constexpr (kRare) l.recorder.observe(view, t0, t1, l.t_end);
    if (impact.landed) {
      status = l.t_end > 0.0 ? FlightStatus::Landed : FlightStatus::NoTakeoff;  // at t = 0: it never left the bed
      if (bed_contact) l.contact.record(view, l.t_end, l.f);
      return true;
    }
    const bool above = value_at(view, l.t_end, 1) > limits_.top;  // the grain's top above the water surface
    if (above || l.t_end > limits_.max_hop_time) {
      status = above ? FlightStatus::AboveSurface : FlightStatus::Suspended;
      return true;
    }
    if (bed_contact)
      l.contact.limit_next_step(view);
    else
      ImpactEvent::limit_next_step(view);
    if (collides) collide(j, t1 - t0);
    fluid_clock(j);
    return false;
  }

  // Hands lane j's flight to the feeder and refills the lane; returns 1 when the lane has gone idle.
  int end_flight(LaneFeeder& feeder, int j, FlightStatus status) {
    LaneState& l = lanes_[j];
    l.f.status = status;
    finish(m_, LaneView<St>{st_, j}, l.t_end, l.apex.y_max, l.f);
    if constexpr (kTurbulent) {
      paths_[j].shift(l.t_end);  // the impact time is the next hop's origin
      *l.job.fluid = paths_[j];
    }
    feeder.done(j, l.f);
    return 1 - refill(feeder, j);
  }

  // Starts lane j on the feeder's next takeoff, from the bed's start height.
  int refill(LaneFeeder& feeder, int j) {
    LaneState& l = lanes_[j];
    FlightJob job;
    if (!feeder.next(j, job)) {
      l.active = false;
      return 0;
    }
    const double y0 = m_.bed_contact ? job.place.y : ImpactEvent::start_height();
    const bool plain = !limits_.bed_contact && !m_.stochastic && !(job.observer && *job.observer);
    l = LaneState{true, plain, 0, 0.0, ApexObserver{y0}, Flight{}, job, CollisionClock{}, BedContactEvent(job.place, m_.bed, job.spheres),
                  TrajectoryRecorder(m_, job.observer, job.dense_samples)};
    l.f.takeoff_velocity = job.takeoff;
    if (m_.bed_contact) clearance_.start(j, job.place.phase);
    State x{};
    x[1] = y0;
    x[2] = job.takeoff.x() / m_.U;
    x[3] = job.takeoff.y() / m_.U;
    if constexpr (kTurbulent) {
      paths_[j] = *job.fluid;
      TurbulentFlow flow = sys_.flow;
      start_hop(flow, paths_[j], *job.engine);
      lane_paths_.load(j, paths_[j]);
    }
    restart(j, x, 0.0, takeoff_step(m_, x[2], x[3]));
    l.recorder.start(x);
    l.clock = CollisionClock(m_, *job.engine);
    if constexpr (kTurbulent) st_.limit_next_step(j, paths_[j].t_to - 0.0);
    return 1;
  }

  // The scene's limits, read at every step (copies: no load through the setup).
  struct Limits {
    std::uint64_t max_steps;
    double top, max_hop_time;
    bool bed_contact;
  };
  const FlightSetup& m_;
  const Limits limits_;
  Sys sys_;  // its flow's lanes point at lane_paths_ (turbulent flows)
  St st_;
  LaneBedClearance<W> clearance_;
  std::array<LaneState, W> lanes_{};
  std::array<FluidPath, W> paths_{};  // each lane's copy of its grain's fluid path during a hop
  LaneFluidPaths lane_paths_;          // paths_ as lane vectors, for the right-hand side on Lane<W>
};

// A runner of one system on one stepper.
template <template <std::size_t, int, std::size_t> class Stepper, int W, class Sys>
struct RunnerOf final : LaneRunner {
  Sys sys;
  bool compiled_set;
  RunnerOf(const Sys& s, bool specialised_set) : sys(s), compiled_set(specialised_set) {}
  void fly(const FlightSetup& m, LaneFeeder& feeder) const override {
    Flights<Stepper<Sys::N, W, 4>, Sys>(m, sys).run(feeder);
  }
  int width() const override { return W; }
  TermNames terms() const override { return sys.names(); }
  bool specialised() const override { return compiled_set; }
};

SALTATION_ISA_END
}  // namespace saltation::flight
