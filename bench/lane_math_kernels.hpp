#pragma once
// The vector exp and log of bench_lane_math, one copy per instruction set: this header is compiled by
// bench_lane_math_avx2.cpp and bench_lane_math_avx512.cpp (CMakeLists.txt gives each its instruction set), with
// SALTATION_KERNEL_WIDTH the lane width (4 or 8) and SALTATION_KERNEL_NS the namespace of its table.
#include <cstddef>
#include <cstring>
#include <vector>

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
#include <sleef.h>
#include <xsimd/xsimd.hpp>

#include "bench_lane_math.hpp"
#include "saltation/numerics/lane_math.hpp"

namespace SALTATION_KERNEL_NS {
constexpr int W = SALTATION_KERNEL_WIDTH;
namespace hn = hwy::HWY_NAMESPACE;

template <class F>
inline void apply(const F& f, const double* x, double* y, std::size_t n) {
  // The buffers are 64-byte aligned (bench_lane_math.cpp): said here, so that GCC loads whole vectors.
  const auto* xa = static_cast<const double*>(__builtin_assume_aligned(x, 64));
  auto* ya = static_cast<double*>(__builtin_assume_aligned(y, 64));
  for (std::size_t i = 0; i + W <= n; i += W) f(xa + i, ya + i);
}
inline void ours_exp(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) {  // the buffers as lanes, as the engine holds its state
    *reinterpret_cast<saltation::Lane<W>*>(b) = saltation::fast_exp(*reinterpret_cast<const saltation::Lane<W>*>(a));
  }, x, y, n);
}
inline void ours_log(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) {  // the buffers as lanes, as the engine holds its state
    *reinterpret_cast<saltation::Lane<W>*>(b) = saltation::fast_log(*reinterpret_cast<const saltation::Lane<W>*>(a));
  }, x, y, n);
}
#if SALTATION_KERNEL_WIDTH == 8
inline void sleef_exp(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) { _mm512_storeu_pd(b, Sleef_expd8_u10avx512f(_mm512_loadu_pd(a))); }, x, y, n);
}
inline void sleef_log(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) { _mm512_storeu_pd(b, Sleef_logd8_u10avx512f(_mm512_loadu_pd(a))); }, x, y, n);
}
using XArch = xsimd::avx512f;
#else
inline void sleef_exp(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) { _mm256_storeu_pd(b, Sleef_expd4_u10avx2(_mm256_loadu_pd(a))); }, x, y, n);
}
inline void sleef_log(const double* x, double* y, std::size_t n) {
  apply([](const double* a, double* b) { _mm256_storeu_pd(b, Sleef_logd4_u10avx2(_mm256_loadu_pd(a))); }, x, y, n);
}
using XArch = xsimd::fma3<xsimd::avx2>;
#endif
inline void hwy_exp(const double* x, double* y, std::size_t n) {
  const hn::FixedTag<double, W> d;
  apply([&](const double* a, double* b) { hn::StoreU(hn::Exp(d, hn::LoadU(d, a)), d, b); }, x, y, n);
}
inline void hwy_log(const double* x, double* y, std::size_t n) {
  const hn::FixedTag<double, W> d;
  apply([&](const double* a, double* b) { hn::StoreU(hn::Log(d, hn::LoadU(d, a)), d, b); }, x, y, n);
}
inline void xsimd_exp(const double* x, double* y, std::size_t n) {
  using B = xsimd::batch<double, XArch>;
  apply([](const double* a, double* b) { xsimd::exp(B::load_unaligned(a)).store_unaligned(b); }, x, y, n);
}
inline void xsimd_log(const double* x, double* y, std::size_t n) {
  using B = xsimd::batch<double, XArch>;
  apply([](const double* a, double* b) { xsimd::log(B::load_unaligned(a)).store_unaligned(b); }, x, y, n);
}

inline std::vector<bench::Kernel> table() {
  return {{"saltation lane_math", ours_exp, ours_log},
          {"SLEEF 3.5 u10", sleef_exp, sleef_log},
          {"Highway 1.0 contrib/math", hwy_exp, hwy_log},
          {"xsimd 8.1", xsimd_exp, xsimd_log}};
}
}  // namespace SALTATION_KERNEL_NS
