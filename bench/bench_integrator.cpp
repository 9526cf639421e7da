// Flight integrator benchmark (not a test): hops per second per core, RHS evaluations and steps per hop, and
// landing error against a tight reference, for the three Runge-Kutta pairs on the engine's width 1 (one hop at a
// time, SaltationModel::fly), on the default-like sand scene and its variants. Numbers: docs/flight.md.
//   bench_integrator [hops]   (default 20000 takeoffs, each flown once per configuration)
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
#include "saltation/config/scene.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/flight/model.hpp"

using namespace saltation;

namespace {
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

Result measure(const Scene& s, const std::vector<Vec2>& v, const std::vector<double>& ref_length, int threads) {
  const SaltationModel model(s);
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

int main(int argc, char** argv) {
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
    for (StepperKind kind : {StepperKind::DormandPrince, StepperKind::Tsitouras, StepperKind::Verner}) {
      Scene s = base;
      s.integrator.stepper = kind;
      s.integrator.rtol = rtol;
      s.integrator.atol = rtol * 1e-3;
      char name[64];
      std::snprintf(name, sizeof name, "%s, rtol %.0e", to_string(kind), rtol);
      row(name, measure(s, v, ref, 1));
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
      row(name.c_str(), measure(s, v, vref, threads));
    }
  }
  return 0;
}
