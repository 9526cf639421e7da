#pragma once
// The library's one adaptive embedded Runge-Kutta stepper (docs/flight.md, "Stepper"): generic over the tableau
// (numerics/tableaus.hpp) and over the lane width W, W independent problems at once, one per lane, each with its
// own time, step size and accept/reject. Width 1 is the scalar engine: every formula is written once on Lane<W>,
// whose arithmetic per lane is the scalar one, so every lane of every width gives the same bits.
// One call of try_step() is one attempt on every lane. The PI controller raises err to its powers with fast_exp
// of multiples of fast_log(err) (one log and one exp per attempt). The error norm covers the first C components.
// The dense output is lazy: an attempt keeps its stages, and a lane's polynomial is built (scalar, with the
// operations of the vector formula, so the same bits) when dense() first asks for it, or when the lane's next
// attempt is rejected (the attempt after that overwrites the stages). Extra stages of a dense output (Verner's
// interpolant) are evaluated with every attempt.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "saltation/numerics/isa.hpp"
#include "saltation/numerics/lane_math.hpp"
#include "saltation/numerics/polynomial.hpp"
#include "saltation/numerics/tableaus.hpp"

namespace saltation {
SALTATION_ISA_BEGIN

namespace rk {
// Weights as types: a stage row, the error and the dense-output weights of a tableau, at compile time.
template <class T, std::size_t R>
struct ARow {
  static constexpr double w(std::size_t j) { return T::a[R][j]; }
};
template <class T>
struct ERow {
  static constexpr double w(std::size_t j) { return T::e[j]; }
};
template <class T>
struct DRow {
  static constexpr double w(std::size_t j) { return T::d[j]; }
};

template <class Wt, std::size_t... J>
constexpr std::size_t nonzeros(std::index_sequence<J...>) {
  return ((Wt::w(J) != 0.0 ? 1 : 0) + ... + 0);
}

// sum_j w(j) k[j][i] over the nonzero weights, left to right, starting from the first term (zeros cost nothing).
template <class Wt, class K, std::size_t... J>
[[gnu::always_inline]] inline auto weighted(const K& k, std::size_t i, std::index_sequence<J...>) {
  std::decay_t<decltype(k[0][i])> s = 0.0;
  bool first = true;
  const auto add = [&](double w, const auto& kj) {
    s = first ? w * kj : s + w * kj;
    first = false;
  };
  ((Wt::w(J) != 0.0 ? add(Wt::w(J), k[J][i]) : void()), ...);
  return s;
}

// The single nonzero weight as (h w) k.
template <class Wt, class V, class K, std::size_t... J>
[[gnu::always_inline]] inline V single(const V& h, const K& k, std::size_t i, std::index_sequence<J...>) {
  V s = 0.0;
  ((Wt::w(J) != 0.0 ? void(s = h * Wt::w(J) * k[J][i]) : void()), ...);
  return s;
}

// h sum_j w(j) k[j][i] over the first `Terms` stages; a single weight as (h w) k.
template <class Wt, std::size_t Terms, class V, class K>
[[gnu::always_inline]] inline V increment(const V& h, const K& k, std::size_t i) {
  constexpr auto js = std::make_index_sequence<Terms>{};
  if constexpr (nonzeros<Wt>(js) == 1) {
    return single<Wt>(h, k, i, js);
  } else {
    return h * weighted<Wt>(k, i, js);
  }
}
}  // namespace rk

// Lane j of stage arrays k[stage][component], indexed as k[stage][component] (for rk::weighted in scalar code).
template <class Stages>
struct LaneOf {
  const decltype(Stages::k)& k;
  int j;
  struct Row {
    const typename decltype(Stages::k)::value_type& row;
    int j;
    double operator[](std::size_t i) const { return row[i][j]; }
  };
  Row operator[](std::size_t stage) const { return {k[stage], j}; }
};

// Hairer's 4th-order continuous extension of Dormand-Prince (Shampine 1986's coefficients, T::d), per lane:
// r1 + th (r2 + (1 - th) (r3 + th (r4 + (1 - th) r5))).
template <class T, std::size_t N, int W>
class HermiteDense {
 public:
  using L = Lane<W>;
  using State = std::array<L, N>;
  static constexpr std::size_t degree = 4;

