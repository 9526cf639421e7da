// Vector exp and log from the libraries in Debian next to saltation's lane_math ("measure and
// choose"; docs/performance.md): CPU ns per 8 doubles, the worst error in ulp against long double, and whether a
// library gives the same bits with AVX2 (4 lanes) as with AVX-512 (8 lanes) and as its scalar code, which the
// lanes engine needs (its widths 1, 2, 4 and 8 are bit-identical). Run: build/bench_lane_math [--seconds S].
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
#include <sleef.h>

#include "bench_lane_math.hpp"

// In libsleef (the header declares them only where the compiler targets FMA): SLEEF's scalar code with FMA.
extern "C" double Sleef_expd1_u10purecfma(double);
extern "C" double Sleef_logd1_u10purecfma(double);
#include "saltation/numerics/lane_math.hpp"

namespace {
constexpr std::size_t kN = 4096;

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU ns per 8 results, best of 5 runs of about `seconds` / 5 each.
double ns_per_8(bench::Fn f, const bench::Buffer& x, double seconds) {
  bench::Buffer y(x.size());
  double best = 1e300;
  for (int run = 0; run < 5; ++run) {
    long reps = 0;
    const double t0 = cpu_seconds();
    double t = t0;
    while (t - t0 < seconds / 5) {
      for (int k = 0; k < 64; ++k) f(x.data(), y.data(), x.size());
      reps += 64;
      t = cpu_seconds();
    }
    best = std::min(best, (t - t0) * 1e9 / (static_cast<double>(reps) * static_cast<double>(x.size()) / 8));
  }
  volatile double sink = y[0];
  (void)sink;
  return best;
}

template <double (*F)(double)>
void scalar(const double* x, double* y, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] = F(x[i]);
}
double glibc_exp(double x) { return std::exp(x); }
double glibc_log(double x) { return std::log(x); }
double ours_exp(double x) { return saltation::fast_exp(x); }
double ours_log(double x) { return saltation::fast_log(x); }
double sleef_exp(double x) { return Sleef_expd1_u10purec(x); }
double sleef_log(double x) { return Sleef_logd1_u10purec(x); }
double sleef_fma_exp(double x) { return Sleef_expd1_u10purecfma(x); }
double sleef_fma_log(double x) { return Sleef_logd1_u10purecfma(x); }

double worst_ulps(bench::Fn f, const bench::Buffer& x, long double (*exact)(long double)) {
  bench::Buffer y(x.size());
  f(x.data(), y.data(), x.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long double r = exact(x[i]);
    const double rd = static_cast<double>(r);
    const double ulp = std::nextafter(std::fabs(rd), INFINITY) - std::fabs(rd);
    worst = std::max(worst, static_cast<double>(std::fabs(static_cast<long double>(y[i]) - r) / ulp));
  }
  return worst;
}
// Highway at this translation unit's baseline (x86-64 without SSE4: its SCALAR target, no FMA), as for width 1.
namespace hn = hwy::HWY_NAMESPACE;
void hwy_base_exp(const double* x, double* y, std::size_t n) {
  const hn::ScalableTag<double> d;
  const std::size_t step = hn::Lanes(d);
  for (std::size_t i = 0; i + step <= n; i += step) hn::StoreU(hn::Exp(d, hn::LoadU(d, x + i)), d, y + i);
}
void hwy_base_log(const double* x, double* y, std::size_t n) {
  const hn::ScalableTag<double> d;
  const std::size_t step = hn::Lanes(d);
  for (std::size_t i = 0; i + step <= n; i += step) hn::StoreU(hn::Log(d, hn::LoadU(d, x + i)), d, y + i);
}

long double exact_exp(long double x) { return std::exp(x); }
long double exact_log(long double x) { return std::log(x); }

// The number of inputs where two kernels' results differ in any bit.
int differing(bench::Fn a, bench::Fn b, const bench::Buffer& x) {
  bench::Buffer ya(x.size()), yb(x.size());
  a(x.data(), ya.data(), x.size());
  b(x.data(), yb.data(), x.size());
  int count = 0;
  for (std::size_t i = 0; i < x.size(); ++i) count += std::memcmp(&ya[i], &yb[i], sizeof(double)) != 0;
  return count;
}

