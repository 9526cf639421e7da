#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "saltation/flight/terms/term.hpp"
#include "saltation/numerics/lane_math.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// The formulas of the history on lanes (BassetLanes<W>: Lane<W> fields, the same bits in every lane of every
// width); j picks the lane.
namespace basset_detail {
template <int W>
double& lane_at(Lane<W>& x, int j) { return x[j]; }
template <int W>
void set_lane(LaneMask<W>& q, int j, bool value) { q.m[j] = value ? -1 : 0; }

// c ? a : b; for lanes a blend of the bits (select()'s result), which GCC cannot turn into a branch per lane
// that computes a or b only where needed (it did, for the series below: scalar code and divisions).
template <int W>
[[gnu::always_inline]] inline Lane<W> pick(const LaneMask<W>& c, const Lane<W>& a, const Lane<W>& b) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = from_bits((bits_of(a.v[i]) & c.m[i]) | (bits_of(b.v[i]) & ~c.m[i]));
  return r;
}

// phi, b1, b2 = int_0^tau e^{-lambda s} ((tau - s)/tau)^n ds, n = 0, 1, 2, over 1/lambda: with g = 1 - e,
// y = 1/x: g, 1 - y g, 1 - 2y + 2y^2 g; their series in x below 0.01.
template <class V>
struct StageMoments {
  V phi, b1, b2;
};
template <class V>
[[gnu::always_inline]] inline StageMoments<V> series_moments(const V& x) {
  return {x * (1.0 - x * (1.0 / 2 - x * (1.0 / 6 - x / 24))), x * (0.5 - x * (1.0 / 6 - x * (1.0 / 24 - x / 120))),
          x * (1.0 / 3 - x * (1.0 / 12 - x * (1.0 / 60 - x / 360)))};
}
template <class V>
[[gnu::always_inline]] inline StageMoments<V> closed_moments(const V& e, const V& y) {
  const V g = 1.0 - e;
  return {g, 1.0 - y * g, 1.0 - 2.0 * y * (1.0 - y * g)};
}
template <int W>
[[gnu::always_inline]] inline StageMoments<Lane<W>> stage_moments(const Lane<W>& x, const Lane<W>& e, const Lane<W>& y) {
  // Each lane gets its own branch's value; a form no lane needs is not computed (the slow modes: all series).
  const LaneMask<W> small = x < 1e-2;
  if (all_lanes(small)) return series_moments(x);
  if (!any_lane(small)) return closed_moments(e, y);
  const StageMoments<Lane<W>> s = series_moments(x), c = closed_moments(e, y);
  return {pick(small, s.phi, c.phi), pick(small, s.b1, c.b1), pick(small, s.b2, c.b2)};
}

// dv/dt with the history (BassetHistory's formula) for the grains of h at the stage p.
template <class H, class P, class V>
[[gnu::always_inline]] inline void basset_derivatives(const H& h, const P& p, V* d) {
  constexpr std::size_t modes = BassetKernel::modes;
  const BassetKernel& kernel = h.kernel;
  const V tau = p.t - h.t_start, inv_tau = pick(tau > 0.0, 1.0 / tau, V(0.0));
  // The moments first, then the sums without branches (for lanes: vector code, not a sum per lane).
  std::array<V, modes> decay;
  std::array<StageMoments<V>, modes> moments;
  V e = rhs_exp(-kernel.rate[modes - 1] * tau);  // exp(-lambda_k tau); rates halve: squared mode to mode
  for (std::size_t k = modes; k-- > 0;) {  // slowest first
    if (k + 1 < modes) e *= e;
    decay[k] = e;
    moments[k] = stage_moments(V(kernel.rate[k] * tau), e, V(kernel.inv_rate[k] * inv_tau));
  }
  V sx = 0.0, sy = 0.0, sa = 0.0, sd = 0.0, sb = 0.0;  // separate sums: independent chains
  for (std::size_t k = modes; k-- > 0;) {
    const V& ek = decay[k];
    const StageMoments<V>& m = moments[k];
    sx += ek * h.wz.x[k];
    sy += ek * h.wz.y[k];
    const V bq = pick(h.quadratic, m.b2, m.b1);  // b1 in the first step after a reset (sd stays 0)
    sa += h.w_r[k] * (m.phi - bq);
    sd += h.w_r[k] * (m.b1 - bq);  // times tau below
    sb += h.w_r[k] * bq;
  }
  sd *= tau;
  const V hx = sx + sa * h.asx + sd * h.adx + kernel.constant * (p.urx - h.ur0x);
  const V hy = sy + sa * h.asy + sd * h.ady + kernel.constant * (p.ury - h.ur0y);
  // The quasi-static fast modes add kappa fast du_f/dt (particle path); their -dv/dt part is in `mass`.
  const V m = h.mass + h.kappa * sb, f = sb + kernel.fast;
  d[2] = (h.mass * d[2] + h.kappa * (hx + f * p.dufx)) / m;
  d[3] = (h.mass * d[3] + h.kappa * (hy + f * p.dufy)) / m;
}

