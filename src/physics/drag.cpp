#include "saltation/physics/drag.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <boost/math/tools/roots.hpp>

#include "saltation/core/constants.hpp"

namespace saltation {

namespace {
// C_D Re^2, finite at Re = 0, so the settling root can be bracketed from 0.
double drag_times_re2(const GrainInFluid& g, double re) {
  return re > 0.0 ? drag_coefficient(g.drag, re, g.shape) * re * re : 0.0;
}
}  // namespace

CamenenFit camenen_fit(const GrainShape& shape) {
  const double P = shape.powers, sine = std::sin(pi * shape.corey / 2.0), flat = 1.0 - sine;
  return {24.0 + 100.0 * std::pow(flat, 2.1 + 0.06 * P), 0.39 + 0.22 * (6.0 - P) + 20.0 * std::pow(flat, 1.75 + 0.35 * P),
          (1.2 + 0.12 * P) * std::pow(sine, 0.47)};
}

double drag_coefficient(DragLaw law, double re, const GrainShape& shape) {
  switch (law) {
    case DragLaw::Camenen: {
      const CamenenFit f = camenen_fit(shape);
      return std::pow(std::pow(f.A / re, 1.0 / f.m) + std::pow(f.B, 1.0 / f.m), f.m);
    }
    case DragLaw::Standard: {
      // Clift & Gauvin (1971), within ~6% of the standard curve for Re < 3e5 (Clift, Grace & Weber 1978); one
      // log and two exps for the two powers (a resting grain's force takes this per fluid sample).
      const double lre = std::log(re);
      return 24.0 / re * (1.0 + 0.15 * std::exp(0.687 * lre)) + 0.42 / (1.0 + 42500.0 * std::exp(-1.16 * lre));
    }
    case DragLaw::Stokes: return 24.0 / re;
    case DragLaw::None: return 0.0;
  }
  return 0.0;
}

double settling_velocity(const GrainInFluid& g) {
  if (g.drag == DragLaw::None) return std::numeric_limits<double>::infinity();
  const double D = g.diameter, nu = g.kinematic_viscosity;
  const double R = g.density_ratio - 1.0;
  // Weight = drag:  C_D(Re) Re^2 = (4/3) R g D^3 / nu^2; C_D >= 24/Re (camenen: A/Re, A >= 24) bounds Re by the
  // Stokes root.
  // A grain lighter than the fluid rises: same balance with |R|, negative sign.
  const double target = 4.0 / 3.0 * std::abs(R) * g.gravity * D * D * D / (nu * nu);
  const double re_stokes = target / 24.0;
  if (g.drag == DragLaw::Stokes || target == 0.0) return std::copysign(re_stokes * nu / D, R);
  const auto f = [&](double re) { return drag_times_re2(g, re) - target; };
  std::uintmax_t iters = 200;
  const auto root = boost::math::tools::toms748_solve(f, 0.0, re_stokes, -target, f(re_stokes),
                                                      boost::math::tools::eps_tolerance<double>(52), iters);
  return std::copysign(0.5 * (root.first + root.second) * nu / D, R);
}

double drag_correction(const GrainInFluid& g) {
  const double re = std::abs(settling_velocity(g)) * g.diameter / g.kinematic_viscosity;
  return re > 0.0 ? drag_coefficient(g.drag, re, g.shape) * re / 24.0 : 1.0;
}

double response_time(const GrainInFluid& g) {
  if (g.drag == DragLaw::None) return std::numeric_limits<double>::infinity();
  const double D = g.diameter, nu = g.kinematic_viscosity;
  const double density_ratio = g.density_ratio + g.added_mass_coefficient;
  return density_ratio * D * D / (18.0 * nu * drag_correction(g));
}

}  // namespace saltation
