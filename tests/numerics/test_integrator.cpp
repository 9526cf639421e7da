// The Runge-Kutta pairs of numerics/stepper.hpp: order conditions of each tableau (rooted trees), observed
// convergence order of the solution and of the dense output on closed-form ODEs (one lane, width 1), and the
// cost of Verner's extra dense stages.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "saltation/numerics/stepper.hpp"
#include "single_lane.hpp"

using namespace saltation;

namespace {

// The elementary weights Phi(t) (one entry per stage) and density gamma(t) of every rooted tree t of order
// <= p, for the stage matrix a (K x K): Phi of a root with subtrees u is prod_u (a Phi(u)) (Butcher 2008).
struct Tree {
  std::vector<double> phi;
  double gamma;
  int order;
};

template <class T>
std::vector<double> stage_product(const std::vector<double>& phi) {
  constexpr std::size_t K = sizeof(T::c) / sizeof(double);
  std::vector<double> ap(K, 0.0);
  for (std::size_t i = 0; i < K; ++i)
    for (std::size_t j = 0; j < i; ++j) ap[i] += T::a[i][j] * phi[j];
  return ap;
}

// Appends the trees of order n: a root whose children are a non-decreasing index sequence into `all`.
template <class T>
void add_children(std::vector<Tree>& all, std::vector<Tree>& out, std::size_t first, int remaining, int n,
                  const std::vector<double>& phi, double gamma) {
  if (remaining == 0) {
    out.push_back({phi, gamma * n, n});
    return;
  }
  for (std::size_t u = first; u < all.size(); ++u) {
    if (all[u].order > remaining) continue;
    const std::vector<double> au = stage_product<T>(all[u].phi);
    std::vector<double> next(phi.size());
    for (std::size_t i = 0; i < phi.size(); ++i) next[i] = phi[i] * au[i];
    add_children<T>(all, out, u, remaining - all[u].order, n, next, gamma * all[u].gamma);
  }
}

template <class T>
std::vector<Tree> trees(int p) {
  constexpr std::size_t K = sizeof(T::c) / sizeof(double);
  std::vector<Tree> all{{std::vector<double>(K, 1.0), 1.0, 1}};
  for (int n = 2; n <= p; ++n) {
    std::vector<Tree> order_n;
    add_children<T>(all, order_n, 0, n - 1, n, std::vector<double>(K, 1.0), 1.0);
    all.insert(all.end(), order_n.begin(), order_n.end());
  }
  return all;
}

// max over the trees of order `n` of |sum_s w_s Phi_s(t) - scale^n / gamma(t)|, relative to the size of the
// terms, sum_s |w_s Phi_s(t)|: Verner's weights reach 10^4, and their roundings to double leave ~1e-13 of it.
template <class W>
double violation(const std::vector<Tree>& ts, int n, const W& w, double scale = 1.0) {
  double worst = 0.0;
  for (const Tree& t : ts) {
    if (t.order != n) continue;
    double s = 0.0, size = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      s += w[i] * t.phi[i];
      size += std::abs(w[i] * t.phi[i]);
    }
    worst = std::max(worst, std::abs(s - std::pow(scale, n) / t.gamma) / size);
  }
  return worst;
}

template <class T>
void check_order_conditions() {
  constexpr std::size_t S = T::stages, K = sizeof(T::c) / sizeof(double);
  for (std::size_t i = 0; i < K; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < i; ++j) row += T::a[i][j];
    CHECK(row == Approx(T::c[i]).margin(1e-13));
  }
  std::vector<double> b(S), bhat(S);
  for (std::size_t i = 0; i < S; ++i) {
    b[i] = T::a[S - 1][i];
    bhat[i] = b[i] - T::e[i];
  }
  CHECK(T::c[S - 1] == 1.0);  // FSAL: the last stage is f at the new state
  const std::vector<Tree> ts = trees<T>(static_cast<int>(T::order) + 1);
  CHECK(ts.size() == std::vector<std::size_t>{0, 1, 2, 4, 8, 17, 37, 85}[T::order + 1]);
  for (int n = 1; n <= static_cast<int>(T::order); ++n) {
    INFO("order " << n);
    CHECK(violation(ts, n, b) < 1e-12);
  }
  for (int n = 1; n <= static_cast<int>(T::embedded_order); ++n) {
    INFO("embedded, order " << n);
    CHECK(violation(ts, n, bhat) < 1e-12);
  }
  // Exactly the nominal orders: some condition of the next order fails.
  CHECK(violation(ts, static_cast<int>(T::order) + 1, b) > 1e-7);
  CHECK(violation(ts, static_cast<int>(T::embedded_order) + 1, bhat) > 1e-6);
}