// Grain j's du_r/dt at its step start moved by (dax, day) (a fluid sample); its slope there is unknown.
template <class H>
void basset_restart_rate(H& h, int j, double dax, double day) {
  lane_at(h.asx, j) += dax;
  lane_at(h.asy, j) += day;
  set_lane(h.quadratic, j, false);
}
// dv/dt's change when du_f/dt along the particle path jumps by (du, dv) at the start of a step (a fluid sample):
// there tau = 0, so basset_derivatives() divides by mass and weighs du_f/dt with the fast modes alone.
template <class H>
void basset_add_rate_jump(const H& h, double du, double dv, double* d) {
  d[2] += h.kappa * h.kernel.fast * du / h.mass;
  d[3] += h.kappa * h.kernel.fast * dv / h.mass;
}

// Grain j's history started afresh at the scalar point p (takeoff, grain collision): modes zero, reference = u_r.
template <class H, class P>
void basset_reset(H& h, int j, const P& p) {
  lane_at(h.ur0x, j) = p.urx;
  lane_at(h.ur0y, j) = p.ury;
  for (std::size_t k = 0; k < BassetKernel::modes; ++k)
    lane_at(h.z.x[k], j) = lane_at(h.z.y[k], j) = lane_at(h.wz.x[k], j) = lane_at(h.wz.y[k], j) = 0.0;
  lane_at(h.t_start, j) = p.t;
  lane_at(h.adx, j) = lane_at(h.ady, j) = 0.0;
  set_lane(h.quadratic, j, false);
  lane_at(h.ur_end_x, j) = p.urx;
  lane_at(h.ur_end_y, j) = p.ury;
}
template <class H, class P>
void basset_started(H& h, int j, const P& p, const double* d) {
  lane_at(h.asx, j) = p.dufx - d[2];
  lane_at(h.asy, j) = p.dufy - d[3];
}
}  // namespace basset_detail

// The Basset history force as an exponential sum whose modes are advanced exactly between steps, outside
// the integrator's state (docs/flight.md, "Basset history force"): the rule (name, select, active); its state and
// formulas, one set per lane, are BassetLanes<W>.
struct BassetHistory {
  static constexpr const char* name = "basset";
  static constexpr bool has_history = true;
  template <class FlowT>
  static constexpr bool fits = true;
  static void select(const Scene& scene, ForceSelection& selection);
  static bool active(const FlightSetup& m) { return m.selection.basset; }
};

// The history of W grains in lanes (flight/engine.hpp): the per-grain fields are lanes, so that derivatives() is
// vector code, and lane j is reset, started and advanced after its own accepted steps. Within a step
// [t_s, t_s + h] a stage at t_s + tau sees z_k(t_s) decayed exactly plus the step's own history, for du_r/dt linear
// from its value at t_s to its value at the stage; the latter is unknown, so it enters as a tau-dependent added mass:
//   (mass + kappa S_b) dv/dt = mass d + kappa (H + S_b a_f),
//   H = sum_k w_k (e_k z_k + (phi - b2) a_s + tau (b1 - b2) a'_s) + constant (u_r - u_r0),  S_b = sum_k w_k b2
// (linear in the first step after a reset: b1 for b2, no a'_s), phi, b1, b2 the moments of e^{-lambda s}.
template <int W>
struct BassetLanes {
  using L = Lane<W>;
  static constexpr const char* name = BassetHistory::name;
  static constexpr std::size_t modes = BassetKernel::modes;
  static constexpr std::size_t extra_states = 0;
  static constexpr bool has_history = true;
  static constexpr bool needs_fluid_acceleration = true;
  static constexpr bool has_sample_jump = false;
  static constexpr bool composed = false;

