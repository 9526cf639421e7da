#pragma once
// Branch-free exp and log (the Cephes rational approximations, about 1 ulp; tests/numerics/test_lane_math.cpp
// bounds the error against std::exp and std::log) for double and Lane<W>. One definition serves every width,
// so a lane's result has the same bits as the scalar call; the flight's right-hand side uses them in its lanes
// (rhs_log and rhs_exp below). Kept over SLEEF, Highway and xsimd, whose vector code differs in rounding from
// their scalar code (bench/bench_lane_math.cpp; docs/performance.md, "Lane math").
#include "saltation/numerics/isa.hpp"
#include <cmath>
#include <cstdint>
#include <limits>

#include "saltation/numerics/lane.hpp"

namespace saltation {
SALTATION_ISA_BEGIN

namespace lane_math_detail {
constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding and subtracting it rounds to an integer

// 2^n for an integer-valued n in [-1022, 1023], built from its exponent bits.
[[gnu::always_inline]] inline double pow2(double n) {
  const std::int64_t k = bits_of(n + kRound) - bits_of(kRound);
  return from_bits(static_cast<std::int64_t>(static_cast<std::uint64_t>(k + 1023) << 52));
}
// x = m 2^e with m in [0.5, 1) for a positive normal x; e returned as a double.
[[gnu::always_inline]] inline double split(double x, double& e) {
  const std::int64_t b = bits_of(x);  // a logical shift: AVX2 has no 64-bit arithmetic one (it would go scalar)
  e = from_bits(static_cast<std::int64_t>((static_cast<std::uint64_t>(b) >> 52) & 0x7ff) |
                bits_of(4503599627370496.0)) - 4503599627370496.0 - 1022.0;
  return from_bits((b & INT64_C(0x800fffffffffffff)) | INT64_C(0x3fe0000000000000));
}
[[gnu::always_inline]] inline double round_to_integer(double x) { return (x + kRound) - kRound; }

template <int W>
[[gnu::always_inline]] inline Lane<W> pow2(const Lane<W>& n) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = pow2(n.v[i]);
  return r;
}
template <int W>
[[gnu::always_inline]] inline Lane<W> split(const Lane<W>& x, Lane<W>& e) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = split(x.v[i], e.v[i]);
  return r;
}
template <int W>
[[gnu::always_inline]] inline Lane<W> round_to_integer(const Lane<W>& x) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = round_to_integer(x.v[i]);
  return r;
}
}  // namespace lane_math_detail

// e^x = (1 + 2 p / d) 2^n, the Cephes rational's parts for x clamped to [-708, 709]: fast_exp, and callers
// that fold the division into one they make anyway (the lanes' drag, flight/terms/drag.hpp). The parts here and
// in log_parts are separate out-parameters: in a struct, GCC copies Lane<4>'s through general registers.
template <class T>
[[gnu::always_inline]] inline void exp_parts(const T& x_in, T& p, T& d, T& scale) {
  using namespace lane_math_detail;
  const T x = lane_max(lane_min(x_in, T(709.0)), T(-708.0));
  const T n = round_to_integer(x * 1.4426950408889634073599);
  const T r = (x - n * 6.93145751953125E-1) - n * 1.42860682030941723212E-6;
  const T rr = r * r;
  p = r * ((1.26177193074810590878E-4 * rr + 3.02994407707441961300E-2) * rr + 9.99999999999999999910E-1);
  const T q = ((3.00198505138664455042E-6 * rr + 2.52448340349684104192E-3) * rr + 2.27265548208155028766E-1) * rr +
              2.00000000000000000009E0;
  d = q - p;
  scale = pow2(n);
}

// e^x; saturates to e^-708 and e^709 outside [-708, 709] (NaN stays NaN).
template <class T>
[[gnu::always_inline]] inline T fast_exp(const T& x) {
  T p, d, scale;
  exp_parts(x, p, d, scale);
  return (1.0 + 2.0 * (p / d)) * scale;
}