// The polynomial interpolant: sum_s b_s(theta) Phi_s(t) = theta^|t| / gamma(t) up to the dense order.
template <class T>
void check_dense_conditions() {
  constexpr std::size_t K = sizeof(T::c) / sizeof(double);
  const std::vector<Tree> ts = trees<T>(static_cast<int>(T::dense_order));
  for (double th : {0.25, 0.5, 0.8}) {
    std::vector<double> w(K, 0.0);
    for (std::size_t s = 0; s < K; ++s)
      for (std::size_t j = 0; j < T::dense_degree; ++j) w[s] += T::r[s][j] * std::pow(th, j + 1.0);
    for (int n = 1; n <= static_cast<int>(T::dense_order); ++n) {
      INFO("theta " << th << ", order " << n);
      CHECK(violation(ts, n, w, th) < 1e-12);
    }
  }
}

// y0' = 1 + y0^2, y1' = cos(t) y1 from (0, 1): y0 = tan t, y1 = exp(sin t) (nonlinear and non-autonomous).
struct ClosedForm {
  void operator()(const std::array<double, 2>& y, std::array<double, 2>& d, double t) const {
    d[0] = 1.0 + y[0] * y[0];
    d[1] = std::cos(t) * y[1];
  }
  static std::array<double, 2> exact(double t) { return {std::tan(t), std::exp(std::sin(t))}; }
};

// Sys, counting its evaluations.
template <class Sys>
struct Counted : Sys {
  mutable std::uint64_t calls = 0;
  template <class X, class T>
  void operator()(const X& x, X& d, T t) const {
    ++calls;
    Sys::operator()(x, d, t);
  }
};

// Fixed steps from Sys's exact start: tolerances so loose that every step passes, the step held at h.
template <class Stepper, class Sys>
testing::SingleLane<Stepper> fixed_steps(const Sys& sys, double h, int steps) {
  testing::SingleLane<Stepper> st(1e30, 1e30);
  st.initialize(sys, Sys::exact(0.0), 0.0, h);
  for (int n = 0; n < steps; ++n) {
    st.limit_next_step(h);
    REQUIRE(st.step(sys));
  }
  return st;
}

double max_error(const std::array<double, 2>& y, double t) {
  const auto e = ClosedForm::exact(t);
  return std::max(std::abs(y[0] - e[0]), std::abs(y[1] - e[1]));
}

// Kepler's problem, eccentricity 1/2, from the pericentre: q = (cos E - e, sqrt(1 - e^2) sin E) with
// E - e sin E = t (Newton), p = dq/dt. Nonlinear, so that trees of every shape contribute to the error.
struct Kepler {
  static constexpr double e = 0.5;
  void operator()(const std::array<double, 4>& y, std::array<double, 4>& d, double) const {
    const double r = std::hypot(y[0], y[1]), r3 = r * r * r;
    d = {y[2], y[3], -y[0] / r3, -y[1] / r3};
  }
  static std::array<double, 4> exact(double t) {
    double E = t;
    for (int i = 0; i < 30; ++i) E -= (E - e * std::sin(E) - t) / (1.0 - e * std::cos(E));
    const double w = 1.0 - e * std::cos(E), s = std::sqrt(1.0 - e * e);
    return {std::cos(E) - e, s * std::sin(E), -std::sin(E) / w, s * std::cos(E) / w};
  }
};

// Global error after one orbit (t = 2 pi) with n and 2n fixed steps: log2 of the ratio is the observed order.
template <class Stepper>
double observed_order(int n) {
  const auto error = [](int steps) {
    const double T = 2.0 * std::acos(-1.0);
    const auto st = fixed_steps<Stepper>(Kepler{}, T / steps, steps);
    double worst = 0.0;
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, std::abs(st.state()[i] - Kepler::exact(T)[i]));
    return worst;
  };
  const double coarse = error(n), fine = error(2 * n);
  INFO("global errors " << coarse << ", " << fine);
  return std::log2(coarse / fine);
}

// One step from the exact start; the dense output's error at theta = 0.4 falls as h^(q+1).
template <class Stepper>
double observed_dense_order(double h) {
  const auto error_at = [](double step) {
    const auto st = fixed_steps<Stepper>(ClosedForm{}, step, 1);
    const double t = 0.4 * step;
    return std::max(std::abs(st.dense(t, 0) - std::tan(t)), std::abs(st.dense(t, 1) - std::exp(std::sin(t))));
  };
  const double coarse = error_at(h), fine = error_at(0.5 * h);
  INFO("local dense errors " << coarse << ", " << fine);
  return std::log2(coarse / fine) - 1.0;
}

}  // namespace