  double kappa, mass;  // kappa_B; s + C_m + kappa_B fast, what the other terms' sum was divided by
  BassetKernel kernel;
  std::array<double, modes> w_r;  // w_k / lambda_k
  L t_start = 0.0;
  struct Modes {
    std::array<L, modes> x{}, y{};
  };
  Modes z, wz;  // z_k and w_k z_k of every lane
  L asx = 0.0, asy = 0.0, adx = 0.0, ady = 0.0;
  LaneMask<W> quadratic{};
  L ur0x = 0.0, ur0y = 0.0, ur_end_x = 0.0, ur_end_y = 0.0;
  explicit BassetLanes(const Params& p) : kappa(p.basset), mass(1.0 / p.inv_mass), kernel(p.kernel) {
    for (std::size_t k = 0; k < modes; ++k) w_r[k] = kernel.weight[k] * kernel.inv_rate[k];
  }

  template <class P, class T>
  [[gnu::always_inline]] void add(const P&, T&, T&) const {}
  template <class P>
  [[gnu::always_inline]] void derivatives(const P& p, L* d) const {
    basset_detail::basset_derivatives(*this, p, d);
  }
  // Lane j restarted at its scalar point p (takeoff, grain collision): modes zero, reference = u_r; then du_r/dt
  // there from the right-hand side d.
  template <class P>
  void reset(int j, const P& p) {
    basset_detail::basset_reset(*this, j, p);
  }
  template <class P>
  void started(int j, const P& p, const double* d) {
    basset_detail::basset_started(*this, j, p, d);
  }
  // The accepted lanes' modes advanced exactly over their steps [t0, t1] along the dense output of u_r
  // (ur_at(Lane<W> t)), all lanes at once; the other lanes keep theirs.
  template <class UrAt>
  void after_steps(const LaneMask<W>& accepted, const UrAt& ur_at, const L& t0, const L& t1) {
    std::array<L, 5> urx{ur_end_x}, ury{ur_end_y};
    for (std::size_t i = 1; i < urx.size(); ++i) {
      const auto ur = ur_at(t0 + (t1 - t0) * history_nodes[i]);
      urx[i] = ur[0];
      ury[i] = ur[1];
    }
    Modes next = z;
    const auto a = advance_modes(kernel, L(t1 - t0), urx, ury, next.x, next.y);
    for (std::size_t k = 0; k < modes; ++k) {
      z.x[k] = select(accepted, next.x[k], z.x[k]);
      z.y[k] = select(accepted, next.y[k], z.y[k]);
      wz.x[k] = select(accepted, kernel.weight[k] * next.x[k], wz.x[k]);
      wz.y[k] = select(accepted, kernel.weight[k] * next.y[k], wz.y[k]);
    }
    asx = select(accepted, a[0], asx), asy = select(accepted, a[1], asy);
    adx = select(accepted, a[2], adx), ady = select(accepted, a[3], ady);
    for (int j = 0; j < W; ++j) quadratic.m[j] |= accepted.m[j];
    t_start = select(accepted, t1, t_start);
    ur_end_x = select(accepted, urx.back(), ur_end_x);
    ur_end_y = select(accepted, ury.back(), ur_end_y);
  }
  // At a fluid sample at the start of a step (flight/fluid_sample.hpp): dv/dt's change from du_f/dt's jump
  // (du, dv), and lane j's du_r/dt's jump (dax, day).
  void add_rate_jump(double du, double dv, double* d) const { basset_detail::basset_add_rate_jump(*this, du, dv, d); }
  void restart_rate(int j, double dax, double day) { basset_detail::basset_restart_rate(*this, j, dax, day); }
};

SALTATION_ISA_END
}  // namespace saltation::flight
