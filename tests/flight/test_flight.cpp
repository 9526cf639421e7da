// One grain's flight against closed forms, convergence order, and degenerate cases.
#include <catch2/catch.hpp>

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/tools/roots.hpp>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "saltation/config/derived.hpp"
#include "saltation/physics/drag.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/physics/flow.hpp"
#include "saltation/flight/forces.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/flight/runner.hpp"
#include "../test_support.hpp"
#include "flight_support.hpp"

using namespace saltation;

namespace {
Scene uniform_stokes(double rtol) {
  Scene s = testing::paper_bed(Scene{});
  s.flow.profile = Profile::Uniform;
  s.flow.velocity = 0.2;
  s.flow.shear_velocity = 0.0;
  s.flow.depth = 1.0;
  s.forces.drag = DragLaw::Stokes;
  s.forces.lift = LiftLaw::None;
  s.integrator.rtol = rtol;
  s.integrator.atol = rtol * 1e-3;
  return s;
}

using testing::sand_log_law;

// The linear-drag projectile in uniform flow U (SI): relaxation rate k, settling speed w.
struct LinearDragProjectile {
  double U, u0, v0, k, w, y0;
  double x(double t) const { return U * t + (u0 - U) * -std::expm1(-k * t) / k; }
  double y(double t) const { return y0 - w * t + (v0 + w) * -std::expm1(-k * t) / k; }
  double landing_time() const {
    const auto g = [&](double t) { return y(t) - y0; };
    const double t_apex = std::log1p(v0 / w) / k;
    double hi = 2.0 * t_apex;
    while (g(hi) > 0.0) hi *= 2.0;
    std::uintmax_t iters = 200;
    const auto r = boost::math::tools::toms748_solve(g, t_apex, hi, boost::math::tools::eps_tolerance<double>(53), iters);
    return 0.5 * (r.first + r.second);
  }
};

LinearDragProjectile projectile_for(const Scene& s, const Vec2& v0) {
  const double a = s.sediment.density / s.fluid.density + s.forces.added_mass_coefficient;
  const double D = s.sediment.diameter;
  const double k = 18.0 * s.fluid.kinematic_viscosity / (D * D * a);
  const double w = (s.sediment.density / s.fluid.density - 1.0) * s.fluid.gravity / (a * k);
  return {s.flow.velocity, v0.x(), v0.y(), k, w, 0.5 * D};
}
}  // namespace

// The closed-form tests run with every integrator.stepper.
TEST_CASE("Stokes drag in uniform flow matches the analytic linear-drag projectile", "[flight]") {
  Scene s = uniform_stokes(1e-12);
  s.integrator.stepper = GENERATE(StepperKind::DormandPrince, StepperKind::Tsitouras, StepperKind::Verner);
  INFO(to_string(s.integrator.stepper));
  const SaltationModel model(s);
  Engine engine = make_stream(1, 0);
  const Vec2 v0(0.05, 0.12);
  const auto exact = projectile_for(s, v0);
  double worst_x = 0.0, worst_y = 0.0;
  int samples = 0;
  const Flight f = model.fly(v0, engine, [&](const TrajectorySample& p) {
    worst_x = std::max(worst_x, std::abs(p.position.x() - exact.x(p.t)));
    worst_y = std::max(worst_y, std::abs(p.position.y() - exact.y(p.t)));
    ++samples;
  }, 3);
  REQUIRE(f.status == FlightStatus::Landed);
  const double t_land = exact.landing_time();
  CHECK(std::abs(f.duration / t_land - 1.0) <= 1e-8);
  CHECK(std::abs(f.length / exact.x(t_land) - 1.0) <= 1e-8);
  CHECK(samples > 10);
  CHECK(worst_x <= 1e-8 * f.length);
  CHECK(worst_y <= 1e-8 * (f.height + s.sediment.diameter));
  // Height: the apex of the analytic solution.
  const double t_apex = std::log1p(v0.y() / exact.w) / exact.k;
  CHECK(std::abs(f.height / (exact.y(t_apex) - exact.y0) - 1.0) <= 1e-8);
}

TEST_CASE("drag off: the ballistic parabola of the submerged, added-mass-corrected grain", "[flight]") {
  Scene s = uniform_stokes(1e-10);
  s.integrator.stepper = GENERATE(StepperKind::DormandPrince, StepperKind::Tsitouras, StepperKind::Verner);
  INFO(to_string(s.integrator.stepper));
  s.forces.drag = DragLaw::None;
  s.forces.added_mass_coefficient = 0.5;
  const SaltationModel model(s);
  Engine engine = make_stream(1, 0);
  const Vec2 v0(0.03, 0.08);
  const double sg = s.sediment.density / s.fluid.density;
  const double g_eff = (sg - 1.0) * s.fluid.gravity / (sg + 0.5);
  const Flight f = model.fly(v0, engine);
  REQUIRE(f.status == FlightStatus::Landed);
  CHECK(f.duration == Approx(2.0 * v0.y() / g_eff).epsilon(1e-10));
  CHECK(f.length == Approx(v0.x() * 2.0 * v0.y() / g_eff).epsilon(1e-10));
  CHECK(f.height == Approx(v0.y() * v0.y() / (2.0 * g_eff)).epsilon(1e-10));
  CHECK(f.impact_velocity.x() == Approx(v0.x()).epsilon(1e-10));
  CHECK(f.impact_velocity.y() == Approx(-v0.y()).epsilon(1e-10));
}

