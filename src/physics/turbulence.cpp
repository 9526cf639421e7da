#include "saltation/physics/turbulence.hpp"

#include <algorithm>
#include <cmath>
#include <boost/random/normal_distribution.hpp>

namespace saltation {

namespace {
double standard_normal(Engine& engine) { return boost::random::normal_distribution<double>(0.0, 1.0)(engine); }

// T_L = nu_t / sigma_v^2 at y for the given sigma_v.
double lagrangian_time_for(const OpenChannelTurbulence& t, double y, double sv) {
  const double eddy_viscosity = t.kappa * t.shear * t.height(y) * (1.0 - std::min(t.xi(y), t.xi_max));
  return eddy_viscosity / (sv * sv);
}

// The Ornstein-Uhlenbeck coefficients frozen at y, from one evaluation of the profiles (a draw needs T_L twice).
struct Frozen {
  double tl, dsigma_v_dy;
};
Frozen frozen_at(const OpenChannelTurbulence& t, double y) {
  const OpenChannelTurbulence::Local l = t.local(y);
  return {lagrangian_time_for(t, y, l.sigma_v), l.dsigma_v_dy};
}

FluidSample advance_frozen(const Frozen& f, const FluidSample& s, double dt, Engine& engine) {
  const double tl = f.tl;
  const OuFactors k = ou_factors(dt / tl);
  FluidSample out;
  out.w = k.a * s.w - k.m * tl * f.dsigma_v_dy + k.noise * standard_normal(engine);
  out.c = k.a * s.c + k.noise * standard_normal(engine);
  return out;
}
}  // namespace

OuFactors ou_factors(double x) {
  // One expm1 for all three: e^-x = 1 + m and 1 - e^-2x = -m (2 + m), without cancellation since m is in (-1, 0].
  // a = 1 + m is exact to an ulp of 1: relative for x <= 1/2 (a path's dt <= T_L / 2), where a >= 0.6.
  const double m = std::expm1(-x);
  return {1.0 + m, m, std::sqrt(-m * (2.0 + m))};
}

double OpenChannelTurbulence::sigma_v(double y) const { return local(y).sigma_v; }

double OpenChannelTurbulence::dsigma_u_dy(double y) const { return local(y).dsigma_u_dy; }

double OpenChannelTurbulence::dsigma_v_dy(double y) const { return local(y).dsigma_v_dy; }

double OpenChannelTurbulence::correlation(double y) const { return local(y).correlation; }

double OpenChannelTurbulence::dcorrelation_dy(double y) const { return local(y).dcorrelation_dy; }

double OpenChannelTurbulence::lagrangian_time(double y) const { return lagrangian_time_for(*this, y, sigma_v(y)); }

double OpenChannelTurbulence::dissipation(double y) const {
  return shear * shear * shear * (1.0 - std::min(xi(y), xi_max)) / (kappa * height(y));
}

double OpenChannelTurbulence::kolmogorov_time(double y) const { return std::sqrt(viscosity / dissipation(y)); }

double OpenChannelTurbulence::sample_interval(double y) const {
  return std::min(kolmogorov_time(y), 0.5 * lagrangian_time(y));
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

FluidSample advance(const OpenChannelTurbulence& t, const FluidSample& s, double y, double dt, Engine& engine) {
  return advance_frozen(frozen_at(t, y), s, dt, engine);
}

FluidSample FluidPath::at(double t) const {
  const double f = t_to > t_from ? (t - t_from) / (t_to - t_from) : 0.0;
  return {from.w + f * (to.w - from.w), from.c + f * (to.c - from.c)};
}

void FluidPath::next(const OpenChannelTurbulence& t, double y, Engine& engine) {
  const Frozen f = frozen_at(t, y);
  const double dt = std::min(t.kolmogorov_time(y), 0.5 * f.tl);  // sample_interval(y)
  from = to;
  to = advance_frozen(f, from, dt, engine);
  t_from = t_to;
  t_to += dt;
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