  void clear(int j) {
    for (std::size_t i = 0; i < N; ++i) r1_[i][j] = r2_[i][j] = r3_[i][j] = r4_[i][j] = r5_[i][j] = 0.0;
  }
  template <class Stages>
  void build(int j, const Stages& s) {
    constexpr std::size_t S = T::stages;
    const double h = s.h[j];
    for (std::size_t i = 0; i < N; ++i) {
      const double ydiff = s.xnew[i][j] - s.x[i][j];
      const double bspl = h * s.k[0][i][j] - ydiff;
      r1_[i][j] = s.x[i][j];
      r2_[i][j] = ydiff;
      r3_[i][j] = bspl;
      r4_[i][j] = ydiff - h * s.k[S - 1][i][j] - bspl;
      r5_[i][j] = h * rk::weighted<rk::DRow<T>>(LaneOf<Stages>{s.k, j}, i, std::make_index_sequence<S>{});
    }
  }
  double value(int j, double th, std::size_t i) const {
    const double th1 = 1.0 - th;
    return r1_[i][j] + th * (r2_[i][j] + th1 * (r3_[i][j] + th * (r4_[i][j] + th1 * r5_[i][j])));
  }
  void values(const L& th, State& out) const {
    const L th1 = 1.0 - th;
    for (std::size_t i = 0; i < N; ++i) out[i] = r1_[i] + th * (r2_[i] + th1 * (r3_[i] + th * (r4_[i] + th1 * r5_[i])));
  }
  double start(int j, std::size_t i) const { return r1_[i][j]; }
  Polynomial<4> poly(int j, std::size_t i) const {
    return hermite_dense(r1_[i][j], r2_[i][j], r3_[i][j], r4_[i][j], r5_[i][j]);
  }

 private:
  State r1_{}, r2_{}, r3_{}, r4_{}, r5_{};
};

// x(t0 + th h) = x0 + h sum_s b_s(th) k_s with b_s(th) = sum_m T::r[s][m] th^(m+1): degree T::dense_degree in th.
template <class T, std::size_t N, int W>
class PolynomialDense {
 public:
  using L = Lane<W>;
  using State = std::array<L, N>;
  static constexpr std::size_t degree = T::dense_degree;

  void clear(int j) {
    for (std::size_t i = 0; i < N; ++i) {
      x0_[i][j] = 0.0;
      for (auto& q : q_) q[i][j] = 0.0;
    }
  }
  template <class Stages>
  void build(int j, const Stages& s) {
    constexpr std::size_t K = T::stages + T::extra_stages;
    const double h = s.h[j];
    for (std::size_t i = 0; i < N; ++i) {
      x0_[i][j] = s.x[i][j];
      for (std::size_t m = 0; m < degree; ++m) {
        double sum = 0.0;
        for (std::size_t st = 0; st < K; ++st) sum += T::r[st][m] * s.k[st][i][j];
        q_[m][i][j] = h * sum;
      }
    }
  }
  double value(int j, double th, std::size_t i) const {
    double p = q_[degree - 1][i][j];
    for (std::size_t m = degree - 1; m-- > 0;) p = q_[m][i][j] + th * p;
    return x0_[i][j] + th * p;
  }
  void values(const L& th, State& out) const {
    for (std::size_t i = 0; i < N; ++i) {
      L p = q_[degree - 1][i];
      for (std::size_t m = degree - 1; m-- > 0;) p = q_[m][i] + th * p;
      out[i] = x0_[i] + th * p;
    }
  }
  double start(int j, std::size_t i) const { return x0_[i][j]; }
  Polynomial<degree> poly(int j, std::size_t i) const {
    Polynomial<degree> p;
    p.c[0] = x0_[i][j];
    for (std::size_t m = 0; m < degree; ++m) p.c[m + 1] = q_[m][i][j];
    return p;
  }

 private:
  State x0_{};
  std::array<State, degree> q_{};
};

template <class T, std::size_t N, int W>
using DenseOf = std::conditional_t<T::hermite_dense, HermiteDense<T, N, W>, PolynomialDense<T, N, W>>;

// An embedded explicit Runge-Kutta pair with FSAL (the last stage is f at the new state), max-norm error
// control on the first C components and Hairer's PI step control (Lund stabilisation, beta = 0.04), on W lanes.
template <class T, std::size_t N, int W, std::size_t C = N>
class RungeKutta {
  static_assert(C <= N, "the error norm covers the first C of the N components");