TEST_CASE("bed slope: the full weight's streamwise part and the normal part x cos(beta), closed forms",
          "[flight][slope]") {
  // x along the bed, y normal to it, sin(beta) = S. Uniform open-channel flow has a pressure gradient normal to
  // the bed, so (s + C_m) du/dt = s G S (no buoyancy along x) and (s + C_m) dv/dt = -(s - 1) G cos(beta): in
  // still water without drag a_x = g S rho_s / (rho_s + C_m rho), a_y = -g cos(beta) (rho_s - rho) / (rho_s + C_m rho).
  Scene s = uniform_stokes(1e-10);
  s.flow.velocity = 0.0;
  s.flow.bed_slope = 0.1;
  s.forces.added_mass_coefficient = 0.5;
  const double sg = s.sediment.density / s.fluid.density, S = s.flow.bed_slope, g = s.fluid.gravity;
  const double a_x = g * S * sg / (sg + 0.5), a_y = g * std::sqrt(1.0 - S * S) * (sg - 1.0) / (sg + 0.5);
  const Vec2 v0(0.03, 0.08);
  Engine engine = make_stream(1, 0);
  SECTION("drag off: a parabola tilted by the slope") {
    s.forces.drag = DragLaw::None;
    const Flight f = SaltationModel(s).fly(v0, engine);
    REQUIRE(f.status == FlightStatus::Landed);
    const double T = 2.0 * v0.y() / a_y;
    CHECK(f.duration == Approx(T).epsilon(1e-10));
    CHECK(f.length == Approx(v0.x() * T + 0.5 * a_x * T * T).epsilon(1e-10));
    CHECK(f.height == Approx(v0.y() * v0.y() / (2.0 * a_y)).epsilon(1e-10));
    CHECK(f.impact_velocity.x() == Approx(v0.x() + a_x * T).epsilon(1e-10));
  }
  SECTION("stokes drag: the linear-drag projectile with the slope's drift a_x / k and settling a_y / k") {
    const LinearDragProjectile level = projectile_for(s, v0);
    const LinearDragProjectile exact{a_x / level.k, v0.x(), v0.y(), level.k, a_y / level.k, level.y0};
    const Flight f = SaltationModel(s).fly(v0, engine);
    REQUIRE(f.status == FlightStatus::Landed);
    const double t_land = exact.landing_time();
    CHECK(f.duration == Approx(t_land).epsilon(1e-8));
    CHECK(f.length == Approx(exact.x(t_land)).epsilon(1e-8));
  }
}

TEST_CASE("bed slope: a log-law hop down a slope is longer and faster than on the level bed", "[flight][slope]") {
  Scene s = sand_log_law();
  const Vec2 v0(0.1, 0.1);
  Engine e0 = make_stream(1, 0), e1 = make_stream(1, 0);
  const Flight level = SaltationModel(s).fly(v0, e0);
  s.flow.bed_slope = 0.05;
  const Flight steep = SaltationModel(s).fly(v0, e1);
  REQUIRE(level.status == FlightStatus::Landed);
  REQUIRE(steep.status == FlightStatus::Landed);
  CHECK(steep.length > level.length);
  CHECK(steep.impact_velocity.x() > level.impact_velocity.x());
}

TEST_CASE("standard drag: a long fall ends at the settling velocity", "[flight]") {
  Scene s = uniform_stokes(1e-10);
  s.integrator.stepper = GENERATE(StepperKind::DormandPrince, StepperKind::Tsitouras, StepperKind::Verner);
  INFO(to_string(s.integrator.stepper));
  s.forces.drag = DragLaw::Standard;
  s.flow.velocity = 0.0;
  s.sediment.density = 1050.0;  // slow settling: the fall spans many relaxation lengths w_s t_r
  const SaltationModel model(s);
  Engine engine = make_stream(1, 0);
  const Flight f = model.fly(Vec2(0.0, 0.3), engine);
  REQUIRE(f.status == FlightStatus::Landed);
  REQUIRE(f.height > 20 * settling_velocity(grain_in_fluid(s)) * response_time(grain_in_fluid(s)));
  CHECK(f.impact_velocity.y() == Approx(-settling_velocity(grain_in_fluid(s))).epsilon(1e-7));
  CHECK(std::abs(f.impact_velocity.x()) < 1e-12);
}

