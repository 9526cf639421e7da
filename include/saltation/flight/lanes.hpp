#pragma once
// Grains in SIMD lanes (docs/performance.md, "Lane widths"): W flights at once, one per lane, each with its own
// time, step size, state and accept/reject (numerics/lane_stepper.hpp). The right-hand side is the scalar
// engine's System evaluated on Lane<W>; the events of loop.hpp run per lane, in scalar code, on the lane's dense
// output. A lane whose flight ends is refilled at once from the LaneFeeder (the ensemble's grain walks).
// Covered: memoryless terms and the Basset history (its lane variant, each lane its own history) in a mean or
// turbulent flow (each lane on its grain's fluid path, the fluid clock per lane), impacts on the contact plane,
// no stochastic collisions; other scenes fly on the scalar engine (lane_support() says why).
#include <array>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>

#include "saltation/flight/compose.hpp"
#include "saltation/flight/fluid_sample.hpp"
#include "saltation/flight/loop.hpp"
#include "saltation/numerics/lane_stepper.hpp"

namespace saltation::flight {

// A flight for a lane: the takeoff (m/s, takes_off() holds), the grain's stream and its fluid path (turbulent
// flows: carried in and left at the hop's end, as SaltationModel::fly does).
struct FlightJob {
  Vec2 takeoff{0.0, 0.0};
  Engine* engine = nullptr;
  FluidPath* fluid = nullptr;
};

// Hands out flights to lanes and takes them back (implemented by the ensemble).
class LaneFeeder {
 public:
  virtual ~LaneFeeder() = default;
  // The next flight for `lane`; false: no more work for it.
  virtual bool next(int lane, FlightJob& job) = 0;
  virtual void done(int lane, const Flight& flight) = 0;
};

// Flies the feeder's flights W at a time; built once per scene, shareable between threads.
struct LaneRunner {
  virtual ~LaneRunner() = default;
  virtual void fly(const FlightSetup& m, LaneFeeder& feeder) const = 0;
  virtual int width() const = 0;
};

// Lane j of a lane stepper with the interface of one Stepper, for the events and observers of loop.hpp.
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

template <int W, class Sys>
class LaneFlights {
 public:
  using St = LaneDormandPrince<Sys::N, W, 4>;  // the error norm on the position and velocity
  LaneFlights(const FlightSetup& m, const Sys& sys)
      : m_(m), sys_(sys), st_(m.scene.integrator.rtol, m.scene.integrator.atol) {
    if constexpr (kTurbulent) sys_.flow.lanes = &lane_paths_;  // lane j sees paths_[j], as lane vectors
  }

  void run(LaneFeeder& feeder) {
    int active = 0;
    for (int j = 0; j < W; ++j) active += refill(feeder, j);
    while (active > 0) {
      if (interrupt_requested()) throw Interrupted();  // between steps, as the scalar loop
      for (int j = 0; j < W; ++j)
        if (lanes_[j].active && fails_before_try(j)) active -= end_flight(feeder, j, FlightStatus::StepFailure);
      if (active == 0) break;
      const LaneMask<W> accepted = st_.try_step(sys_);
      advance_histories(accepted);
      for (int j = 0; j < W; ++j) {
        if (!lanes_[j].active) continue;
        if (!accepted[j]) {
          ++lanes_[j].tries;
          continue;
        }
        lanes_[j].tries = 0;
        if (FlightStatus status{}; events(j, status))
          active -= end_flight(feeder, j, status);
        else
          fluid_clock(j);
      }
    }
  }

 private:
  static constexpr bool kTurbulent = is_turbulent_v<typename Sys::Flow>;
  struct LaneState {
    bool active = false;
    int tries = 0;  // rejected attempts of the current step
    double t_end = 0.0;
    ApexObserver apex;
    Flight f;
    FlightJob job;
  };