 public:
  using Tableau = T;
  using L = Lane<W>;
  using State = std::array<L, N>;
  using Scalar = std::array<double, N>;
  static constexpr int width = W;
  static constexpr std::size_t S = T::stages, K = T::stages + T::extra_stages;

  RungeKutta(double rtol, double atol) : rtol_(rtol), atol_(atol) {}

  // Starts lane j at (x0, t0) with step h0; dx0 is the right-hand side there (FSAL's first stage).
  void start_lane(int j, const Scalar& x0, const Scalar& dx0, double t0, double h0) {
    for (std::size_t i = 0; i < N; ++i) {
      x_[i][j] = x0[i];
      k1_[i][j] = dx0[i];
    }
    dense_.clear(j);
    fresh_.m[j] = 0;
    t_[j] = t_old_[j] = t0;
    h_[j] = h0;
    log_err_old_[j] = kLogErrFloor;
    evaluations_[j] = 1;
  }

  // One attempt on every lane; returns the lanes that passed the error test (the others shrank h).
  template <class Sys>
  LaneMask<W> try_step(const Sys& sys) {
    Stages& s = stages_[1 - cur_];  // the other set holds the stages of lanes whose polynomial is unbuilt
    s.h = h_;
    s.x = x_;
    s.k[0] = k1_;
    stages(sys, s, std::make_index_sequence<K - 1>{});
    for (int j = 0; j < W; ++j) evaluations_[j] += K - 1;
    return control(s);
  }

  // Bounds lane j's next step; keeps the controller's own proposal when smaller.
  void limit_next_step(int j, double h_max) { h_[j] = h_max < h_[j] ? h_max : h_[j]; }

  double previous_time(int j) const { return t_old_[j]; }
  double current_time(int j) const { return t_[j]; }
  double step_size(int j) const { return h_[j]; }
  std::uint64_t evaluations(int j) const { return evaluations_[j]; }
  Scalar state(int j) const {
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = x_[i][j];
    return s;
  }
  // Every lane's state, and the state at the start of the step that the last attempt accepted (of the lanes it
  // accepted: previous_state(j), as lanes).
  const State& states() const { return x_; }
  const State& accepted_starts() const { return stages_[cur_].x; }
  // Lane j's state at previous_time(j): its dense polynomial's constant term.
  Scalar previous_state(int j) const {
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = fresh_.m[j] ? stages_[cur_].x[i][j] : dense_.start(j, i);
    return s;
  }
  // Lane j's first stage, the right-hand side at current_time (FSAL), and its replacement after a jump of the
  // right-hand side there (a fluid sample).
  Scalar derivative(int j) const {
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = k1_[i][j];
    return s;
  }
  void set_derivative(int j, const Scalar& dx) {
    for (std::size_t i = 0; i < N; ++i) k1_[i][j] = dx[i];
  }
  double dense(int j, double t, std::size_t i) const {
    built(j);
    return dense_.value(j, (t - t_old_[j]) / (t_[j] - t_old_[j]), i);
  }
  // Every lane's dense output at its own time t: the same operations as dense(), so the same bits.
  void dense_lanes(const L& t, State& s) const {
    for (int j = 0; j < W; ++j) built(j);
    dense_.values((t - t_old_) / (t_ - t_old_), s);
  }
  const L& previous_times() const { return t_old_; }
  const L& current_times() const { return t_; }
  // Lane j's component i of the dense output as a polynomial in th = (t - previous_time(j)) / (its step).
  auto dense_poly(int j, std::size_t i) const {
    built(j);
    return dense_.poly(j, i);
  }

 private:
  static constexpr double kErrFloor = 1e-4;
  static inline const double kLogErrFloor = fast_log(kErrFloor);
  static constexpr double kLn09 = -0.10536051565782630123;  // ln 0.9

  // One attempt's start, stages and new state: lane j's dense polynomial is built from them.
  struct Stages {
    L h = 0.0;
    State x{}, xnew{};
    std::array<State, K> k{};
  };