bench::Buffer inputs(double lo, double hi, bool log_uniform, bool specials) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  bench::Buffer x(kN);
  for (double& v : x) v = log_uniform ? lo * std::pow(hi / lo, u(gen)) : lo + (hi - lo) * u(gen);
  if (specials) {
    const double s[] = {0.0, -0.0, 5e-324, 1e-310, 2.2250738585072014e-308, INFINITY, -INFINITY, NAN, -1.0,
                        1.0, 700.0, 709.7, 710.0, -708.0, -745.0, -800.0, 1e300, 0.5, 2.0, 0.7071067811865476};
    std::copy(std::begin(s), std::end(s), x.begin());
  }
  return x;
}
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 2 && std::string(argv[1]) == "--seconds" ? std::atof(argv[2]) : 0.5;
  const auto xe = inputs(-40.0, 40.0, false, false), xl = inputs(1e-8, 1e8, true, false);
  const auto xe_wide = inputs(-700.0, 700.0, false, true), xl_wide = inputs(1e-300, 1e300, true, true);
  const auto k2 = kernels_avx2::kernels(), k8 = kernels_avx512::kernels();
  std::printf("CPU ns per 8 doubles (exp on [-40, 40], log on [1e-8, 1e8] log-uniform), worst ulp vs long double\n");
  std::printf("%-26s %-8s %8s %8s %9s %9s\n", "library", "isa", "exp ns", "log ns", "exp ulp", "log ulp");
  const auto row = [&](const char* lib, const char* isa, bench::Fn e, bench::Fn l) {
    std::printf("%-26s %-8s %8.2f %8.2f %9.3f %9.3f\n", lib, isa, ns_per_8(e, xe, seconds), ns_per_8(l, xl, seconds),
                std::max(worst_ulps(e, xe, exact_exp), worst_ulps(e, inputs(-700.0, 700.0, false, false), exact_exp)),
                std::max(worst_ulps(l, xl, exact_log), worst_ulps(l, inputs(1e-300, 1e300, true, false), exact_log)));
  };
  row("glibc 2.36", "scalar", scalar<glibc_exp>, scalar<glibc_log>);
  row("saltation lane_math", "scalar", scalar<ours_exp>, scalar<ours_log>);
  row("SLEEF 3.5 u10", "purec", scalar<sleef_exp>, scalar<sleef_log>);
  row("Highway 1.0 contrib/math", hwy::TargetName(HWY_STATIC_TARGET), hwy_base_exp, hwy_base_log);
  for (std::size_t i = 0; i < k2.size(); ++i) {
    row(k2[i].library, "avx2", k2[i].exp, k2[i].log);
    row(k8[i].library, "avx512", k8[i].exp, k8[i].log);
  }
  std::printf("\nresults differing in any bit, of %zu inputs incl. 0, subnormal, inf, NaN, negative, overflow:\n", kN);
  std::printf("%-26s %14s %14s\n", "library", "avx2/avx512", "avx512/scalar");  // Highway's scalar: EMU128
  const bench::Fn scalar_exp[] = {scalar<ours_exp>, scalar<sleef_fma_exp>, hwy_base_exp, nullptr};
  const bench::Fn scalar_log[] = {scalar<ours_log>, scalar<sleef_fma_log>, hwy_base_log, nullptr};
  for (std::size_t i = 0; i < k2.size(); ++i) {
    const int cross = differing(k2[i].exp, k8[i].exp, xe_wide) + differing(k2[i].log, k8[i].log, xl_wide);
    char to_scalar[32] = "(no scalar)";
    if (scalar_exp[i])
      std::snprintf(to_scalar, sizeof to_scalar, "%d",
                    differing(k8[i].exp, scalar_exp[i], xe_wide) + differing(k8[i].log, scalar_log[i], xl_wide));
    std::printf("%-26s %14d %14s\n", k2[i].library, cross, to_scalar);
  }
  std::printf("(SLEEF's scalar is purecfma; its purec, without FMA, differs from it: %d)\n",
              differing(scalar<sleef_exp>, scalar<sleef_fma_exp>, xe_wide) +
                  differing(scalar<sleef_log>, scalar<sleef_fma_log>, xl_wide));
  return 0;
}