TEST_CASE("convergence: landing error falls at the method's order", "[flight]") {
  // A long log-law hop (~40 D, standard drag, lift, added mass) against a reference at rtol 1e-13.
  const Vec2 v0(0.2, 0.3);
  Scene s = sand_log_law();
  s.integrator.rtol = 1e-13;
  s.integrator.atol = 1e-16;
  Engine engine = make_stream(1, 0);
  const Flight ref = SaltationModel(s).fly(v0, engine);
  s.integrator.stepper = GENERATE(StepperKind::DormandPrince, StepperKind::Tsitouras, StepperKind::Verner);
  INFO(to_string(s.integrator.stepper));
  REQUIRE(ref.status == FlightStatus::Landed);
  std::vector<double> log_steps, log_err;
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    s.integrator.rtol = rtol;
    s.integrator.atol = rtol * 1e-3;
    const Flight f = SaltationModel(s).fly(v0, engine);
    REQUIRE(f.status == FlightStatus::Landed);
    const double err = std::abs(f.length / ref.length - 1.0) + std::abs(f.duration / ref.duration - 1.0);
    log_steps.push_back(std::log(static_cast<double>(f.steps)));
    log_err.push_back(std::log(err));
  }
  // Least-squares slope of log(error) against log(steps): about -5 for a 5th-order method
  // (DP5 with local extrapolation and a 4th-order dense output; measured about -7, docs/flight.md).
  const double n = static_cast<double>(log_steps.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < log_steps.size(); ++i) {
    sx += log_steps[i];
    sy += log_err[i];
    sxx += log_steps[i] * log_steps[i];
    sxy += log_steps[i] * log_err[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  INFO("slope of log(error) vs log(steps) = " << slope);
  CHECK(slope < -4.5);
  CHECK(slope > -8.0);
  CHECK(log_err.back() < log_err.front() - std::log(1e4));
}

TEST_CASE("Basset force: horizontal relaxation matches the Stokes-Basset closed form", "[flight][basset]") {
  // Relative motion w = u - U with Stokes drag and the Basset history from takeoff, no added mass:
  //   a w' = -b w - c int_0^t w'(tau) / sqrt(t - tau) dtau,  a = s, b = 18 nu / D^2, c = 9 sqrt(nu/pi) / D.
  // Laplace: w(t)/w0 = [q1 E(-q2, t) - q2 E(-q1, t)] / (q1 - q2), E(al, t) = exp(al^2 t) erfc(al sqrt t),
  // q1,2 the roots of a q^2 + c sqrt(pi) q + b (real for a < 81/72).
  Scene s = uniform_stokes(1e-9);
  s.sediment.density = 1100.0;
  s.forces.added_mass_coefficient = 0.0;
  s.forces.basset = BassetMode::On;
  s.forces.basset_kernel = HistoryKernel::Creeping;
  s.fluid.gravity = 1e-4;  // keep the grain aloft for many response times
  s.flow.velocity = 0.01;
  const double D = s.sediment.diameter, nu = s.fluid.kinematic_viscosity, pi = std::acos(-1.0);
  const double a = 1.1, b = 18.0 * nu / (D * D), c = 9.0 * std::sqrt(nu / pi) / D;
  const double disc = c * c * pi - 4.0 * a * b;
  REQUIRE(disc > 0.0);
  const double q1 = (-c * std::sqrt(pi) + std::sqrt(disc)) / (2 * a), q2 = (-c * std::sqrt(pi) - std::sqrt(disc)) / (2 * a);
  const auto E = [](double al, double t) { return std::exp(al * al * t) * boost::math::erfc(al * std::sqrt(t)); };
  const auto w_exact = [&](double t) { return (q1 * E(-q2, t) - q2 * E(-q1, t)) / (q1 - q2); };
  const auto w_no_basset = [&](double t) { return std::exp(-b / a * t); };

  const SaltationModel model(s);
  Engine engine = make_stream(1, 0);
  const double w0 = -0.01;  // takeoff at rest horizontally: relative velocity -U
  double worst = 0.0, basset_effect = 0.0;
  model.fly(Vec2(0.0, 1e-3), engine, [&](const TrajectorySample& p) {
    if (p.t < 5e-3 || p.t > 1.0) return;  // after the quasi-static modes' start-up (100 / rate_0), within the fit's range
    const double w = (p.velocity.x() - s.flow.velocity) / w0;
    worst = std::max(worst, std::abs(w - w_exact(p.t)));
    basset_effect = std::max(basset_effect, std::abs(w_no_basset(p.t) - w_exact(p.t)));
  }, 4);
  INFO("max |w/w0 - exact| = " << worst << ", Basset changes w/w0 by up to " << basset_effect);
  CHECK(basset_effect > 0.05);
  CHECK(worst < 1e-4 * basset_effect);  // was 1e-2 with the modes in the Runge-Kutta state
}

namespace {
// Direct quadrature of a w' = -b w - c int_0^t K(t - tau) w'(tau) dtau, w(0) = 1, on the grid t_n = n dt:
// the equation integrated over [0, t_n] with w piecewise linear, int_0^t_n w'(tau) G(t_n - tau) dtau exact for
// that w given G2(s) = int_0^s (s - r) K(r) dr at the grid points (g2[m] = G2(m dt)); O(N^2).
std::vector<double> history_quadrature(double a, double b, double c, double dt, const std::vector<double>& g2) {
  const std::size_t n_max = g2.size() - 1;
  std::vector<double> w(n_max + 1, 1.0);
  double sum_w = 0.0;  // sum of w_1 .. w_{n-1}
  for (std::size_t n = 1; n <= n_max; ++n) {
    // sum_j (w_j - w_{j-1}) [G2((n-j+1) dt) - G2((n-j) dt)] / dt; the j = n term holds the unknown w_n.
    double known = 0.0;
    for (std::size_t j = 1; j < n; ++j) known += (w[j] - w[j - 1]) * (g2[n - j + 1] - g2[n - j]) / dt;
    const double last = g2[1] / dt;
    // a (w_n - 1) = -b dt (sum_w + (1 + w_n)/2) - c (known + (w_n - w_{n-1}) last)
    w[n] = (a - b * dt * (sum_w + 0.5) - c * (known - w[n - 1] * last)) / (a + 0.5 * b * dt + c * last);
    sum_w += w[n];
  }
  return w;
}
}  // namespace

TEST_CASE("Basset force: the finite-Re kernel's relaxation matches a direct quadrature of the history integral",
          "[flight][basset]") {
  // The relaxation of the test above, with the Mei-Adrian kernel K(t) = t^-1/2 psi(t / t_c) at t_c = 0.02 s
  // (near the response time) fitted into the model, against the quadrature; the quadrature itself is checked
  // against the creeping kernel's closed form first, which sets the tolerance.
  Scene s = uniform_stokes(1e-9);
  s.sediment.density = 1100.0;
  s.forces.added_mass_coefficient = 0.0;
  s.forces.basset = BassetMode::On;
  s.fluid.gravity = 1e-4;
  s.flow.velocity = 0.01;
  const double D = s.sediment.diameter, nu = s.fluid.kinematic_viscosity, pi = std::acos(-1.0);
  const double a = 1.1, b = 18.0 * nu / (D * D), c = 9.0 * std::sqrt(nu / pi) / D, tc = 0.02;
  const double dt = 2e-4, t_end = 0.6;
  const std::size_t n = static_cast<std::size_t>(t_end / dt + 0.5);
  std::vector<double> g2_creeping(n + 1), g2_mei_adrian(n + 1);
  for (std::size_t m = 0; m <= n; ++m) {
    const double S = m * dt;
    g2_creeping[m] = 4.0 / 3.0 * S * std::sqrt(S);
    // r = sqrt(tau): G2(S) = int_0^sqrt(S) 2 (S - r^2) psi(r^2 / tc) dr
    const auto f = [&](double r) { return 2.0 * (S - r * r) / std::pow(1.0 + std::pow(r * r / tc, 0.75), 2); };
    g2_mei_adrian[m] = m == 0 ? 0.0 : boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, std::sqrt(S), 15, 1e-12);
  }
  const auto creeping = history_quadrature(a, b, c, dt, g2_creeping);
  const auto mei_adrian = history_quadrature(a, b, c, dt, g2_mei_adrian);
  // The closed form of the test above: the quadrature's own error.
  const double disc = c * c * pi - 4.0 * a * b;
  const double q1 = (-c * std::sqrt(pi) + std::sqrt(disc)) / (2 * a), q2 = (-c * std::sqrt(pi) - std::sqrt(disc)) / (2 * a);
  const auto E = [](double al, double t) { return std::exp(al * al * t) * boost::math::erfc(al * std::sqrt(t)); };
  double quadrature_error = 0.0, kernel_effect = 0.0;
  for (std::size_t m = 10; m <= n; ++m) {
    const double t = m * dt;
    quadrature_error = std::max(quadrature_error, std::abs(creeping[m] - (q1 * E(-q2, t) - q2 * E(-q1, t)) / (q1 - q2)));
    kernel_effect = std::max(kernel_effect, std::abs(creeping[m] - mei_adrian[m]));
  }

  flight::FlightSetup m = flight::make_flight_setup(s);
  flight::Params& p = m.params;
  p.kernel = fit_history_kernel(tc / m.T);
  p.inv_mass = 1.0 / (a + p.basset * p.kernel.fast);
  Engine engine = make_stream(1, 0);
  const double w0 = -s.flow.velocity;
  double worst = 0.0;
  const TrajectoryObserver observer = [&](const TrajectorySample& sample) {
    if (sample.t < 25 * dt || sample.t > t_end) return;
    const double w = (sample.velocity.x() - s.flow.velocity) / w0, x = sample.t / dt;
    const std::size_t i = std::min(static_cast<std::size_t>(x), n - 1);
    const double reference = mei_adrian[i] + (x - i) * (mei_adrian[i + 1] - mei_adrian[i]);
    worst = std::max(worst, std::abs(w - reference));
  };
  testing::fly(*flight::make_lane_runner(m, 1), m, {Vec2(0.0, 1e-3), &engine, nullptr, {}, &observer, 4});
  INFO("quadrature vs closed form (creeping) " << quadrature_error << ", model vs quadrature (Mei-Adrian) " << worst
                                               << ", the kernels differ by up to " << kernel_effect);
  CHECK(kernel_effect > 0.05);
  CHECK(quadrature_error < 2e-3 * kernel_effect);
  CHECK(worst < 3.0 * quadrature_error + 1e-5);
}