// e^a and e^b with one division, 1 / (d_a d_b) (d is in [1.6, 2.4]); within fast_exp's ulp bound, not its bits.
template <class T>
[[gnu::always_inline]] inline void fast_exp_pair(const T& a, const T& b, T& exp_a, T& exp_b) {
  T pa, da, sa, pb, db, sb;
  exp_parts(a, pa, da, sa);
  exp_parts(b, pb, db, sb);
  const T inv = 1.0 / (da * db);
  exp_a = (1.0 + 2.0 * (pa * db * inv)) * sa;
  exp_b = (1.0 + 2.0 * (pb * da * inv)) * sb;
}

// ln x's reduction x = (1 + m) 2^e and the Cephes rational p / q on m (sqrt(1/2) <= 1 + m < sqrt 2) for a
// positive normal x, split so that two logs can share one division (fast_log_pair); z = m^2.
template <class T>
[[gnu::always_inline]] inline void log_parts(const T& x, T& m, T& e, T& z, T& p, T& q) {
  using namespace lane_math_detail;
  m = split(x, e);
  const auto low = m < 0.70710678118654752440;
  e = select(low, e - 1.0, e);
  m = select(low, (m + m) - 1.0, m - 1.0);
  z = m * m;
  p = ((((1.01875663804580931796E-4 * m + 4.97494994976747001425E-1) * m + 4.70579119878881725854E0) * m +
        1.44989225341610930846E1) * m + 1.79368678507819816313E1) * m + 7.70838733755885391666E0;
  q = ((((m + 1.12873587189167450590E1) * m + 4.52279145837532221105E1) * m + 8.29875266912776603211E1) * m +
       7.11544750618563894466E1) * m + 2.31251620126765340583E1;
}
// ln x from its parts and zpq = z p / q.
template <class T>
[[gnu::always_inline]] inline T log_value(const T& m, const T& e, const T& z, const T& zpq) {
  const T y = (m * zpq - e * 2.121944400546905827679e-4) - 0.5 * z;
  return (m + y) + e * 0.693359375;
}

// ln x for a positive normal finite x (fast_log's bits there, without its special values: the right-hand side's
// arguments; 0 and subnormals give about -709.1, ln 2^-1023).
template <class T>
[[gnu::always_inline]] inline T fast_log_normal(const T& x) {
  T m, e, z, p, q;
  log_parts(x, m, e, z, p, q);
  return log_value(m, e, z, z * p / q);
}

// ln x: -inf at 0, NaN below 0 and for NaN, +inf at +inf; subnormals are scaled first.
template <class T>
[[gnu::always_inline]] inline T fast_log(const T& x_in) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto tiny = x_in < 2.2250738585072014e-308;
  T m, e, z, p, q;
  log_parts(select(tiny, x_in * 18014398509481984.0, x_in), m, e, z, p, q);  // 2^54
  e = select(tiny, e - 54.0, e);
  T r = log_value(m, e, z, z * p / q);
  r = select(x_in > 0.0, r, T(-inf));
  r = select(x_in < 0.0, T(std::numeric_limits<double>::quiet_NaN()), r);
  return select(x_in < inf, r, x_in);
}

// ln a and ln b for positive normal finite a, b with one division, 1 / (q_a q_b) (q is in [8.3, 71]: the product
// cannot overflow); within fast_log's ulp bound (tests/numerics/test_lane_math.cpp), not its bits.
template <class T>
[[gnu::always_inline]] inline void fast_log_pair(const T& a, const T& b, T& ln_a, T& ln_b) {
  T ma, ea, za, pa, qa, mb, eb, zb, pb, qb;
  log_parts(a, ma, ea, za, pa, qa);
  log_parts(b, mb, eb, zb, pb, qb);
  const T inv = 1.0 / (qa * qb);
  ln_a = log_value(ma, ea, za, za * pa * qb * inv);
  ln_b = log_value(mb, eb, zb, zb * pb * qa * inv);
}

