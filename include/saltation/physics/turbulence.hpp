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

  // Precomputed from the above at construction (the profiles multiply, never divide, by H + d): 1 / (H + d), and
  // sigma_u(y +- 1/2) / sigma_u(y) = e^-+decay/(2 (H + d)) where no clamp of xi applies (the lift's top and bottom).
  double inverse_span = 1.0 / (top + zero_plane);
  double ratio_top = std::exp(-0.5 * decay * inverse_span), ratio_bottom = std::exp(0.5 * decay * inverse_span);

  // The profiles and their height derivatives at y, from one exponential and one division (the flight's
  // right-hand side), for double (std::exp) or Lane<W> (the same bits at every width); inv_q2 = 1 / (1 - rho^2).
  template <class T>
  struct LocalOf {
    T sigma_u, sigma_v, dsigma_u_dy, dsigma_v_dy, correlation, dcorrelation_dy, inv_q2;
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
  // sigma_u(y + 1/2) / sigma_u(y) and sigma_u(y - 1/2) / sigma_u(y) (the lift's top and bottom): the constant
  // ratios, and where a lane's xi is clamped at any of the three heights, e^-decay (xi(y +- 1/2) - xi(y)) for it.
  template <class T>
  [[gnu::always_inline]] void sigma_u_ratios(const T& y, T& ra, T& rb) const {
    const T ya = y + 0.5, yb = y - 0.5;
    const auto free = yb + zero_plane >= 1e-3 && (ya + zero_plane) * inverse_span <= 1.0;
    ra = ratio_top;
    rb = ratio_bottom;
    if (all_lanes(free)) return;
    const T x = xi_at(y);
    T ea, eb;
    rhs_exp_pair(T(-decay * (xi_at(ya) - x)), T(-decay * (xi_at(yb) - x)), ea, eb);
    ra = select(free, ra, ea);
    rb = select(free, rb, eb);
  }
  // xi(y) for double or Lane<W>.
  template <class T>
  [[gnu::always_inline]] T xi_at(const T& y) const { return lane_min(lane_max(y + zero_plane, T(1e-3)) * inverse_span, T(1.0)); }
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

// rho = -u*^2 S / (sigma_u sigma_v) = -S / A, A = I_u I_v e^2, S = 1 - min(xi, xi_max), so drho/dxi =
// 1/A (where xi < xi_max) + 2 decay rho. With e = N / D (rhs_exp_fraction), A = G / D^2 for G = I_u I_v N^2 and
// 1 - rho^2 = H / G^2 for H = G^2 - S^2 D^4 (S^2 / A^2 <= 0.22: no cancellation): one division, 1 / (D G H).
template <class T>
inline OpenChannelTurbulence::LocalOf<T> OpenChannelTurbulence::local(const T& y) const {
  const T x = xi_at(y), stress = 1.0 - lane_min(x, T(xi_max));
  T n, d;
  rhs_exp_fraction(T(-decay * x), n, d);
  const T d2 = d * d, g = (intensity_u * intensity_v) * (n * n), h = g * g - (stress * stress) * (d2 * d2);
  const T inv = 1.0 / (d * g * h), inv_a = d2 * d * h * inv;  // 1 / A
  const T e = exp_fraction_value(n, T(g * h * inv)), su = intensity_u * shear * e, sv = intensity_v * shear * e, rho = -stress * inv_a;
  const T dxi = select(x < 1.0, T(inverse_span), T(0.0));
  const T drho_dxi = select(x < xi_max, inv_a, T(0.0)) + 2.0 * decay * rho;
  return {su, sv, -decay * su * dxi, -decay * sv * dxi, rho, drho_dxi * dxi, d * g * (g * g) * inv};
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

// The update of `advance` with its factors k = ou_factors(dt / T_L), T_L = tl and dsigma_v/dy given (a fixed point
// sampled at a fixed interval takes them once).
FluidSample advance_by(const OuFactors& k, double tl, double dsigma_v_dy, const FluidSample& s, Engine& engine);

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