TEST_CASE("Basset force: the step count does not grow with the fastest mode's rate", "[flight][basset]") {
  // The modes are advanced exactly outside the Runge-Kutta state, so a 64 times faster fastest mode costs
  // only the steps that resolve more of the force's sqrt(t) onset after takeoff (with the modes in the state,
  // stability bounded the step by ~3 / rate_0).
  Scene s = sand_log_law();
  s.forces.basset = BassetMode::On;
  const auto fly_all = [&](double fastest, double& length) {
    flight::FlightSetup m = flight::make_flight_setup(s);
    flight::Params& p = m.params;
    const double cm = s.forces.added_mass_coefficient, sr = s.sediment.density / s.fluid.density;
    p.kernel = fit_history_kernel(history_crossover_time(grain_in_fluid(s), s.forces.basset_kernel) / m.T, fastest);
    p.inv_mass = 1.0 / (sr + cm + p.basset * p.kernel.fast);
    const auto runner = flight::make_lane_runner(m, 1);
    Engine engine = make_stream(1, 0);
    double steps = 0.0;
    length = 0.0;
    for (const double ux : {1.0, 2.0, 4.0})
      for (const double uy : {0.5, 1.0, 2.0, 3.0}) {
        const Flight f = testing::fly(*runner, m, {Vec2(ux, uy) * s.flow.shear_velocity, &engine});
        REQUIRE(f.status == FlightStatus::Landed);
        steps += static_cast<double>(f.steps);
        length += f.length;
      }
    return steps;
  };
  double l_slow = 0.0, l_fast = 0.0;
  const double slow = fly_all(256.0, l_slow), fast = fly_all(16384.0, l_fast);
  INFO("steps for rate_0 = 256: " << slow << ", 16384: " << fast << "; total lengths " << l_slow << ", " << l_fast);
  CHECK(fast < 1.25 * slow);
  CHECK(l_fast == Approx(l_slow).epsilon(1e-4));  // and the default rate_0 = 256 is converged
}

TEST_CASE("degenerate flights end with a status, in bounded time", "[flight]") {
  Engine engine = make_stream(3, 0);
  const auto start = std::chrono::steady_clock::now();
  {
    const SaltationModel model(sand_log_law());
    CHECK(model.fly(Vec2(0.05, 0.0), engine).status == FlightStatus::NoTakeoff);
    CHECK(model.fly(Vec2(0.05, -0.01), engine).status == FlightStatus::NoTakeoff);
    CHECK(model.fly(Vec2(NAN, 0.1), engine).status == FlightStatus::NoTakeoff);
    const Flight f = model.fly(Vec2(0.05, 1e-12), engine);  // barely leaves: lands at once
    CHECK(f.status == FlightStatus::Landed);
    CHECK(f.duration < 1e-3);
  }
  {
    Scene s = sand_log_law();
    s.flow.depth = 4 * s.sediment.diameter;
    CHECK(SaltationModel(s).fly(Vec2(0.1, 0.5), engine).status == FlightStatus::AboveSurface);
  }
  {
    Scene s = uniform_stokes(1e-6);  // almost weightless: still aloft after max_hop_time
    s.fluid.gravity = 1e-7;
    s.integrator.max_hop_time = 100.0;
    const Flight f = SaltationModel(s).fly(Vec2(0.1, 0.05), engine);
    CHECK(f.status == FlightStatus::Suspended);
    s.sediment.density = 900.0;  // lighter than water: rises to the surface
    s.fluid.gravity = 9.81;
    s.flow.depth = 0.01;
    s.integrator.max_hop_time = 1e4;
    CHECK(SaltationModel(s).fly(Vec2(0.1, 0.05), engine).status == FlightStatus::AboveSurface);
  }
  {
    Scene s = sand_log_law();
    s.integrator.max_steps = 3;
    const Flight f = SaltationModel(s).fly(Vec2(0.1, 0.1), engine);
    CHECK(f.status == FlightStatus::StepFailure);
    CHECK(f.steps == 3);
  }
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 2.0);
}

