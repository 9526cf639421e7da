#pragma once
// A fixed-width pack of doubles, one grain per lane (docs/performance.md, "Lane widths"). Every operator is a
// plain elementwise loop, which GCC vectorises to the translation unit's instruction set; the arithmetic per
// lane is that of the scalar code, so a formula written once on the value type T (double or Lane<W>) gives the
// same bits in every lane of every width (given -ffp-contract=off everywhere).
#include "saltation/numerics/isa.hpp"
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace saltation {
SALTATION_ISA_BEGIN

template <int W>
struct Lane {
  static_assert(W == 1 || W == 2 || W == 4 || W == 8, "lane widths are 1, 2, 4 or 8");
  alignas(8 * W) double v[W];

  Lane() = default;
  Lane(double x) {  // NOLINT: a scalar broadcasts, as in the scalar formula
    for (int i = 0; i < W; ++i) v[i] = x;
  }
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
};

// The lane-wise comparison results, all bits set where true (so that select() is a blend).
template <int W>
struct LaneMask {
  alignas(8 * W) std::int64_t m[W];
  bool operator[](int i) const { return m[i] != 0; }
};

#define SALTATION_LANE_BINARY(op)                                                  \
  template <int W>                                                                 \
  [[gnu::always_inline]] inline Lane<W> operator op(const Lane<W>& a, const Lane<W>& b) { \
    Lane<W> r;                                                                     \
    for (int i = 0; i < W; ++i) r.v[i] = a.v[i] op b.v[i];                         \
    return r;                                                                      \
  }                                                                                \
  template <int W>                                                                 \
  [[gnu::always_inline]] inline Lane<W> operator op(double a, const Lane<W>& b) {  \
    return Lane<W>(a) op b;                                                        \
  }                                                                                \
  template <int W>                                                                 \
  [[gnu::always_inline]] inline Lane<W> operator op(const Lane<W>& a, double b) {  \
    return a op Lane<W>(b);                                                        \
  }                                                                                \
  template <int W>                                                                 \
  [[gnu::always_inline]] inline Lane<W>& operator op##=(Lane<W>& a, const Lane<W>& b) { \
    return a = a op b;                                                             \
  }                                                                                \
  template <int W>                                                                 \
  [[gnu::always_inline]] inline Lane<W>& operator op##=(Lane<W>& a, double b) {    \
    return a = a op Lane<W>(b);                                                    \
  }
SALTATION_LANE_BINARY(+)
SALTATION_LANE_BINARY(-)
SALTATION_LANE_BINARY(*)
SALTATION_LANE_BINARY(/)
#undef SALTATION_LANE_BINARY

template <int W>
[[gnu::always_inline]] inline Lane<W> operator-(const Lane<W>& a) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = -a.v[i];
  return r;
}

#define SALTATION_LANE_COMPARE(op)                                                     \
  template <int W>                                                                     \
  [[gnu::always_inline]] inline LaneMask<W> operator op(const Lane<W>& a, const Lane<W>& b) { \
    LaneMask<W> r;                                                                     \
    for (int i = 0; i < W; ++i) r.m[i] = a.v[i] op b.v[i] ? -1 : 0;                    \
    return r;                                                                          \
  }                                                                                    \
  template <int W>                                                                     \
  [[gnu::always_inline]] inline LaneMask<W> operator op(const Lane<W>& a, double b) {  \
    return a op Lane<W>(b);                                                            \
  }
SALTATION_LANE_COMPARE(<)
SALTATION_LANE_COMPARE(<=)
SALTATION_LANE_COMPARE(>)
SALTATION_LANE_COMPARE(>=)
#undef SALTATION_LANE_COMPARE

template <int W>
[[gnu::always_inline]] inline LaneMask<W> operator&&(const LaneMask<W>& a, const LaneMask<W>& b) {
  LaneMask<W> r;
  for (int i = 0; i < W; ++i) r.m[i] = a.m[i] & b.m[i];
  return r;
}

template <int W>
[[gnu::always_inline]] inline LaneMask<W> operator||(const LaneMask<W>& a, const LaneMask<W>& b) {
  LaneMask<W> r;
  for (int i = 0; i < W; ++i) r.m[i] = a.m[i] | b.m[i];
  return r;
}
template <int W>
[[gnu::always_inline]] inline LaneMask<W> operator!(const LaneMask<W>& a) {
  LaneMask<W> r;
  for (int i = 0; i < W; ++i) r.m[i] = ~a.m[i];
  return r;
}

// c ? a : b, lane by lane (both sides are evaluated).
[[gnu::always_inline]] inline double select(bool c, double a, double b) { return c ? a : b; }
template <int W>
[[gnu::always_inline]] inline Lane<W> select(const LaneMask<W>& c, const Lane<W>& a, const Lane<W>& b) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = c.m[i] ? a.v[i] : b.v[i];
  return r;
}

// min, max and abs as the scalar code writes them (std::min(a, b) = b < a ? b : a).
[[gnu::always_inline]] inline double lane_min(double a, double b) { return b < a ? b : a; }
[[gnu::always_inline]] inline double lane_max(double a, double b) { return a < b ? b : a; }
template <int W>
[[gnu::always_inline]] inline Lane<W> lane_min(const Lane<W>& a, const Lane<W>& b) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = b.v[i] < a.v[i] ? b.v[i] : a.v[i];
  return r;
}
template <int W>
[[gnu::always_inline]] inline Lane<W> lane_max(const Lane<W>& a, const Lane<W>& b) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = a.v[i] < b.v[i] ? b.v[i] : a.v[i];
  return r;
}
template <int W>
[[gnu::always_inline]] inline Lane<W> abs(const Lane<W>& a) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = std::fabs(a.v[i]);
  return r;
}
template <int W>
[[gnu::always_inline]] inline Lane<W> sqrt(const Lane<W>& a) {  // correctly rounded: the same bits as std::sqrt
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}

template <int W>
[[gnu::always_inline]] inline Lane<W> lane_floor(const Lane<W>& a) {
  Lane<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = std::floor(a.v[i]);
  return r;
}

// The bits of a double as an integer and back (exp and log build and split exponents with them).
[[gnu::always_inline]] inline std::int64_t bits_of(double x) {
  std::int64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
[[gnu::always_inline]] inline double from_bits(std::int64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

SALTATION_ISA_END
}  // namespace saltation
