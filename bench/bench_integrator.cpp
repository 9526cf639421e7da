// Flight integrator benchmark (not a test): hops per second per core, RHS evaluations and steps per
// hop, and landing error against a tight reference, for the hand-written DP5(4) and odeint's
// dopri5 dense output, on the default-like sand scene and its variants. Numbers: docs/flight.md.
//   bench_integrator [hops]   (default 20000 takeoffs, each flown once per configuration)
// The odeint stepper lives here, not in the library: the library keeps one Runge-Kutta implementation,
// and this file instantiates the library's flight loop (flight/compose.hpp) with the second one.
// Exits 1 when the two steppers disagree on a reference hop by more than the tolerance allows.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/util/odeint_error.hpp>

#include "saltation/physics/bed.hpp"
#include "saltation/flight/compose.hpp"
#include "saltation/flight/model.hpp"

using namespace saltation;

namespace {
// odeint's dense-output Dormand-Prince behind the library stepper's interface (numerics/integrator.hpp).
template <std::size_t N>
class OdeintDopri5 {
 public:
  using State = std::array<double, N>;

  OdeintDopri5(double rtol, double atol, std::size_t = N)  // odeint controls every component
      : stepper_(boost::numeric::odeint::make_dense_output(
            atol, rtol, boost::numeric::odeint::runge_kutta_dopri5<State>())) {}

  template <class Sys>
  void initialize(Sys&, const State& x0, double t0, double h0) {
    stepper_.initialize(x0, t0, h0);
  }

  template <class Sys>
  StepStatus step(Sys& sys, int = 100) {
    const auto counted = [&](const State& x, State& dxdt, double t) {
      ++evaluations_;
      sys(x, dxdt, t);
    };
    try {
      stepper_.do_step(counted);
    } catch (const boost::numeric::odeint::step_adjustment_error&) {  // odeint gives up after 500 tries
      return StepStatus::TooManyTries;
    }
    if (!(stepper_.current_time_step() > 1e-13 * std::max(1.0, std::abs(current_time()))))
      return StepStatus::Underflow;
    return StepStatus::Accepted;
  }

  void limit_next_step(double) {}  // odeint's dense stepper keeps its own step size

  double previous_time() const { return stepper_.previous_time(); }
  double current_time() const { return stepper_.current_time(); }
  const State& state() const { return stepper_.current_state(); }
  const State& previous_state() const { return stepper_.previous_state(); }
  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t rejections() const { return 0; }  // not exposed by odeint

  double dense(double t, std::size_t i) const {
    State x;
    stepper_.calc_state(t, x);
    return x[i];
  }

 private:
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<boost::numeric::odeint::runge_kutta_dopri5<State>>;
  boost::numeric::odeint::dense_output_runge_kutta<Controlled> stepper_;
  std::uint64_t evaluations_ = 0;
};


enum class Stepper { DormandPrince, OdeintDopri5 };
const char* to_string(Stepper kind) { return kind == Stepper::DormandPrince ? "dormand-prince" : "odeint-dopri5"; }

// A scene's flights: the library's model (its own stepper), or the library's flight loop instantiated
// here with odeint's.
class Flyer {
 public:
  Flyer(const Scene& s, Stepper kind) : model_(s) {
    if (kind != Stepper::OdeintDopri5) return;
    setup_ = flight::make_flight_setup(s);
    odeint_ = flight::make_runner<OdeintDopri5>(setup_);
  }
  Flight fly(const Vec2& v0, Engine& engine) const {
    if (!odeint_) return model_.fly(v0, engine);
    return takes_off(v0) ? odeint_->fly(setup_, v0, engine, {}, 0, nullptr) : no_takeoff(v0);
  }

 private:
  SaltationModel model_;
  flight::FlightSetup setup_;
  std::unique_ptr<flight::FlightRunner> odeint_;
};

Scene default_scene() {
  Scene s;  // sand D = 0.5 mm, rho_s 2650, water; standard drag, lift, C_m = 0.5, Basset off
  s.flow.shear_velocity = 0.035;
  s.flow.roughness_height = s.sediment.diameter;
  s.flow.zero_plane_depth = 0.25 * s.sediment.diameter;
  s.flow.depth = 0.1;
  s.bed.law.contact = ContactLaw{0.7, 0.1, FrictionLaw::Coulomb};
  s.integrator.rtol = 1e-6;
  s.integrator.atol = 1e-9;
  return s;
}

// Takeoff velocities of a saltating grain: a chain of hops with the splash step, re-entrained at
// (2, 2) u* when a rebound fails, so the benchmark flies the ensemble's mix of hops.
std::vector<Vec2> takeoffs(const Scene& s, std::size_t n) {
  const SaltationModel model(s);
  Engine engine = make_stream(7, 0);
  const Vec2 entrain = Vec2(2.0, 2.0) * s.flow.shear_velocity;
  std::vector<Vec2> out;
  Vec2 v = entrain;
  while (out.size() < n) {
    out.push_back(v);
    const Flight f = model.fly(v, engine);
    if (f.status != FlightStatus::Landed || !(f.impact_velocity.y() < 0.0)) {
      v = entrain;
      continue;
    }
    const Rebound r = splash(f.impact_velocity, s.bed.law, engine);
    v = r.continues ? r.velocity : entrain;
  }
  return out;
}

struct Result {
  double hops_per_cpu_s, hops_per_wall_s, rhs_per_hop, steps_per_hop, median_error, max_error;
};

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

Result measure(const Scene& s, Stepper kind, const std::vector<Vec2>& v, const std::vector<double>& ref_length,
               int threads) {
  const Flyer model(s, kind);
  const std::size_t n = v.size();
  std::vector<double> length(n);
  std::uint64_t rhs = 0, steps = 0;
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : rhs, steps)
  {
    Engine engine = make_stream(11, static_cast<std::uint64_t>(omp_get_thread_num()));
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Flight f = model.fly(v[i], engine);
      length[i] = f.length;
      rhs += f.rhs_evaluations;
      steps += f.steps;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double cpu = cpu_seconds() - c0;
  Result r{n / cpu, n / wall, double(rhs) / n, double(steps) / n, 0.0, 0.0};
  if (!ref_length.empty()) {
    std::vector<double> err(ref_length.size());
    for (std::size_t i = 0; i < err.size(); ++i) err[i] = std::abs(length[i] / ref_length[i] - 1.0);
    std::sort(err.begin(), err.end());
    r.median_error = err[err.size() / 2];
    r.max_error = err.back();
  }
  return r;
}

std::vector<double> reference(Scene s, const std::vector<Vec2>& v, std::size_t n) {
  s.integrator.rtol = 1e-12;
  s.integrator.atol = 1e-15;
  const SaltationModel model(s);
  Engine engine = make_stream(11, 0);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = model.fly(v[i], engine).length;
  return out;
}

void row(const char* name, const Result& r) {
  std::printf("%-34s %12.0f %12.0f %9.1f %8.1f %11.2e %11.2e\n", name, r.hops_per_cpu_s, r.hops_per_wall_s,
              r.rhs_per_hop, r.steps_per_hop, r.median_error, r.max_error);
}
}  // namespace

