// The near-bed turbulence model (physics/turbulence.hpp): well mixed, Nezu-Nakagawa intensities, time scale.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>
#include <boost/random/normal_distribution.hpp>

#include "saltation/physics/turbulence.hpp"

using namespace saltation;

namespace {
// An open channel 20 D deep in units of D and u*, D u* / nu = 12.5 (the default sand scene's).
OpenChannelTurbulence channel() { return OpenChannelTurbulence{1.0, 0.41, 0.25, 20.0, 0.08}; }

// Thomson's model WITHOUT its drift dsigma_v/dy: the naive Langevin model of inhomogeneous turbulence.
FluidSample advance_without_drift(const OpenChannelTurbulence& t, const FluidSample& s, double y, double dt,
                                  Engine& engine) {
  const double tl = t.lagrangian_time(y);
  const double a = std::exp(-dt / tl), noise = std::sqrt(-std::expm1(-2.0 * dt / tl));
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  return {a * s.w + noise * normal(engine), a * s.c + noise * normal(engine)};
}

struct Tracer {
  double y;
  FluidSample s;
};

// Fluid particles dy/dt = sigma_v(y) w, reflected (w -> -w) at the contact plane and at the surface, each on
// its own step dt = T_L(y) / 10 (Strang splitting); started uniform in height with the stationary (w, c). `snapshot` sees them
// at times `every`, 2 `every`, ... up to `until`.
template <class Advance, class Snapshot>
void mix(const OpenChannelTurbulence& t, int n, double until, double every, Advance advance, Snapshot snapshot) {
  const double lo = 0.5, hi = t.top;
  std::vector<Tracer> tracers(n);
  std::vector<double> clock(n, 0.0);
  Engine engine = make_stream(7, 0);
  for (int i = 0; i < n; ++i) tracers[i] = {lo + (hi - lo) * (i + 0.5) / n, stationary_sample(engine)};
  for (double target = every; target <= until + 1e-9; target += every) {
    for (int i = 0; i < n; ++i) {
      Tracer& p = tracers[i];
      while (clock[i] < target) {
        const double dt = std::min(0.1 * t.lagrangian_time(p.y), target - clock[i]);
        p.y += 0.5 * t.sigma_v(p.y) * p.s.w * dt;  // Strang splitting: drift, velocity, drift
        p.s = advance(t, p.s, p.y, dt, engine);
        p.y += 0.5 * t.sigma_v(p.y) * p.s.w * dt;
        if (p.y < lo) p.y = 2.0 * lo - p.y, p.s.w = -p.s.w;
        if (p.y > hi) p.y = 2.0 * hi - p.y, p.s.w = -p.s.w;
        clock[i] += dt;
      }
    }
    snapshot(tracers);
  }
}

struct HeightCounts {
  std::vector<double> counts;
  double chi2 = 0.0, worst = 0.0;  // chi-square against uniform, largest relative deviation of a bin
};

HeightCounts height_counts(const OpenChannelTurbulence& t, const std::vector<Tracer>& tracers, int bins) {
  HeightCounts h;
  h.counts.assign(bins, 0.0);
  for (const Tracer& p : tracers) {
    const int b = static_cast<int>((p.y - 0.5) / (t.top - 0.5) * bins);
    h.counts[std::min(std::max(b, 0), bins - 1)] += 1.0;
  }
  const double expected = static_cast<double>(tracers.size()) / bins;
  for (double c : h.counts) {
    h.chi2 += (c - expected) * (c - expected) / expected;
    h.worst = std::max(h.worst, std::abs(c / expected - 1.0));
  }
  return h;
}
}  // namespace

TEST_CASE("turbulence: the local profiles and their derivatives agree with the pointwise functions", "[turbulence]") {
  const OpenChannelTurbulence t = channel();
  for (const double y : {0.5, 2.0, 9.0, 18.5}) {
    const auto l = t.local(y);
    const double h = 1e-5;
    CHECK(l.sigma_u == Approx(2.30 * std::exp(-(y + 0.25) / 20.25)));
    CHECK(l.sigma_v == Approx(1.27 * std::exp(-(y + 0.25) / 20.25)));
    CHECK(l.correlation * l.sigma_u * l.sigma_v == Approx(-(1.0 - (y + 0.25) / 20.25)));
    CHECK(l.dsigma_u_dy == Approx((t.sigma_u(y + h) - t.sigma_u(y - h)) / (2 * h)).epsilon(1e-7));
    CHECK(l.dsigma_v_dy == Approx((t.sigma_v(y + h) - t.sigma_v(y - h)) / (2 * h)).epsilon(1e-7));
    CHECK(l.dcorrelation_dy == Approx((t.correlation(y + h) - t.correlation(y - h)) / (2 * h)).epsilon(1e-6));
  }
  // Near the bed: T_L = kappa z / (1.27^2 e^-2xi) (1 - xi), the eddy viscosity over sigma_v^2.
  CHECK(t.lagrangian_time(0.75) * std::pow(t.sigma_v(0.75), 2) == Approx(0.41 * 1.0 * (1.0 - 1.0 / 20.25)));
  CHECK(t.sample_interval(0.75) == std::min(t.kolmogorov_time(0.75), 0.5 * t.lagrangian_time(0.75)));
}