TEST_CASE("default scene: a realistic hop, observer sees every step", "[flight]") {
  const SaltationModel model(sand_log_law());
  Engine engine = make_stream(1, 0);
  std::uint64_t ends = 0;
  const Flight f = model.fly(Vec2(0.07, 0.07), engine, [&](const TrajectorySample& p) { ends += p.step_end; }, 2);
  REQUIRE(f.status == FlightStatus::Landed);
  CHECK(ends == f.steps + 1);
  const double D = 0.5e-3;
  CHECK(f.length / D > 3.0);
  CHECK(f.length / D < 50.0);
  CHECK(f.impact_velocity.y() < 0.0);
  CHECK(f.impact_velocity.x() > 0.07);  // the flow accelerates the grain downstream
  CHECK(f.mean_velocity == Approx(f.length / f.duration));
  // (The comparison with odeint's dopri5 on this hop moved to bench/bench_integrator.cpp with the odeint stepper.)
}

namespace {
// Flights on the engine of `width`, more than its lanes (they refill): each one's trajectory samples and
// results as doubles, and its events' counts.
struct LaneFlights {
  std::vector<std::vector<double>> bits;
  std::uint64_t collisions = 0, fluid_samples = 0, contacts = 0;
};

LaneFlights lane_flights(const Scene& scene, int width) {
  constexpr int n = 19;
  const SaltationModel model(scene);
  const flight::FlightSetup m = flight::make_flight_setup(scene);
  LaneFlights r;
  r.bits.resize(n);
  std::vector<Engine> engines;
  std::vector<FluidPath> fluids;
  std::vector<TrajectoryObserver> observers;
  for (int k = 0; k < n; ++k) {
    engines.push_back(make_stream(2, k));
    fluids.push_back(model.start_fluid(engines.back()));
    observers.push_back([&bits = r.bits[k]](const TrajectorySample& p) {
      bits.insert(bits.end(), {p.t, p.position.x(), p.position.y(), p.velocity.x(), p.velocity.y(), 1.0 * p.step_end});
    });
  }
  std::vector<flight::FlightJob> jobs;
  for (int k = 0; k < n; ++k)
    jobs.push_back({Vec2(0.04 + 0.005 * k, 0.03 + 0.01 * (k % 7)), &engines[k], &fluids[k], BedPlace{}, &observers[k], 2});
  testing::Jobs feeder(jobs);
  flight::make_lane_runner(m, width)->fly(m, feeder);
  for (int k = 0; k < n; ++k) {
    const Flight& f = feeder.flights()[k];
    r.bits[k].insert(r.bits[k].end(), {f.length, f.height, f.duration, f.impact_velocity.x(), f.impact_velocity.y(),
                                       1.0 * f.steps, 1.0 * f.rhs_evaluations, f.contact_alpha.value_or(-1.0),
                                       fluids[k].t_to});
    r.collisions += f.grain_collisions;
    r.fluid_samples += f.fluid_samples;
    r.contacts += f.contact_alpha.has_value();
  }
  return r;
}
}  // namespace

TEST_CASE("the engine's lanes give each flight and its trajectory the bits of width 1", "[flight][lanes]") {
  Scene s = sand_log_law();
  SECTION("turbulence and stochastic collisions") {
    s.flow.turbulence = Turbulence::NezuNakagawa;
    s.grain_collisions.mode = GrainCollisionMode::Stochastic;
    s.grain_collisions.concentration = 0.025;
    s.grain_collisions.relative_speed = 0.035;
  }
  SECTION("landing-position with Basset") {
    s.bed.law.angle_pdf = CollisionAnglePdf::LandingPosition;
    s.forces.basset = BassetMode::On;
  }
  const LaneFlights one = lane_flights(s, 1);
  CHECK(one.bits.front().size() > 100);  // the trajectory's samples
  if (s.grain_collisions.mode == GrainCollisionMode::Stochastic) {
    CHECK(one.collisions > 0);
    CHECK(one.fluid_samples > 0);
  } else {
    CHECK(one.contacts == one.bits.size());
  }
  for (int width : {2, 4, 8}) {
    if (width > flight::widest_lanes()) continue;  // this CPU lacks the instruction set
    INFO("width " << width);
    CHECK(lane_flights(s, width).bits == one.bits);
  }
}