// ln x and 1 / x for positive normal x below 1e300 with one division, 1 / (q x) (the log law's velocity and
// gradient); the log within fast_log's ulp bound, not its bits (tests/numerics/test_lane_math.cpp).
template <class T>
[[gnu::always_inline]] inline void fast_log_reciprocal(const T& x, T& ln_x, T& inv_x) {
  T m, e, z, p, q;
  log_parts(x, m, e, z, p, q);
  const T inv = 1.0 / (q * x);
  ln_x = log_value(m, e, z, z * p * x * inv);
  inv_x = q * inv;
}

// The log and exp of the right-hand side's formulas: glibc's for double (its table-based log and exp are faster
// than fast_log and fast_exp one at a time), fast_log and fast_exp for lanes, the same bits at every width.
// Their arguments are positive normal numbers (rhs_log's are z + z0 and Re^2), so the lanes skip fast_log's
// special values (fast_log_normal).
[[gnu::always_inline]] inline double rhs_log(double x) { return std::log(x); }
[[gnu::always_inline]] inline double rhs_exp(double x) { return std::exp(x); }
template <int W>
[[gnu::always_inline]] inline Lane<W> rhs_log(const Lane<W>& x) { return fast_log_normal(x); }
template <int W>
[[gnu::always_inline]] inline Lane<W> rhs_exp(const Lane<W>& x) { return fast_exp(x); }
// The same for two at once: glibc's twice for double, fast_log_pair and fast_exp_pair (one division) for lanes.
[[gnu::always_inline]] inline void rhs_log_pair(double a, double b, double& ln_a, double& ln_b) {
  ln_a = std::log(a);
  ln_b = std::log(b);
}
template <int W>
[[gnu::always_inline]] inline void rhs_log_pair(const Lane<W>& a, const Lane<W>& b, Lane<W>& ln_a, Lane<W>& ln_b) {
  fast_log_pair(a, b, ln_a, ln_b);
}
[[gnu::always_inline]] inline void rhs_exp_pair(double a, double b, double& exp_a, double& exp_b) {
  exp_a = std::exp(a);
  exp_b = std::exp(b);
}
template <int W>
[[gnu::always_inline]] inline void rhs_exp_pair(const Lane<W>& a, const Lane<W>& b, Lane<W>& exp_a, Lane<W>& exp_b) {
  fast_exp_pair(a, b, exp_a, exp_b);
}

// e^x as a fraction n / d, for callers that fold the division into one they make anyway (the turbulence
// profiles, physics/turbulence.hpp): glibc's exp over 1 for double, exp_parts' (d + 2 p) 2^k over d for lanes.
[[gnu::always_inline]] inline void rhs_exp_fraction(double x, double& n, double& d) {
  n = std::exp(x);
  d = 1.0;
}
template <int W>
[[gnu::always_inline]] inline void rhs_exp_fraction(const Lane<W>& x, Lane<W>& n, Lane<W>& d) {
  Lane<W> p, scale;
  exp_parts(x, p, d, scale);
  n = (d + 2.0 * p) * scale;
}

// n / d from rhs_exp_fraction's parts and 1 / d: n itself for double (d = 1), so that a caller needing only e^x
// there (the scalar Langevin update's profiles) makes no division.
[[gnu::always_inline]] inline double exp_fraction_value(double n, double) { return n; }
template <int W>
[[gnu::always_inline]] inline Lane<W> exp_fraction_value(const Lane<W>& n, const Lane<W>& inv_d) { return n * inv_d; }

// Whether a condition holds in every lane (a branch that skips a fallback some lane may need; Basset's series).
[[gnu::always_inline]] inline bool all_lanes(bool c) { return c; }
template <int W>
[[gnu::always_inline]] inline bool all_lanes(const LaneMask<W>& c) {
  std::int64_t r = -1;
  for (int i = 0; i < W; ++i) r &= c.m[i];
  return r != 0;
}
// Whether it holds in some lane (a branch that no lane needs is skipped).
[[gnu::always_inline]] inline bool any_lane(bool c) { return c; }
template <int W>
[[gnu::always_inline]] inline bool any_lane(const LaneMask<W>& c) {
  std::int64_t r = 0;
  for (int i = 0; i < W; ++i) r |= c.m[i];
  return r != 0;
}

SALTATION_ISA_END
}  // namespace saltation
