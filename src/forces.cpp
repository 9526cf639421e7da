#include "saltation/forces.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/roots.hpp>

namespace saltation {

namespace {
constexpr double pi = boost::math::constants::pi<double>();
constexpr double infinity = std::numeric_limits<double>::infinity();

// C_D Re^2, finite at Re = 0, so the settling root can be bracketed from 0.
double drag_times_re2(DragLaw law, double re) { return re > 0.0 ? drag_coefficient(law, re) * re * re : 0.0; }

// Drag over Stokes drag, C_D Re / 24, at the settling Reynolds number (1 in the Stokes limit).
double drag_correction(const Scene& s) {
  const double re = std::abs(settling_velocity(s)) * s.sediment.diameter / s.fluid.kinematic_viscosity;
  return re > 0.0 ? drag_coefficient(s.forces.drag, re) * re / 24.0 : 1.0;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
}  // namespace

double drag_coefficient(DragLaw law, double re) {
  switch (law) {
    case DragLaw::Standard:
      // Clift & Gauvin (1971), within ~6% of the standard curve for Re < 3e5 (Clift, Grace & Weber 1978).
      return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) + 0.42 / (1.0 + 42500.0 * std::pow(re, -1.16));
    case DragLaw::Stokes: return 24.0 / re;
    case DragLaw::None: return 0.0;
  }
  return 0.0;
}

double settling_velocity(const Scene& s) {
  if (s.forces.drag == DragLaw::None) return infinity;
  const double D = s.sediment.diameter, nu = s.fluid.kinematic_viscosity;
  const double R = s.sediment.density / s.fluid.density - 1.0;
  // Weight = drag:  C_D(Re) Re^2 = (4/3) R g D^3 / nu^2; C_D >= 24/Re bounds Re by the Stokes root.
  // A grain lighter than the fluid rises: same balance with |R|, negative sign.
  const double target = 4.0 / 3.0 * std::abs(R) * s.fluid.gravity * D * D * D / (nu * nu);
  const double re_stokes = target / 24.0;
  if (s.forces.drag == DragLaw::Stokes || target == 0.0) return std::copysign(re_stokes * nu / D, R);
  const auto f = [&](double re) { return drag_times_re2(s.forces.drag, re) - target; };
  std::uintmax_t iters = 200;
  const auto root = boost::math::tools::toms748_solve(f, 0.0, re_stokes, -target, f(re_stokes),
                                                      boost::math::tools::eps_tolerance<double>(52), iters);
  return std::copysign(0.5 * (root.first + root.second) * nu / D, R);
}

double response_time(const Scene& s) {
  if (s.forces.drag == DragLaw::None) return infinity;
  const double D = s.sediment.diameter, nu = s.fluid.kinematic_viscosity;
  const double correction = drag_correction(s);
  const double density_ratio = s.sediment.density / s.fluid.density + s.forces.added_mass_coefficient;
  return density_ratio * D * D / (18.0 * nu * correction);
}

double scene_mean_free_time(const Scene& s) {
  const double speed = s.grain_collisions.relative_speed > 0.0 ? s.grain_collisions.relative_speed
                                                                : s.flow.shear_velocity;
  return mean_free_time(s.grain_collisions.concentration, s.sediment.diameter, speed);
}

double basset_drag_ratio(const Scene& s) {
  if (s.forces.drag == DragLaw::None) return infinity;
  // F_B ~ (3/2) D^2 sqrt(pi rho mu) w / sqrt(T) against F_D = 3 pi mu D w f, with T = t_r:
  // ratio = D / (2 f sqrt(pi nu t_r)), f = C_D Re / 24 at the settling Reynolds number.
  const double D = s.sediment.diameter, nu = s.fluid.kinematic_viscosity;
  return D / (2.0 * drag_correction(s) * std::sqrt(pi * nu * response_time(s)));
}

ForceSelection select_forces(const Scene& s) {
  ForceSelection sel;
  auto& t = sel.terms;
  t.push_back({"submerged weight", true, "always"});

  sel.drag = s.forces.drag != DragLaw::None;
  t.push_back({"drag", sel.drag,
               s.forces.drag == DragLaw::Standard ? "standard curve (Clift-Gauvin)"
               : s.forces.drag == DragLaw::Stokes ? "stokes (C_D = 24/Re)"
                                                  : "forces.drag = none"});

  if (s.forces.lift == LiftLaw::None) {
    t.push_back({"lift", false, "forces.lift = none"});
  } else if (s.forces.lift_coefficient == 0.0) {
    t.push_back({"lift", false, "forces.lift_coefficient = 0"});
  } else if (s.flow.profile == Profile::Uniform) {
    t.push_back({"lift", false, "uniform flow: no velocity difference across the grain"});
  } else {
    sel.lift = true;
    t.push_back({"lift", true, "wiberg-smith, C_L = " + fmt(s.forces.lift_coefficient)});
  }

  t.push_back({"magnus", false, "needs rotation, which the collision model omits"});

  sel.added_mass = s.forces.added_mass_coefficient != 0.0;
  t.push_back({"added mass", sel.added_mass,
               sel.added_mass ? "C_m = " + fmt(s.forces.added_mass_coefficient) : "forces.added_mass_coefficient = 0"});

  switch (s.forces.basset) {
    case BassetMode::Off: t.push_back({"basset", false, "forces.basset = off"}); break;
    case BassetMode::On: sel.basset = true; t.push_back({"basset", true, "forces.basset = on"}); break;
    case BassetMode::Auto: {
      const double ratio = basset_drag_ratio(s);
      sel.basset = ratio >= basset_auto_threshold;
      t.push_back({"basset", sel.basset,
                   "auto: estimated |F_B|/|F_D| = " + fmt(ratio) + (sel.basset ? " >= " : " < ") +
                       fmt(basset_auto_threshold)});
      break;
    }
  }
  if (sel.basset && !sel.drag) {
    sel.basset = false;
    t.back() = {"basset", false, "drag is off (the history force is the unsteady part of viscous drag)"};
  }

  const double mft = scene_mean_free_time(s);
  sel.regime = classify_regime(s.grain_collisions.concentration, response_time(s), mft);
  const auto mode = s.grain_collisions.mode;
  if (mode == GrainCollisionMode::None) {
    t.push_back({"grain collisions", false, "grain_collisions.mode = none"});
  } else if (sel.regime == CollisionRegime::Dilute) {
    t.push_back({"grain collisions", false,
                 "dilute regime (C = " + fmt(s.grain_collisions.concentration) + " < 1e-3): skipped"});
  } else {
    sel.grain_collisions = true;
    t.push_back({"grain collisions", true,
                 std::string(mode == GrainCollisionMode::MeanForce ? "mean-force (eq 16)" : "stochastic") + ", " +
                     to_string(sel.regime) + " regime, t_mft = " + fmt(mft) + " s"});
  }
  return sel;
}

BassetKernel basset_kernel() {
  BassetKernel k{};
  const double u0 = std::log(20.0), step = 1.0, norm = step / std::sqrt(pi);
  for (std::size_t i = 0; i < BassetKernel::modes; ++i) {
    const double u = u0 - step * static_cast<double>(i);
    k.rate[i] = std::exp(u);
    k.weight[i] = norm * std::exp(0.5 * u);
  }
  // Nodes below the slowest: pi^-1/2 int_{-inf}^{u_min - step/2} e^{u/2} du.
  const double u_min = u0 - step * static_cast<double>(BassetKernel::modes - 1);
  k.constant = 2.0 / std::sqrt(pi) * std::exp(0.5 * (u_min - 0.5 * step));
  for (double u = u0 + step; u < 80.0; u += step) k.fast += norm * std::exp(-0.5 * u);  // w/lambda = norm e^{-u/2}
  return k;
}

double basset_step_response(const BassetKernel& k, double t) {
  double sum = k.constant * t + k.fast;
  for (std::size_t i = 0; i < BassetKernel::modes; ++i) sum += k.weight[i] * -std::expm1(-k.rate[i] * t) / k.rate[i];
  return sum;
}

std::vector<ForceTerm> force_terms(const Scene& scene) { return select_forces(scene).terms; }

}  // namespace saltation