TEST_CASE("grain collisions: eq 16 mean force and the Poisson rate of stochastic collisions", "[flight][collisions]") {
  // Mean force, drag off, uniform flow: (s + C_m) v' = -(s - 1) g + (s + C_m) 2 v j_y / t_mft, linear in v, with
  // the flux-weighted eq 15 for V0 = (0, 1), paper law: j = -(1 + e)/3 (-f, 1) (docs/flight.md).
  Scene s = uniform_stokes(1e-10);
  s.forces.drag = DragLaw::None;
  s.grain_collisions.mode = GrainCollisionMode::MeanForce;
  s.grain_collisions.concentration = 0.03;  // the force is 4/3 (s + C_m)/s of the paper's eq 16 at C = 0.05
  s.grain_collisions.relative_speed = 0.05;
  s.grain_collisions.contact = ContactLaw{0.8, 0.3, FrictionLaw::Paper};
  REQUIRE(select_forces(s).grain_collisions);
  const double sg = s.sediment.density / s.fluid.density, a = sg + s.forces.added_mass_coefficient;
  const double tm = scene_mean_free_time(s);
  const double e = s.grain_collisions.contact.restitution, fr = s.grain_collisions.contact.friction;
  const Vec2 j = -(1.0 + e) / 3.0 * Vec2(-fr, 1.0);
  const double beta = 2.0 * j.y() / tm;  // < 0: collisions brake vertical motion both ways
  const double vt = (sg - 1.0) * s.fluid.gravity / (a * beta);  // v' = beta (v - vt)
  const Vec2 v0(0.02, 0.1);
  const auto v_exact = [&](double t) { return vt + (v0.y() - vt) * std::exp(beta * t); };
  const auto y_exact = [&](double t) { return vt * t + (v0.y() - vt) * std::expm1(beta * t) / beta; };
  Engine engine = make_stream(1, 0);
  const Flight f = SaltationModel(s).fly(v0, engine);
  REQUIRE(f.status == FlightStatus::Landed);
  CHECK(std::abs(y_exact(f.duration)) < 1e-9 * f.height);
  CHECK(f.impact_velocity.y() == Approx(v_exact(f.duration)).epsilon(1e-8));
  // Horizontal: u' = gamma v with gamma = 2 j_x / t_mft, so u - u0 = gamma (y - y0): back to u0 at
  // landing, and x = u0 t + gamma int_0^t (y - y0).
  REQUIRE(std::abs(j.x()) > 0.0);
  const double gamma = 2.0 * j.x() / tm, T = f.duration;
  const double area = vt * T * T / 2.0 + (v0.y() - vt) * (std::expm1(beta * T) - beta * T) / (beta * beta);
  CHECK(f.impact_velocity.x() == Approx(v0.x()).epsilon(1e-8));
  CHECK(f.length == Approx(v0.x() * T + gamma * area).epsilon(1e-8));
  CHECK(std::abs(gamma * area) > 1e-3 * f.length);  // the collision force matters here

  // Stochastic: collisions arrive as a Poisson process of rate 1/t_mft, so E[N] = E[duration] / t_mft.
  Scene st = sand_log_law();
  st.grain_collisions.mode = GrainCollisionMode::Stochastic;
  st.grain_collisions.concentration = 0.025;
  st.grain_collisions.relative_speed = 0.035;
  REQUIRE(select_forces(st).grain_collisions);
  const SaltationModel model(st);
  const double tms = scene_mean_free_time(st);
  double n = 0, n2 = 0, duration = 0;
  const int hops = 4000;
  for (int i = 0; i < hops; ++i) {
    const Flight g = model.fly(Vec2(0.07, 0.07), engine);
    REQUIRE(g.status == FlightStatus::Landed);
    n += g.grain_collisions;
    n2 += double(g.grain_collisions) * g.grain_collisions;
    duration += g.duration;
  }
  const double mean_n = n / hops, sd = std::sqrt(n2 / hops - mean_n * mean_n);
  INFO("mean collisions per hop " << mean_n << ", expected " << duration / hops / tms);
  CHECK(mean_n > 0.2);
  CHECK(std::abs(mean_n - duration / hops / tms) < 4.0 * sd / std::sqrt(double(hops)));
}

TEST_CASE("Basset auto: what it skips changes the mean hop length by less than its standard error", "[flight][basset]") {
  // Sand D = 1 mm saltating in air at u* = 0.5 m/s (|F_B|/|F_D| ~ 0.008): auto leaves Basset out.
  // Fly the same takeoffs with it forced on. (Gravel of 10 mm in water, ratio 0.06, would fail this:
  // Basset changes its mean hop length by 7 %, 4 standard errors of 1000 hops; docs/flight.md.)
  Scene s = testing::paper_bed(Scene{});
  s.sediment.diameter = 1e-3;
  s.fluid.density = 1.2;
  s.fluid.kinematic_viscosity = 1.5e-5;
  s.flow.shear_velocity = 0.5;
  s.flow.roughness_height = s.sediment.diameter;
  s.flow.zero_plane_depth = 0.25 * s.sediment.diameter;
  s.flow.depth = 1.0;
  s.bed.law.contact = ContactLaw{0.7, 0.1, FrictionLaw::Coulomb};
  s.forces.basset = BassetMode::Auto;
  REQUIRE_FALSE(select_forces(s).basset);
  const SaltationModel skipped(s);
  s.forces.basset = BassetMode::On;
  const SaltationModel full(s);

  Engine engine = make_stream(5, 0);
  const Vec2 entrain = Vec2(2.0, 2.0) * s.flow.shear_velocity;
  Vec2 v = entrain;
  int hops = 0;
  double sum = 0, sum2 = 0, diff = 0;
  for (int i = 0; i < 700; ++i) {
    const Flight a = skipped.fly(v, engine), b = full.fly(v, engine);
    if (a.status != FlightStatus::Landed || b.status != FlightStatus::Landed) {
      v = entrain;
      continue;
    }
    ++hops;
    sum += a.length;
    sum2 += a.length * a.length;
    diff += b.length - a.length;
    const Rebound r = splash(a.impact_velocity, s.bed.law, engine);
    v = r.continues ? r.velocity : entrain;
  }
  REQUIRE(hops > 600);
  const double mean = sum / hops, se = std::sqrt((sum2 / hops - mean * mean) / (hops - 1));
  INFO("mean length " << mean / s.sediment.diameter << " D, stderr " << se / s.sediment.diameter
                      << " D, Basset changes the mean by " << diff / hops / s.sediment.diameter << " D");
  CHECK(std::abs(diff / hops) < se);
  CHECK(diff != 0.0);  // the forced run did include the force
}

// ---- Sub-models (flight/terms.hpp): composition, contributions, extension ----

