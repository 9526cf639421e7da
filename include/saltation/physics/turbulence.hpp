#pragma once
// Near-bed turbulence of open-channel flow as the fluid velocity seen along a path (docs/model.md,
// "Turbulence"), in the flight's scaled units: heights y / D from the bed crest, velocities / U, time / (D/U).
//
// Intensities: Nezu & Nakagawa (1993) for open channels, sigma_u = 2.30 u* e^-xi, sigma_v = 1.27 u* e^-xi,
// xi = z / h (z from the log law's zero plane, h its distance to the surface); Reynolds stress
// -<u'v'> = u*^2 (1 - xi) (linear total stress). Lagrangian time T_L = nu_t / sigma_v^2 with the parabolic
// eddy viscosity nu_t = kappa u* z (1 - xi) of the log law and the linear stress (Schmidt number 1).
// Vertical: Thomson's (1987) well-mixed Langevin model for Gaussian inhomogeneous turbulence, in the variable
// w = v'/sigma_v:  dw = (-w / T_L + dsigma_v/dy) dt + sqrt(2 / T_L) dW.
// Streamwise: u' = sigma_u (rho w + sqrt(1 - rho^2) c), c an independent Ornstein-Uhlenbeck process with the
// same T_L, rho = <u'v'> / (sigma_u sigma_v).
// The process is sampled every sample_interval(y) = min(tau_eta, T_L / 2), tau_eta = sqrt(nu / eps) the
// Kolmogorov time (eps = u*^3 (1 - xi) / (kappa z), production = dissipation), and linearly interpolated between
// samples: the forcing is continuous, its time derivative (the fluid acceleration) is constant between samples,
// with variance ~ C0 eps / tau_eta, Kolmogorov's scaling.
#include <algorithm>
#include <cmath>

#include "saltation/core/vec.hpp"
#include "saltation/numerics/lane_math.hpp"
#include "saltation/numerics/random.hpp"

namespace saltation {

struct OpenChannelTurbulence {
  static constexpr double intensity_u = 2.30, intensity_v = 1.27, decay = 1.0;  // Nezu & Nakagawa (1993)
  static constexpr double xi_max = 0.95;  // T_L, eps and rho are evaluated at most here (T_L -> 0 at the surface)

  double shear;       // u* / U
  double kappa;       // von Karman constant
  double zero_plane;  // d / D
  double top;         // H / D, the water surface above the crest
  double viscosity;   // nu / (U D)

  // The profiles and their height derivatives at y, from one exponential (the flight's right-hand side), for
  // double (std::exp) or Lane<W> (fast_exp, one per lane vector: the same bits at every width).
  template <class T>
  struct LocalOf {
    T sigma_u, sigma_v, dsigma_u_dy, dsigma_v_dy, correlation, dcorrelation_dy;
  };
  using Local = LocalOf<double>;
  template <class T>
  [[gnu::always_inline]] inline LocalOf<T> local(const T& y) const;