TEST_CASE("turbulence: tracers started uniform stay uniform (well mixed), without the drift they do not",
          "[turbulence]") {
  const OpenChannelTurbulence t = channel();
  const int n = 20000, bins = 10;
  // ~30 T_L at mid-depth, ~500 T_L near the bed; chi-square (9 dof) 99.9 % point 27.9.
  HeightCounts with, without;
  mix(t, n, 100.0, 100.0, advance, [&](const std::vector<Tracer>& p) { with = height_counts(t, p, bins); });
  mix(t, n, 100.0, 100.0, advance_without_drift,
      [&](const std::vector<Tracer>& p) { without = height_counts(t, p, bins); });
  for (double c : with.counts) UNSCOPED_INFO(c);
  INFO("chi2 with drift " << with.chi2 << ", worst bin " << with.worst << "; without " << without.chi2 << ", "
                          << without.worst);
  CHECK(with.chi2 < 27.9);
  CHECK(with.worst < 0.07);
  CHECK(without.chi2 > 100.0);
  CHECK(without.worst > 0.15);
}

TEST_CASE("turbulence: the sampled intensities and Reynolds stress are the Nezu-Nakagawa profiles", "[turbulence]") {
  const OpenChannelTurbulence t = channel();
  const int bins = 5;
  // Per height bin: sums of u'^2, v'^2, u'v' and of the profiles at the tracers' heights.
  std::vector<double> uu(bins), vv(bins), uv(bins), su2(bins), sv2(bins), stress(bins);
  mix(t, 20000, 50.0, 10.0, advance, [&](const std::vector<Tracer>& tracers) {
    for (const Tracer& p : tracers) {
      const int b = std::min(static_cast<int>((p.y - 0.5) / (t.top - 0.5) * bins), bins - 1);
      const Vec2 f = fluctuation(t, p.s, p.y);
      uu[b] += f.x() * f.x();
      vv[b] += f.y() * f.y();
      uv[b] += f.x() * f.y();
      su2[b] += std::pow(t.sigma_u(p.y), 2);
      sv2[b] += std::pow(t.sigma_v(p.y), 2);
      stress[b] += t.correlation(p.y) * t.sigma_u(p.y) * t.sigma_v(p.y);
    }
  });
  for (int b = 0; b < bins; ++b) {
    INFO("bin " << b);
    CHECK(uu[b] / su2[b] == Approx(1.0).epsilon(0.04));
    CHECK(vv[b] / sv2[b] == Approx(1.0).epsilon(0.04));
    if (b < bins - 1) CHECK(uv[b] / stress[b] == Approx(1.0).epsilon(0.05));  // -<u'v'> -> 0 at the surface
  }
}

TEST_CASE("turbulence: the autocorrelation of w is exp(-lag / T_L)", "[turbulence]") {
  const OpenChannelTurbulence t = channel();
  const double y = 3.0, tl = t.lagrangian_time(y), dt = tl / 10.0;
  const int n = 400000, per = 10;  // samples dt apart; lags 0, T_L, 2 T_L, 3 T_L
  std::vector<double> w(n);
  Engine engine = make_stream(11, 0);
  FluidSample s = stationary_sample(engine);
  for (int i = 0; i < n; ++i) w[i] = (s = advance(t, s, y, dt, engine)).w;
  double mean = 0.0;
  for (double x : w) mean += x;
  mean /= n;
  const auto cov = [&](int lag) {
    double c = 0.0;
    for (int i = 0; i + lag < n; ++i) c += (w[i] - mean) * (w[i + lag] - mean);
    return c / (n - lag);
  };
  const double c0 = cov(0);
  CHECK(c0 == Approx(1.0).epsilon(0.03));
  // The stationary mean is T_L dsigma_v/dy (the drift), the variance 1.
  CHECK(mean == Approx(tl * t.dsigma_v_dy(y)).margin(0.03));
  for (int k = 1; k <= 3; ++k) {
    INFO("lag " << k << " T_L");
    CHECK(cov(k * per) / c0 == Approx(std::exp(-k)).margin(0.02));
  }
}