TEST_CASE("sub-models: the right-hand side holds exactly the active terms, in eq-14 order", "[flight][forces]") {
  using Names = std::vector<std::string>;
  Scene s = sand_log_law();
  CHECK(SaltationModel(s).terms() == Names{"submerged weight", "drag", "lift"});  // Du/Dt = 0: mass only
  Scene turbulent = s;
  turbulent.flow.turbulence = Turbulence::NezuNakagawa;
  CHECK(SaltationModel(turbulent).terms() == Names{"submerged weight", "drag", "lift", "added mass"});
  s.forces.basset = BassetMode::On;
  s.grain_collisions.mode = GrainCollisionMode::MeanForce;
  s.grain_collisions.concentration = 0.05;
  s.grain_collisions.relative_speed = 0.035;
  CHECK(SaltationModel(s).terms() ==
        Names{"submerged weight", "drag", "lift", "grain collisions", "basset"});
  s.grain_collisions.mode = GrainCollisionMode::Stochastic;  // an event, not a term
  CHECK(SaltationModel(s).terms() == Names{"submerged weight", "drag", "lift", "basset"});
  Scene u = uniform_stokes(1e-6);  // no lift in uniform flow
  CHECK(SaltationModel(u).terms() == Names{"submerged weight", "drag"});
  u.forces.drag = DragLaw::None;
  u.forces.added_mass_coefficient = 0.0;
  u.forces.basset = BassetMode::On;  // off without drag
  CHECK(SaltationModel(u).terms() == Names{"submerged weight"});

  // Every term the right-hand side holds is reported active by select_forces, and vice versa
  // (stochastic collisions and Magnus aside).
  for (const Scene& scene : {sand_log_law(), turbulent, s, u}) {
    const Names rhs = SaltationModel(scene).terms();
    for (const ForceTerm& t : force_terms(scene)) {
      const bool in_rhs = std::find(rhs.begin(), rhs.end(), t.name) != rhs.end();
      const bool event = t.name == "grain collisions" && scene.grain_collisions.mode == GrainCollisionMode::Stochastic;
      INFO(t.name << ": " << t.reason);
      CHECK(in_rhs == (t.active && !event));
    }
  }
}

TEST_CASE("sub-models: the standard drag term is (3/4) C_D(Re) |u_r| u_r of drag_coefficient()", "[flight][forces]") {
  flight::Params p{};
  p.reynolds = 25.0;  // U D / nu
  p.stokes = 18.0 / p.reynolds;
  const flight::StandardDrag standard(p);
  const flight::StokesDrag stokes(p);
  const UniformFlow flow{0.0};
  for (const double mag : {1e-3, 0.1, 1.0, 10.0, 400.0}) {
    const double urx = 0.8 * mag, ury = -0.6 * mag;
    const flight::Point<UniformFlow> point{flow, nullptr, 1.0, -urx, -ury, urx, ury, 0.0, 0.0};
    double ax = 0.0, ay = 0.0;
    standard.add(point, ax, ay);
    const double c = 0.75 * drag_coefficient(DragLaw::Standard, p.reynolds * mag) * mag;
    CHECK(ax == Approx(c * urx).epsilon(1e-12));
    CHECK(ay == Approx(c * ury).epsilon(1e-12));
    ax = ay = 0.0;
    stokes.add(point, ax, ay);
    const double cs = 0.75 * drag_coefficient(DragLaw::Stokes, p.reynolds * mag) * mag;
    CHECK(ax == Approx(cs * urx).epsilon(1e-12));
    CHECK(ay == Approx(cs * ury).epsilon(1e-12));
  }
}

namespace {
// The drag term on 8 lanes of |u_r| from 0 to 400 against its scalar form, to 1e-14, finite at u_r = 0; then the
// scalar form against (3/4) C_D(Re) |u_r| u_r of drag_coefficient(law, Re, shape) to 1e-12 (|u_r| >= 1e-3).
template <class Drag>
void check_drag_term(const flight::Params& p, DragLaw law, const GrainShape& shape) {
  const Drag drag(p);
  const UniformFlow flow{0.0};
  const double mags[8] = {0.0, 1e-300, 1e-200, 1e-3, 0.1, 1.0, 10.0, 400.0};
  Lane<8> urx, ury, zero(0.0), ax(0.0), ay(0.0);
  for (int j = 0; j < 8; ++j) urx[j] = 0.8 * mags[j], ury[j] = -0.6 * mags[j];
  const flight::Point<UniformFlow, Lane<8>> lanes{flow, nullptr, zero, -urx, -ury, urx, ury, zero, zero};
  drag.add(lanes, ax, ay);
  for (int j = 0; j < 8; ++j) {
    const flight::Point<UniformFlow> point{flow, nullptr, 1.0, -urx[j], -ury[j], urx[j], ury[j], 0.0, 0.0};
    double sx = 0.0, sy = 0.0;
    drag.add(point, sx, sy);
    INFO("|u_r| = " << mags[j]);
    CHECK(std::isfinite(ax[j]));
    CHECK(ax[j] == Approx(sx).epsilon(1e-14).margin(1e-300));
    CHECK(ay[j] == Approx(sy).epsilon(1e-14).margin(1e-300));
    if (mags[j] < 1e-3) continue;
    const double c = 0.75 * drag_coefficient(law, p.reynolds * mags[j], shape) * mags[j];
    CHECK(sx == Approx(c * urx[j]).epsilon(1e-12));
    CHECK(sy == Approx(c * ury[j]).epsilon(1e-12));
  }
}

flight::Params drag_params() {
  flight::Params p{};
  p.reynolds = 25.0;
  p.stokes = 18.0 / p.reynolds;
  return p;
}
}  // namespace

TEST_CASE("sub-models: the lanes' standard drag (one division) is the scalar term to 1e-14, also at u_r = 0",
          "[flight][forces][lanes]") {
  check_drag_term<flight::StandardDrag>(drag_params(), DragLaw::Standard, {});
}

TEST_CASE("sub-models: the camenen term is (3/4) C_D(Re) |u_r| u_r of drag_coefficient(), in lanes to 1e-14",
          "[flight][forces][lanes][camenen]") {
  flight::Params p = drag_params();
  const GrainShape shape{0.6, 3.0};
  p.camenen = camenen_fit(shape);
  check_drag_term<flight::CamenenDrag>(p, DragLaw::Camenen, shape);
}