// A realistic sand hop from (0.07, 0.07) m/s: both steppers land within 1e-5 of each other (was a test).
bool steppers_agree() {
  Scene s;
  s.flow.shear_velocity = 0.035;
  s.flow.roughness_height = s.sediment.diameter;
  s.flow.zero_plane_depth = 0.25 * s.sediment.diameter;
  Engine engine = make_stream(1, 0);
  const Flight f = Flyer(s, Stepper::DormandPrince).fly(Vec2(0.07, 0.07), engine);
  const Flight g = Flyer(s, Stepper::OdeintDopri5).fly(Vec2(0.07, 0.07), engine);
  const double diff = std::abs(g.length / f.length - 1.0);
  std::printf("reference hop: dormand-prince %.9g m, odeint-dopri5 %.9g m, relative difference %.2e (limit 1e-5)\n",
              f.length, g.length, diff);
  return f.status == FlightStatus::Landed && g.status == FlightStatus::Landed && diff <= 1e-5;
}

int main(int argc, char** argv) {
  if (!steppers_agree()) return 1;
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 20000;
  const std::size_t n_ref = std::min<std::size_t>(n, 2000);
  const Scene base = default_scene();
  const std::vector<Vec2> v = takeoffs(base, n);
  std::printf("%zu takeoffs from a splash chain; landing error = |L/L_ref - 1| over the first %zu (L_ref at rtol 1e-12)\n",
              n, n_ref);
  std::printf("%-34s %12s %12s %9s %8s %11s %11s\n", "configuration", "hops/cpu-s", "hops/wall-s", "rhs/hop",
              "steps", "median err", "max err");

  const std::vector<double> ref = reference(base, v, n_ref);
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8}) {
    for (Stepper kind : {Stepper::DormandPrince, Stepper::OdeintDopri5}) {
      Scene s = base;
      s.integrator.rtol = rtol;
      s.integrator.atol = rtol * 1e-3;
      char name[64];
      std::snprintf(name, sizeof name, "%s, rtol %.0e", to_string(kind), rtol);
      row(name, measure(s, kind, v, ref, 1));
    }
  }

  struct Variant {
    const char* name;
    void (*apply)(Scene&);
  };
  const Variant variants[] = {
      {"default (lift, C_m, no Basset)", [](Scene&) {}},
      {"lift off", [](Scene& s) { s.forces.lift = LiftLaw::None; }},
      {"Basset on", [](Scene& s) { s.forces.basset = BassetMode::On; }},
      {"lift off, Basset on", [](Scene& s) { s.forces.lift = LiftLaw::None; s.forces.basset = BassetMode::On; }},
      {"mean-force collisions, C = 0.01",
       [](Scene& s) {
         s.grain_collisions.mode = GrainCollisionMode::MeanForce;
         s.grain_collisions.concentration = 0.01;
         s.grain_collisions.relative_speed = s.flow.shear_velocity;
       }},
      {"stochastic collisions, C = 0.01",
       [](Scene& s) {
         s.grain_collisions.mode = GrainCollisionMode::Stochastic;
         s.grain_collisions.concentration = 0.01;
         s.grain_collisions.relative_speed = s.flow.shear_velocity;
       }},
  };
  std::printf("\nvariants at rtol 1e-6, dormand-prince; error against each variant's own reference\n");
  for (const Variant& var : variants) {
    Scene s = base;
    var.apply(s);
    const bool stochastic = s.grain_collisions.mode == GrainCollisionMode::Stochastic;
    const std::vector<double> vref = stochastic ? std::vector<double>{} : reference(s, v, n_ref);
    for (int threads : {1, 2}) {
      const std::string name = std::string(var.name) + (threads == 2 ? " [2 thr]" : "");
      row(name.c_str(), measure(s, Stepper::DormandPrince, v, vref, threads));
    }
  }
  return 0;
}