  // The scalar right-hand side of lane j (its restarts), on its own fluid path.
  void rhs(int j, const typename Sys::State& x, typename Sys::State& dx, double t) {
    if constexpr (Sys::has_history) {
      lane_rhs(j, x, dx, t);
    } else if constexpr (!kTurbulent) {
      sys_(x, dx, t);  // no path to set: no copy of the system
    } else {
      Sys one = sys_;
      if constexpr (kTurbulent) one.flow.path = &paths_[j];
      one(x, dx, t);
    }
  }
  // Lane j's right-hand side from one evaluation of all lanes at (x, t): lane histories have no scalar form.
  // The other lanes' results (x against their own histories) are discarded.
  void lane_rhs(int j, const typename Sys::State& x, typename Sys::State& dx, double t) {
    typename St::State xs, ds;
    for (std::size_t i = 0; i < Sys::N; ++i) xs[i] = x[i];
    sys_(xs, ds, Lane<W>(t));
    for (std::size_t i = 0; i < Sys::N; ++i) dx[i] = ds[i][j];
  }

  // Lane j's history (terms with history: their lane variants) restarted at the takeoff x, and advanced after
  // its accepted step, as SaltationModel's loop does; scalar evaluations of lane j on its own fluid path.
  // dx: the right-hand side at the takeoff, which the restarted history leaves as it is (its modes are zero,
  // u_r is its reference and tau = 0), so that the stepper starts from it without a second evaluation.
  void reset_history(int j, const typename Sys::State& x, typename Sys::State& dx) {
    if constexpr (Sys::has_history) on_lane_path(j, [&] { sys_.reset_lane_history(j, x, 0.0); });
    rhs(j, x, dx, 0.0);
    if constexpr (Sys::has_history) on_lane_path(j, [&] { sys_.start_lane_history(j, x, dx, 0.0); });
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

  // FluidClock<TurbulentFlow>::after_step for lane j: at a sample time draw the next sample and carry on with
  // the step size the controller proposed; only the first stage changes (after_fluid_sample), no restart.
  void fluid_clock(int j) {
    if constexpr (kTurbulent) {
      FluidPath& path = paths_[j];
      const double t = st_.current_time(j);
      if (t >= path.t_to - 1e-12 * std::max(1.0, path.t_to)) {
        const typename Sys::State x = st_.state(j);
        const FluidSample before{lane_paths_.rate_w[j], lane_paths_.rate_c[j]};  // path.rate(), loaded
        const OpenChannelTurbulence::Local l = path.next(sys_.flow.turbulence, x[1], *lanes_[j].job.engine);
        const FluidSample after = path.rate();
        lane_paths_.load(j, path, after);
        ++lanes_[j].f.fluid_samples;
        typename Sys::State dx = st_.derivative(j);
        after_fluid_sample(sys_, x, t, l, before, after, dx);
        st_.set_derivative(j, dx);
        restart_history_rates(sys_, x, t, l, before, after, j);
      }
      st_.limit_next_step(j, path.t_to - t);
    }
  }

  // The scalar loop's step failures: max_steps accepted steps, a step size underflow, 100 rejections in a row.
  bool fails_before_try(int j) const {
    const double h = st_.step_size(j), t = st_.current_time(j);
    return lanes_[j].f.steps >= m_.scene.integrator.max_steps || !(h > 1e-13 * std::max(1.0, std::abs(t))) ||
           lanes_[j].tries >= 100;
  }

  // After lane j's accepted step: the impact, the apex, the surface and the time limit (integrate_flight);
  // true when the flight ends, with its status (no std::optional: its return stalled store forwarding).
  bool events(int j, FlightStatus& status) {
    LaneState& l = lanes_[j];
    LaneView<St> view{st_, j};
    ++l.f.steps;
    const double t0 = view.previous_time(), t1 = view.current_time();
    const ImpactEvent impact = ImpactEvent::locate_in(view, t0, t1);
    l.t_end = impact.t;
    l.apex.observe(view, t0, l.t_end);
    if (impact.landed) {
      status = FlightStatus::Landed;
      return true;
    }
    if (const auto end = surface_or_time_limit(m_, view, l.t_end)) {
      status = *end;
      return true;
    }
    ImpactEvent::limit_next_step(view);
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

  // Starts lane j on the feeder's next takeoff, from the contact plane (start_stepper of the scalar loop).
  int refill(LaneFeeder& feeder, int j) {
    LaneState& l = lanes_[j];
    FlightJob job;
    l.active = feeder.next(j, job);
    if (!l.active) return 0;
    l = LaneState{true, 0, 0.0, ApexObserver{ImpactEvent::start_height()}, Flight{}, job};
    l.f.takeoff_velocity = job.takeoff;
    typename Sys::State x{};
    x[1] = ImpactEvent::start_height();
    x[2] = job.takeoff.x() / m_.U;
    x[3] = job.takeoff.y() / m_.U;
    if constexpr (kTurbulent) {  // Runner::fly's start_hop, then FluidClock::start
      paths_[j] = *job.fluid;
      TurbulentFlow flow = sys_.flow;
      start_hop(flow, paths_[j], *job.engine);
      lane_paths_.load(j, paths_[j]);
    }
    typename Sys::State dx;
    reset_history(j, x, dx);
    st_.start_lane(j, x, dx, 0.0, takeoff_step(m_, x[2], x[3]));
    if constexpr (kTurbulent) st_.limit_next_step(j, paths_[j].t_to - 0.0);
    return 1;
  }

  const FlightSetup& m_;
  Sys sys_;  // its flow's lanes point at lane_paths_ (turbulent flows)
  St st_;
  std::array<LaneState, W> lanes_{};
  std::array<FluidPath, W> paths_{};  // each lane's copy of its grain's fluid path during a hop
  LaneFluidPaths lane_paths_;          // paths_ as lane vectors, for the right-hand side on Lane<W>
};

// The lanes' variant of a term: the term itself, or for a term with history one whose per-grain fields are lanes.
template <class T, int W>
struct LaneTerm {
  using type = T;
};
template <int W>
struct LaneTerm<BassetHistory, W> {
  using type = BassetLanes<W>;
};
template <class Sys, int W>
struct LaneSystem;
template <class FlowT, class... Terms, int W>
struct LaneSystem<System<FlowT, Terms...>, W> {
  using type = System<FlowT, typename LaneTerm<Terms, W>::type...>;
};

// Whether a system can fly in lanes: every term with history has a lane variant.
template <class T>
inline constexpr bool has_lane_variant_v = !T::has_history || !std::is_same_v<typename LaneTerm<T, 1>::type, T>;
template <class Sys>
inline constexpr bool lanes_fit_v = false;
template <class FlowT, class... Terms>
inline constexpr bool lanes_fit_v<System<FlowT, Terms...>> = (true && ... && has_lane_variant_v<Terms>);

template <int W, class Sys>
struct LaneRunnerOf final : LaneRunner {
  Sys sys;
  explicit LaneRunnerOf(const Sys& s) : sys(s) {}
  void fly(const FlightSetup& m, LaneFeeder& feeder) const override {
    LaneFlights<W, Sys>(m, sys).run(feeder);
  }
  int width() const override { return W; }
};

// The Compose policy (compose.hpp) that builds lane runners; nullptr for a system the lanes do not cover.
template <int W>
struct LaneRunners {
  using Base = LaneRunner;
  template <class Sys>
  static std::unique_ptr<LaneRunner> make(const Sys& sys) {
    if constexpr (lanes_fit_v<Sys>) {
      using Lanes = typename LaneSystem<Sys, W>::type;
      return std::make_unique<LaneRunnerOf<W, Lanes>>(Lanes(sys));
    }
    else
      return nullptr;
  }
};

// Why a scene cannot fly in lanes ("" when it can): the scene-level conditions; the terms are checked by the
// runner (nullptr for a term with history and no lane variant).
std::string lane_support(const FlightSetup& m);

// The widest width this CPU runs (8 with AVX-512F/DQ, 4 with AVX2 and FMA, 2 with SSE2), and its name.
int widest_lanes();
const char* lane_isa(int width);  // "avx512", "avx2", "sse2", "scalar"

// A lane runner of `width` (1, 2, 4 or 8; the CPU must support it) for the scene, or nullptr with `why` set.
std::unique_ptr<LaneRunner> make_lane_runner(const FlightSetup& m, int width, std::string& why);

// The per-width builders, each in its own translation unit compiled for its instruction set.
std::unique_ptr<LaneRunner> make_lane_runner_1(const FlightSetup& m);
std::unique_ptr<LaneRunner> make_lane_runner_2(const FlightSetup& m);
std::unique_ptr<LaneRunner> make_lane_runner_4(const FlightSetup& m);
std::unique_ptr<LaneRunner> make_lane_runner_8(const FlightSetup& m);

}  // namespace saltation::flight