TEST_CASE("sub-models: the lanes' lift profile (two logs, one division) is the scalar log law to 1e-14",
          "[flight][forces][lanes]") {
  const Scene scene = testing::sand_log_law();
  const flight::FlightSetup m = flight::make_flight_setup(scene);
  const LogLawFlow flow = make_log_law(scene, m.U);
  const double heights[8] = {-flow.zero_plane - 2.0, -flow.zero_plane, -0.3, 0.0, 0.5, 3.0, flow.top, flow.top + 5.0};
  Lane<8> ya, yb, ua, ub;
  for (int j = 0; j < 8; ++j) ya[j] = heights[j] + 0.5, yb[j] = heights[j] - 0.5;
  flow.velocity_pair(ya, yb, ua, ub);
  for (int j = 0; j < 8; ++j) {
    INFO("y = " << heights[j]);
    CHECK(ua[j] == Approx(flow.velocity(ya[j])).epsilon(1e-14).margin(1e-15));
    CHECK(ub[j] == Approx(flow.velocity(yb[j])).epsilon(1e-14).margin(1e-15));
  }
}

namespace {
// A drag law defined outside the registry (as a new law would be, before its registration):
// constant C_D, i.e. dv/dt = -g' - k |v| v in still fluid, with terminal speed w = sqrt(g'/k).
struct ConstantCdDrag : flight::DragTerm<DragLaw::None> {
  static constexpr double cd = 0.5;
  explicit ConstantCdDrag(const flight::Params&) {}
  template <class P, class V>
  void add(const P& p, V& ax, V& ay) const {
    using std::sqrt;
    const V c = 0.75 * cd * sqrt(p.urx * p.urx + p.ury * p.ury);
    ax += c * p.urx;
    ay += c * p.ury;
  }
};
}  // namespace

TEST_CASE("sub-models: a new drag law composes with the flight loop: quadratic-drag closed form", "[flight][forces]") {
  // Vertical launch at v0: apex H = (w^2 / 2g') ln(1 + v0^2/w^2), impact speed v0 w / sqrt(v0^2 + w^2).
  Scene s = uniform_stokes(1e-10);
  s.flow.velocity = 0.0;
  s.forces.added_mass_coefficient = 0.5;
  const flight::FlightSetup setup = flight::make_flight_setup(s);
  using Sys = flight::System<UniformFlow, flight::SubmergedWeight, ConstantCdDrag, flight::FluidAcceleration>;
  const Sys sys = testing::make_system<Sys>(UniformFlow{0.0}, setup.params);
  Engine engine = make_stream(1, 0);
  int samples = 0;
  const TrajectoryObserver count = [&](const TrajectorySample&) { ++samples; };
  const double v0 = 1.0;
  const Flight f = testing::fly(setup, sys, {Vec2(0.0, v0), &engine, nullptr, {}, &count, 0});
  REQUIRE(f.status == FlightStatus::Landed);
  const double sg = s.sediment.density / s.fluid.density, D = s.sediment.diameter;
  const double g_eff = (sg - 1.0) * s.fluid.gravity / (sg + 0.5), k = 0.75 * ConstantCdDrag::cd / (D * (sg + 0.5));
  const double w2 = g_eff / k;
  CHECK(f.height == Approx(w2 / (2.0 * g_eff) * std::log1p(v0 * v0 / w2)).epsilon(1e-8));
  CHECK(f.impact_velocity.y() == Approx(-v0 * std::sqrt(w2 / (v0 * v0 + w2))).epsilon(1e-8));
  CHECK(std::abs(f.impact_velocity.x()) < 1e-15);
  CHECK(samples == static_cast<int>(f.steps) + 1);
}

TEST_CASE("grain collisions: the stochastic mode's mean velocity change per unit time is the mean force", "[flight][collisions]") {
  Scene s = sand_log_law();
  s.grain_collisions.mode = GrainCollisionMode::MeanForce;
  s.grain_collisions.concentration = 0.05;
  for (FrictionLaw law : {FrictionLaw::Paper, FrictionLaw::Coulomb}) {
    s.grain_collisions.contact = ContactLaw{0.8, 0.3, law};
    const flight::FlightSetup m = flight::make_flight_setup(s);
    REQUIRE(flight::MeanCollisionForce::active(m));
    Engine engine = make_stream(5, law == FrictionLaw::Paper ? 0 : 1);
    for (const Vec2& state : {Vec2(3.0, 1.5), Vec2(4.0, -2.0)}) {
      const int n = 100000;
      double sx = 0, sy = 0, sxx = 0, syy = 0;
      for (int i = 0; i < n; ++i) {
        double u = state.x(), v = state.y();
        flight::stochastic_collision(u, v, s.grain_collisions.contact, engine);
        sx += u - state.x(), sy += v - state.y();
        sxx += (u - state.x()) * (u - state.x()), syy += (v - state.y()) * (v - state.y());
      }
      // Mean jump / t_mft against the term's acceleration: its force per unit v times v, divided by eq 14's mass.
      const Vec2 mean_rate(sx / n / m.mean_free_time, sy / n / m.mean_free_time);
      const Vec2 accel = m.params.mean_force * state.y() * m.params.inv_mass;
      const double ex = std::sqrt(sxx / n - sx * sx / n / n) / std::sqrt(double(n)) / m.mean_free_time;
      const double ey = std::sqrt(syy / n - sy * sy / n / n) / std::sqrt(double(n)) / m.mean_free_time;
      INFO("law " << to_string(law) << ", v = " << state.y() << ": stochastic " << mean_rate.transpose()
                  << ", mean force " << accel.transpose());
      CHECK(std::abs(mean_rate.y() - accel.y()) < 4.0 * ey);
      CHECK(std::abs(mean_rate.x() - accel.x()) < 4.0 * ex + 1e-12 * std::abs(accel.y()));
      CHECK(std::abs(accel.y()) > 100.0 * ey);  // the test resolves the force
    }
  }
}
