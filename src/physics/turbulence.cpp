#include "saltation/physics/turbulence.hpp"

#include <algorithm>
#include <cmath>
#include <boost/random/normal_distribution.hpp>

namespace saltation {

namespace {
double standard_normal(Engine& engine) { return boost::random::normal_distribution<double>(0.0, 1.0)(engine); }

// T_L = nu_t / sigma_v^2 and eps at y for the given sigma_v, from one xi and height (tau_eta = sqrt(nu / eps)).
struct TimeScales {
  double tl, dissipation;
};
TimeScales time_scales(const OpenChannelTurbulence& t, double y, double sv) {
  const double z = t.height(y), stress = 1.0 - std::min(t.xi(y), t.xi_max);
  const double eddy_viscosity = t.kappa * t.shear * z * stress;
  return {eddy_viscosity / (sv * sv), t.shear * t.shear * t.shear * stress / (t.kappa * z)};
}

// min(tau_eta, T_L / 2) without the root where nu / eps exceeds (T_L / 2)^2 beyond round-off (most samples): the
// same value and the same choice as std::min(sqrt(nu / eps), T_L / 2), which `half` reports.
double interval(const OpenChannelTurbulence& t, const TimeScales& s, bool& half) {
  const double h = 0.5 * s.tl;
  const double tau = t.viscosity > s.dissipation * h * h * (1.0 + 1e-15) ? h : std::sqrt(t.viscosity / s.dissipation);
  half = !(tau < h);
  return half ? h : tau;
}
}  // namespace

double expm1_half(double y) {
  // e^y - 1 = y + y^2 Q(y), Q the Taylor series of (e^y - 1 - y) / y^2 to y^12 (truncation < 0.45 ulp at y = -1/2),
  // by Estrin's scheme; y exact, so the rounding is that of the small correction y^2 Q (|y^2 Q| < |y| / 3).
  constexpr double c[13] = {1.0 / 2,          1.0 / 6,           1.0 / 24,           1.0 / 120,         1.0 / 720,
                            1.0 / 5040,       1.0 / 40320,       1.0 / 362880,       1.0 / 3628800,     1.0 / 39916800,
                            1.0 / 479001600,  1.0 / 6227020800., 1.0 / 87178291200.};
  const double y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
  const double q0 = (c[0] + c[1] * y) + (c[2] + c[3] * y) * y2, q1 = (c[4] + c[5] * y) + (c[6] + c[7] * y) * y2;
  const double q2 = (c[8] + c[9] * y) + (c[10] + c[11] * y) * y2;
  return y + y2 * ((q0 + q1 * y4) + (q2 + c[12] * y4) * y8);
}

OuFactors ou_factors(double x) {
  // One expm1 for all three: e^-x = 1 + m and 1 - e^-2x = -m (2 + m), without cancellation since m is in (-1, 0].
  // a = 1 + m is exact to an ulp of 1: relative for x <= 1/2 (a path's dt <= T_L / 2), where a >= 0.6.
  const double m = x <= 0.5 ? expm1_half(-x) : std::expm1(-x);
  return {1.0 + m, m, std::sqrt(-m * (2.0 + m))};
}

double OpenChannelTurbulence::sigma_v(double y) const { return local(y).sigma_v; }

double OpenChannelTurbulence::dsigma_u_dy(double y) const { return local(y).dsigma_u_dy; }

double OpenChannelTurbulence::dsigma_v_dy(double y) const { return local(y).dsigma_v_dy; }

double OpenChannelTurbulence::correlation(double y) const { return local(y).correlation; }

double OpenChannelTurbulence::dcorrelation_dy(double y) const { return local(y).dcorrelation_dy; }

double OpenChannelTurbulence::lagrangian_time(double y) const { return time_scales(*this, y, sigma_v(y)).tl; }

double OpenChannelTurbulence::dissipation(double y) const { return time_scales(*this, y, 1.0).dissipation; }

double OpenChannelTurbulence::kolmogorov_time(double y) const { return std::sqrt(viscosity / dissipation(y)); }

double OpenChannelTurbulence::sample_interval(double y) const {
  bool half = false;
  return interval(*this, time_scales(*this, y, sigma_v(y)), half);
}

Vec2 fluctuation(const OpenChannelTurbulence& t, const FluidSample& s, double y) {
  const double rho = t.correlation(y);
  return Vec2(t.sigma_u(y) * (rho * s.w + std::sqrt(1.0 - rho * rho) * s.c), t.sigma_v(y) * s.w);
}

FluidSample stationary_sample(Engine& engine) {
  FluidSample s;
  s.w = standard_normal(engine);
  s.c = standard_normal(engine);
  return s;
}

FluidSample advance_by(const OuFactors& k, double tl, double dsigma_v_dy, const FluidSample& s, Engine& engine) {
  FluidSample out;
  out.w = k.a * s.w - k.m * tl * dsigma_v_dy + k.noise * standard_normal(engine);
  out.c = k.a * s.c + k.noise * standard_normal(engine);
  return out;
}

FluidSample advance(const OpenChannelTurbulence& t, const FluidSample& s, double y, double dt, Engine& engine) {
  const OpenChannelTurbulence::Local l = t.local(y);
  const double tl = time_scales(t, y, l.sigma_v).tl;
  return advance_by(ou_factors(dt / tl), tl, l.dsigma_v_dy, s, engine);
}

FluidSample FluidPath::at(double t) const {
  const double f = t_to > t_from ? (t - t_from) / (t_to - t_from) : 0.0;
  return {from.w + f * (to.w - from.w), from.c + f * (to.c - from.c)};
}

OpenChannelTurbulence::Local FluidPath::next(const OpenChannelTurbulence& t, double y, Engine& engine) {
  static const OuFactors at_half = ou_factors(0.5);  // dt = T_L / 2 (x = 1/2 exactly): 87 % of the default's samples
  const OpenChannelTurbulence::Local l = t.local(y);
  const TimeScales s = time_scales(t, y, l.sigma_v);
  bool half = false;
  const double dt = interval(t, s, half);  // sample_interval(y)
  from = to;
  to = advance_by(half ? at_half : ou_factors(dt / s.tl), s.tl, l.dsigma_v_dy, from, engine);
  t_from = t_to;
  t_to += dt;
  return l;
}

void FluidPath::shift(double t0) {
  t_from -= t0;
  t_to -= t0;
}

FluidPath start_fluid_path(const OpenChannelTurbulence& t, double y, Engine& engine) {
  FluidPath p;
  p.to = stationary_sample(engine);
  p.t_to = 0.0;
  p.next(t, y, engine);
  return p;
}

}  // namespace saltation