TEST_CASE("turbulence: a fluid path is continuous across its sample times and advances by sample_interval",
          "[turbulence]") {
  const OpenChannelTurbulence t = channel();
  Engine engine = make_stream(3, 0);
  FluidPath p = start_fluid_path(t, 0.5, engine);
  CHECK(p.t_from == 0.0);
  CHECK(p.t_to == t.sample_interval(0.5));
  for (int i = 0; i < 20; ++i) {
    const FluidSample end = p.at(p.t_to);
    const double t_to = p.t_to, y = 0.5 + 0.3 * i;
    p.next(t, y, engine);
    CHECK(p.t_from == t_to);
    CHECK(p.t_to == Approx(t_to + t.sample_interval(y)));
    CHECK(p.at(p.t_from).w == Approx(end.w).margin(1e-14));
    CHECK(p.at(p.t_from).c == Approx(end.c).margin(1e-14));
    CHECK(p.at(0.5 * (p.t_from + p.t_to)).w == Approx(0.5 * (p.from.w + p.to.w)));
    CHECK(p.rate().w == Approx((p.to.w - p.from.w) / (p.t_to - p.t_from)));
  }
  const double before = p.t_to;
  p.shift(0.25 * before);
  CHECK(p.t_to == Approx(0.75 * before));
}

TEST_CASE("turbulence: ou_factors from one expm1 equal exp(-x), expm1(-x) and sqrt(-expm1(-2x)) to round-off",
          "[turbulence]") {
  // x = dt / T_L is at most 1/2 in a path (dt <= T_L / 2); the sweep goes beyond, down to 1e-300.
  for (double x = 1e-300; x < 40.0; x *= 1.37) {
    const OuFactors k = ou_factors(x);
    CHECK(k.m == (x <= 0.5 ? expm1_half(-x) : std::expm1(-x)));
    CHECK(k.m == Approx(std::expm1(-x)).epsilon(4e-16));
    // a = 1 + m is exact to 1 ulp of 1 (absolute): relative to a for x <= 1/2, where a >= 0.6.
    if (x <= 0.5) CHECK(k.a == Approx(std::exp(-x)).epsilon(4e-16));
    CHECK(k.a == Approx(std::exp(-x)).margin(2.3e-16));
    CHECK(k.noise == Approx(std::sqrt(-std::expm1(-2.0 * x))).epsilon(4e-16));
  }
  const OuFactors half = ou_factors(0.5);
  CHECK(half.noise == Approx(std::sqrt(1.0 - std::exp(-1.0))).epsilon(4e-16));
}

namespace {
// The distance of a and b in units in the last place (same sign, finite).
double ulps_apart(double a, double b) {
  std::int64_t i, j;
  std::memcpy(&i, &a, sizeof a);
  std::memcpy(&j, &b, sizeof b);
  return std::abs(static_cast<double>(i - j));
}
}  // namespace

TEST_CASE("turbulence: expm1_half is within 1.5 ulp of e^y - 1 on [-1/2, 0]", "[turbulence]") {
  // Against expm1l (long double, 11 more bits) in ulps of the double result, and against std::expm1, on 2e5 points
  // uniform in [-1/2, 0) and 4e4 geometric down to 1e-300 (the polynomial must keep e^y - 1 = y there).
  double worst_exact = 0.0, worst_std = 0.0;
  auto check = [&](double y) {
    const double m = expm1_half(y), ref = std::expm1(y);
    const long double exact = std::expm1(static_cast<long double>(y));
    const double ulp = std::nextafter(std::abs(ref), 1.0) - std::abs(ref);
    worst_exact = std::max(worst_exact, static_cast<double>(std::abs(m - exact) / ulp));
    worst_std = std::max(worst_std, ulps_apart(m, ref));
  };
  for (int i = 0; i < 200000; ++i) check(-0.5 * (i + 1) / 200000.0);
  for (double y = -0.5; y < -1e-300; y *= 0.983) check(y);
  check(-0.5);
  INFO("max error " << worst_exact << " ulp, max distance to std::expm1 " << worst_std << " ulp");
  CHECK(worst_exact <= 1.5);
  CHECK(worst_std <= 2.0);
  CHECK(expm1_half(-0.5) == Approx(std::expm1(-0.5)).epsilon(2.3e-16));
}

TEST_CASE("turbulence: sample_interval is min(tau_eta, T_L / 2) to the bit on both sides of the crossover",
          "[turbulence]") {
  // The interval skips the root where T_L / 2 binds clearly; the viscosities put the crossover at several heights.
  int half = 0, kolmogorov = 0;
  for (double nu : {0.005, 0.02, 0.08, 0.3}) {
    OpenChannelTurbulence t = channel();
    t.viscosity = nu;
    for (double y = 0.5; y < 21.0; y += 0.0137) {
      const double tau = t.kolmogorov_time(y), h = 0.5 * t.lagrangian_time(y);
      CHECK(t.sample_interval(y) == std::min(tau, h));
      (tau < h ? kolmogorov : half) += 1;
    }
  }
  CHECK(half > 100);
  CHECK(kolmogorov > 100);
}