  // Rows 1..K - 1: row s < S - 1 feeds stage s, row S - 1 is the new state (FSAL), rows >= S the dense output's
  // extra stages; unrolled at compile time so that zero coefficients cost nothing.
  template <class Sys, std::size_t... R>
  [[gnu::always_inline]] void stages(const Sys& sys, Stages& s, std::index_sequence<R...>) const {
    (stage<R + 1>(sys, s), ...);
  }
  template <std::size_t Row, class Sys>
  [[gnu::always_inline]] void stage(const Sys& sys, Stages& s) const {
    State tmp;
    State& y = Row == S - 1 ? s.xnew : tmp;
    for (std::size_t i = 0; i < N; ++i) y[i] = s.x[i] + rk::increment<rk::ARow<T, Row>, Row>(s.h, s.k, i);
    sys(y, s.k[Row], t_ + T::c[Row] * s.h);  // c = 1: t + h exactly
  }

  // The max-norm error, then the PI control lane by lane.
  LaneMask<W> control(const Stages& s) {
    // err = max_i |e_i| / sc_i as num / den, the largest ratio found by cross-multiplying: one division, not C
    // (a NaN ratio is passed over, as lane_max does).
    L num = 0.0, den = 1.0;
    for (std::size_t i = 0; i < C; ++i) {
      const L e = s.h * rk::weighted<rk::ERow<T>>(s.k, i, std::make_index_sequence<S>{});
      const L sc = atol_ + rtol_ * lane_max(abs(x_[i]), abs(s.xnew[i]));
      const L a = abs(e);
      const LaneMask<W> larger = a * den > num * sc;
      num = select(larger, a, num);
      den = select(larger, sc, den);
    }
    L err = num / den;
    err = select(err < INFINITY, err, L(1e10));
    const L log_err = fast_log(err);
    const LaneMask<W> accepted = err <= 1.0;
    // 0.9 err^-q err_old^0.04 after an accepted step, 0.9 err^-q after a rejected one: one exp.
    const L factor =
        fast_exp(kLn09 - T::controller_exponent * log_err + select(accepted, 0.04 * log_err_old_, L(0.0)));
    const L h_accepted = s.h * lane_min(L(10.0), lane_max(L(0.2), factor));
    const L h_rejected = s.h * lane_max(L(0.2), factor);
    keep_dense(accepted);
    log_err_old_ = select(accepted, lane_max(log_err, L(kLogErrFloor)), log_err_old_);
    t_old_ = select(accepted, t_, t_old_);
    t_ = select(accepted, t_ + s.h, t_);
    for (std::size_t i = 0; i < N; ++i) {
      x_[i] = select(accepted, s.xnew[i], x_[i]);
      k1_[i] = select(accepted, s.k[S - 1][i], k1_[i]);  // FSAL
    }
    h_ = select(accepted, h_accepted, h_rejected);
    return accepted;
  }

  // After an attempt: a lane rejected now keeps its last polynomial, built from the previous attempt's stages
  // before the next attempt overwrites them; the accepted lanes' polynomials wait in this attempt's stages.
  void keep_dense(const LaneMask<W>& accepted) {
    for (int j = 0; j < W; ++j)
      if (fresh_.m[j] && !accepted.m[j]) build(j);
    fresh_ = accepted;
    cur_ = 1 - cur_;
  }
  void built(int j) const {
    if (fresh_.m[j]) build(j);
  }
  // Not inlined: it runs at most once per step, and inlined at every dense() call it slowed the compile.
  [[gnu::noinline]] void build(int j) const {
    dense_.build(j, stages_[cur_]);
    fresh_.m[j] = 0;
  }

  double rtol_, atol_;
  L t_ = 0.0, t_old_ = 0.0, h_ = 0.0, log_err_old_ = 0.0;
  State x_{}, k1_{};
  std::array<Stages, 2> stages_{};  // the last attempt's (cur_) and the one before
  int cur_ = 0;
  // The dense coefficients and the lanes whose coefficients are still to be built from stages_[cur_]: a cache
  // that the const dense() fills (mutable: the values seen are those of an eager build).
  mutable DenseOf<T, N, W> dense_;
  mutable LaneMask<W> fresh_{};
  std::array<std::uint64_t, W> evaluations_{};
};

template <std::size_t N, int W, std::size_t C = N>
using DormandPrince = RungeKutta<tableau::DormandPrince54, N, W, C>;
template <std::size_t N, int W, std::size_t C = N>
using Tsitouras = RungeKutta<tableau::Tsitouras54, N, W, C>;
template <std::size_t N, int W, std::size_t C = N>
using Verner = RungeKutta<tableau::Verner65, N, W, C>;

SALTATION_ISA_END
}  // namespace saltation
