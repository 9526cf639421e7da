#pragma once
// Branch-free exp and log without divisions (within 1 ulp of std::exp and std::log: tests/numerics/
// test_lane_math.cpp) for double and Lane<W>, in the table-driven forms of glibc's exp and log (Szabolcs Nagy's
// optimized-routines), without FMA: a table of 128 entries (lane_math_table.hpp; in lanes, a load per lane) and a
// short polynomial, where the Cephes rational forms kept before took a division each. One
// definition serves every width, so a lane's result has the same bits as the scalar call; the flight's
// right-hand side uses them in its lanes (rhs_log and rhs_exp below). Kept over SLEEF, Highway and xsimd, whose
// vector code differs in rounding from their scalar code (bench/bench_lane_math.cpp; docs/performance.md,
// "Lane math").
#include <cmath>
#include <cstdint>
#include <limits>

#include "saltation/numerics/lane.hpp"
#include "saltation/numerics/lane_math_table.hpp"

namespace saltation {

namespace lane_math_detail {
constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding and subtracting it rounds to an integer

// x = 2^k z with z in [0.6875, 1.375) for a positive normal x (k returned as a double), and the table entry of
// z's subinterval. Logical shifts only: AVX2 has no 64-bit arithmetic one (it would go scalar).
[[gnu::always_inline]] inline double log_reduce(double x, double& k, LogTableEntry& entry) {
  const std::uint64_t b = static_cast<std::uint64_t>(bits_of(x)), t = b - UINT64_C(0x3fe6000000000000);
  const std::uint64_t biased = (t + (UINT64_C(2048) << 52)) >> 52;  // k + 2048
  k = from_bits(static_cast<std::int64_t>(biased | UINT64_C(0x4330000000000000))) - 4503599627370496.0 - 2048.0;
  entry = kLogTable[(t >> 45) & 127];
  return from_bits(static_cast<std::int64_t>(b - (t & (UINT64_C(0xfff) << 52))));
}
// 2^(k/128) for the integer k in the low bits of kd = k + 1.5 * 2^52 (|k| < 2^17), and its entry's tail.
[[gnu::always_inline]] inline double exp_scale(double kd, double& tail) {
  const std::uint64_t ki = static_cast<std::uint64_t>(bits_of(kd));
  const ExpTableEntry& e = kExpTable[ki & 127];
  tail = e.tail;
  return from_bits(static_cast<std::int64_t>(e.bits + (ki << 45)));
}
template <int W>
[[gnu::always_inline]] inline Lane<W> exp_scale(const Lane<W>& kd, Lane<W>& tail) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = exp_scale(kd.v[i], tail.v[i]);
  return r;
}
template <int W>
struct LaneLogEntry {
  Lane<W> c, inv_c, log_hi, log_lo;
};
template <int W>
[[gnu::always_inline]] inline Lane<W> log_reduce(const Lane<W>& x, Lane<W>& k, LaneLogEntry<W>& entry) {
  Lane<W> z;
  for (int i = 0; i < W; ++i) {
    LogTableEntry e;
    z.v[i] = log_reduce(x.v[i], k.v[i], e);
    entry.c.v[i] = e.c;
    entry.inv_c.v[i] = e.inv_c;
    entry.log_hi.v[i] = e.log_hi;
    entry.log_lo.v[i] = e.log_lo;
  }
  return z;
}
template <class T>
struct LogEntryOf {
  using type = LogTableEntry;
};
template <int W>
struct LogEntryOf<Lane<W>> {
  using type = LaneLogEntry<W>;
};
}  // namespace lane_math_detail

// e^x; saturates to e^-708 and e^709 outside [-708, 709] (NaN stays NaN). e^x = 2^(k/128) e^r, |r| <= ln2/256,
// e^r - 1 by its Taylor polynomial of degree 5 (error 6e-19), 2^(k/128) = scale (1 + tail) from the table.
template <class T>
[[gnu::always_inline]] inline T fast_exp(const T& x_in) {
  using namespace lane_math_detail;
  const T x = lane_max(lane_min(x_in, T(709.0)), T(-708.0));
  const T kd = x * 0x1.71547652b82fep+7 + kRound;  // 128 / ln2
  const T n = kd - kRound;
  const T r = (x - n * 0x1.62e42fefa0000p-8) - n * 0x1.cf79abc9e3b3ap-47;  // ln2 / 128 in two parts
  T tail;
  const T scale = exp_scale(kd, tail);
  const T r2 = r * r;
  const T p = tail + (r + (r2 * (0.5 + r * (1.0 / 6)) + (r2 * r2) * (1.0 / 24 + r * (1.0 / 120))));
  return scale + scale * p;
}

// ln x: -inf at 0, NaN below 0 and for NaN, +inf at +inf; subnormals are scaled first. With x = 2^k z and c, log c
// from the table: ln x = (k ln2 + log c) + log1p(r), r = z/c - 1 (|r| < 2^-7), the first sum kept as hi + lo.
template <class T>
[[gnu::always_inline]] inline T fast_log(const T& x_in) {
  using namespace lane_math_detail;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto tiny = x_in < 2.2250738585072014e-308;
  const T x = select(tiny, x_in * 18014398509481984.0, x_in);  // 2^54
  T k;
  typename LogEntryOf<T>::type t;
  const T z = log_reduce(x, k, t);
  k = select(tiny, k - 54.0, k);
  const T r = (z - t.c) * t.inv_c;  // z - c is exact, 1/c within 2^-66 (the table's choice of c)
  const T w = k * kLn2Hi + t.log_hi;  // exact: both multiples of 2^-43
  const T hi = w + r, lo = (w - hi) + r;  // |w| >= |r| where w != 0
  const T r2 = r * r;
  const T p = (-0.5 + r * 0x1.5555555555555p-2) +
              r2 * ((-0.25 + r * 0.2) + r2 * ((-0x1.5555555555555p-3 + r * 0x1.2492492492492p-3) + r2 * -0.125));
  T y = hi + ((lo + (t.log_lo + k * kLn2Lo)) + r2 * p);
  y = select(x_in > 0.0, y, T(-inf));
  y = select(x_in < 0.0, T(std::numeric_limits<double>::quiet_NaN()), y);
  return select(x_in < inf, y, x_in);
}

// The log and exp of the right-hand side's formulas: glibc's for double (its table-based log and exp are faster
// than fast_log and fast_exp one at a time), fast_log and fast_exp for lanes, the same bits at every width.
[[gnu::always_inline]] inline double rhs_log(double x) { return std::log(x); }
[[gnu::always_inline]] inline double rhs_exp(double x) { return std::exp(x); }
template <int W>
[[gnu::always_inline]] inline Lane<W> rhs_log(const Lane<W>& x) { return fast_log(x); }
template <int W>
[[gnu::always_inline]] inline Lane<W> rhs_exp(const Lane<W>& x) { return fast_exp(x); }

}  // namespace saltation