TEST_CASE("Runge-Kutta tableaus satisfy their order conditions", "[numerics][integrator]") {
  SECTION("Dormand-Prince 5(4)") { check_order_conditions<tableau::DormandPrince54>(); }
  SECTION("Tsitouras 5(4)") { check_order_conditions<tableau::Tsitouras54>(); }
  SECTION("Verner 6(5)") {
    check_order_conditions<tableau::Verner65>();
    // Nearly 7th order: the 7th-order defects are far below the 8th-order ones (observed order, below).
    const std::vector<Tree> ts = trees<tableau::Verner65>(8);
    std::vector<double> b(std::begin(tableau::Verner65::a[8]), std::begin(tableau::Verner65::a[8]) + 9);
    CHECK(violation(ts, 7, b) < 1e-2 * violation(ts, 8, b));
  }
  SECTION("interpolants") {
    check_dense_conditions<tableau::Tsitouras54>();
    check_dense_conditions<tableau::Verner65>();
  }
}

TEST_CASE("Runge-Kutta steppers converge at their nominal order", "[numerics][integrator]") {
  CHECK(observed_order<DormandPrince<4, 1>>(400) == Approx(5.0).margin(0.3));
  CHECK(observed_order<Tsitouras<4, 1>>(400) == Approx(5.0).margin(0.3));
  // Verner's pair misses the 7th-order conditions by only ~1e-6 (the 8th by ~4e-4, test above): its h^6 term
  // is below double round-off at every step size, and the observed order in double precision is 7.
  CHECK(observed_order<Verner<4, 1>>(100) == Approx(7.0).margin(0.3));
}

TEST_CASE("dense outputs have their nominal order", "[numerics][integrator]") {
  CHECK(observed_dense_order<DormandPrince<2, 1>>(0.1) == Approx(4.0).margin(0.3));
  CHECK(observed_dense_order<Tsitouras<2, 1>>(0.1) == Approx(4.0).margin(0.3));
  // Verner's interpolant: its order conditions hold exactly (tableau test); numerically the higher-order terms
  // dominate down to round-off, as for its solution, so only "at least 6th order" is observable here.
  CHECK(observed_dense_order<Verner<2, 1>>(0.4) > 5.7);
}

TEST_CASE("Verner's extra dense stages run with every attempt, its dense output evaluates nothing",
          "[numerics][integrator]") {
  // An attempt reuses f(x) (FSAL), then evaluates 8 stages and the interpolant's 3.
  constexpr std::uint64_t per_attempt = tableau::Verner65::stages - 1 + tableau::Verner65::extra_stages;
  Counted<ClosedForm> sys;
  testing::SingleLane<Verner<2, 1>> st(1e-8, 1e-11);
  SECTION("a step and its dense output") {
    st.initialize(sys, ClosedForm::exact(0.0), 0.0, 0.01);
    REQUIRE(st.step(sys));
    const std::uint64_t after_step = sys.calls;
    CHECK(st.evaluations() == after_step);
    CHECK((after_step - 1) % per_attempt == 0);
    CHECK(st.dense(st.previous_time(), 1) == 1.0);
    const double tm = 0.5 * (st.previous_time() + st.current_time());
    CHECK(st.dense(tm, 0) == Approx(std::tan(tm)).epsilon(1e-10));
    CHECK(st.dense(tm, 1) == Approx(std::exp(std::sin(tm))).epsilon(1e-10));
    CHECK(sys.calls == after_step);
    REQUIRE(st.step(sys));
    CHECK(st.evaluations() == sys.calls);
    CHECK((sys.calls - after_step) % per_attempt == 0);
  }
  SECTION("rejected attempts") {
    st.initialize(sys, ClosedForm::exact(0.0), 0.0, 0.5);  // far too long a first step
    REQUIRE(st.step(sys));
    CHECK(st.evaluations() == sys.calls);
    CHECK((sys.calls - 1) % per_attempt == 0);
    CHECK(sys.calls > 1 + per_attempt);
  }
}

TEST_CASE("adaptive steppers meet the tolerance on the closed form", "[numerics][integrator]") {
  const auto run = [](auto st) {
    ClosedForm sys;
    st.initialize(sys, ClosedForm::exact(0.0), 0.0, 1e-3);
    while (st.current_time() < 1.0) {
      st.limit_next_step(1.0 - st.current_time());
      REQUIRE(st.step(sys));
    }
    return max_error(st.state(), st.current_time());
  };
  for (double rtol : {1e-6, 1e-9}) {
    INFO("rtol " << rtol);
    CHECK(run(testing::SingleLane<DormandPrince<2, 1>>(rtol, rtol)) < 100 * rtol);
    CHECK(run(testing::SingleLane<Tsitouras<2, 1>>(rtol, rtol)) < 100 * rtol);
    CHECK(run(testing::SingleLane<Verner<2, 1>>(rtol, rtol)) < 100 * rtol);
  }
}