  // z = y + d, at least 1e-3 (the zero plane is never reached by a centre)
  double height(double y) const { return std::max(y + zero_plane, 1e-3); }
  double xi(double y) const { return xi_at(y); }  // z / (H + d), in (0, 1]
  double sigma_u(double y) const { return sigma_u_at(y); }
  // sigma_u = intensity_u u* e^-xi for double or Lane<W>.
  template <class T>
  [[gnu::always_inline]] T sigma_u_at(const T& y) const { return intensity_u * shear * rhs_exp(-decay * xi_at(y)); }
  // sigma_u at ya and yb (the lift's top and bottom): rhs_exp_pair, one division for both in lanes.
  template <class T>
  [[gnu::always_inline]] void sigma_u_pair(const T& ya, const T& yb, T& sa, T& sb) const {
    rhs_exp_pair(T(-decay * xi_at(ya)), T(-decay * xi_at(yb)), sa, sb);
    sa = intensity_u * shear * sa;
    sb = intensity_u * shear * sb;
  }
  // xi(y) for double or Lane<W>.
  template <class T>
  [[gnu::always_inline]] T xi_at(const T& y) const { return lane_min(lane_max(y + zero_plane, T(1e-3)) / (top + zero_plane), T(1.0)); }
  double sigma_v(double y) const;
  double dsigma_u_dy(double y) const;
  double dsigma_v_dy(double y) const;
  double correlation(double y) const;       // rho = <u'v'> / (sigma_u sigma_v), negative
  double dcorrelation_dy(double y) const;
  double lagrangian_time(double y) const;   // T_L
  double dissipation(double y) const;       // eps
  double kolmogorov_time(double y) const;   // tau_eta
  double sample_interval(double y) const;   // min(tau_eta, T_L / 2)
};

// rho = -u*^2 S / (sigma_u sigma_v), S = 1 - min(xi, xi_max), so d ln|rho| / dxi = S'/S + 2 decay.
template <class T>
inline OpenChannelTurbulence::LocalOf<T> OpenChannelTurbulence::local(const T& y) const {
  const double span = top + zero_plane;
  const T x = xi_at(y);
  const T e = rhs_exp(-decay * x), su = intensity_u * shear * e, sv = intensity_v * shear * e;
  const T stress = 1.0 - lane_min(x, T(xi_max)), rho = -shear * shear * stress / (su * sv);
  const T dxi = select(x < 1.0, T(1.0 / span), T(0.0));
  const T dlog_stress = select(x < xi_max, -1.0 / stress, T(0.0));
  return {su, sv, -decay * su * dxi, -decay * sv * dxi, rho, rho * (dlog_stress + 2.0 * decay) * dxi};
}

// The normalised state of the fluid seen: w = v' / sigma_v and the independent streamwise part c.
struct FluidSample {
  double w = 0.0, c = 0.0;
};

// (u', v') at height y for the normalised state s.
Vec2 fluctuation(const OpenChannelTurbulence& t, const FluidSample& s, double y);

// A sample of the stationary distribution (w, c independent standard normal).
FluidSample stationary_sample(Engine& engine);

// The exact Ornstein-Uhlenbeck update over dt with the coefficients frozen at y:
//   w' = a w + (1 - a) T_L dsigma_v/dy + sqrt(1 - a^2) N1,  c' = a c + sqrt(1 - a^2) N2,  a = exp(-dt / T_L).
FluidSample advance(const OpenChannelTurbulence& t, const FluidSample& s, double y, double dt, Engine& engine);

// The Ornstein-Uhlenbeck factors over dt = x T_L: a = e^-x, m = e^-x - 1 (so that (1 - a) = -m) and
// noise = sqrt(1 - a^2), from one expm1 (expm1_half for x <= 1/2, a path's range).
struct OuFactors {
  double a, m, noise;
};
OuFactors ou_factors(double x);

// e^y - 1 for y in [-1/2, 0] by a polynomial, within 1.5 ulp, at a third of std::expm1's cost.
double expm1_half(double y);

// The fluid seen along a path: samples `from` at time t_from and `to` at t_to, interpolated linearly between.
// Times are relative to the current hop's start; carried from hop to hop (and through a rest) by shift().
struct FluidPath {
  FluidSample from, to;
  double t_from = 0.0, t_to = 0.0;

  // Interpolated normalised state at t in [t_from, t_to], and its (constant) rate of change.
  FluidSample at(double t) const;
  FluidSample rate() const {  // inline: the lanes take it once per sample
    const double span = t_to - t_from;
    return span > 0.0 ? FluidSample{(to.w - from.w) / span, (to.c - from.c) / span} : FluidSample{};
  }
  // The next interval: `to` becomes `from`, a new `to` is drawn at the position y reached at t_to. Returns the
  // profiles at y (t.local(y)), which the lanes' after_fluid_sample needs too.
  OpenChannelTurbulence::Local next(const OpenChannelTurbulence& t, double y, Engine& engine);
  // Re-bases times on a new origin t0 (the end of a hop becomes the start of the next).
  void shift(double t0);
};

// A path started at time 0 at height y: a stationary sample, then the first interval.
FluidPath start_fluid_path(const OpenChannelTurbulence& t, double y, Engine& engine);

}  // namespace saltation
