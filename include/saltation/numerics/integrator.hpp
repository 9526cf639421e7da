#pragma once
// The library's adaptive embedded Runge-Kutta steppers with dense output for fixed-size states
// (docs/flight.md). Their interface is what the flight loop (flight/loop.hpp) needs of a stepper:
//   Stepper(rtol, atol, controlled);
//   initialize(sys, x0, t0, h0); step(sys) -> StepStatus; previous_time(), current_time(),
//   state(), previous_state(), dense(t, i) (component i of the dense output at t in [previous, current]),
//   limit_next_step(h), evaluations(); optionally dense_poly(i), that component as a Polynomial in the
//   fraction of the step (numerics/polynomial.hpp), on which the events find their roots.
// A system is a callable sys(const State& x, State& dxdt, double t); no heap, no std::function.
// One class, ExplicitRungeKutta, runs every pair from its tableau (numerics/tableaus.hpp); the three pairs:
//   DormandPrince (5(4), Dormand & Prince 1980), Tsitouras (5(4), Tsitouras 2011), Verner (6(5), Verner 2010).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "saltation/numerics/polynomial.hpp"
#include "saltation/numerics/tableaus.hpp"

namespace saltation {

enum class StepStatus { Accepted, Underflow, TooManyTries };

namespace rk {

// Weights as types: the stage rows, error and dense weights of a tableau, known at compile time.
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

// sum_j w(j) k[j][i] over the nonzero weights, in index order (the zeros are skipped at compile time).
template <class W, class Stages, std::size_t... J>
[[gnu::always_inline]] inline double weighted(const Stages& k, std::size_t i, std::index_sequence<J...>) {
  double s = 0.0;
  ((W::w(J) != 0.0 ? void(s += W::w(J) * k[J][i]) : void()), ...);
  return s;
}

// The single nonzero weight as (h w) k.
template <class W, class Stages, std::size_t... J>
[[gnu::always_inline]] inline double single(double h, const Stages& k, std::size_t i, std::index_sequence<J...>) {
  double s = 0.0;
  ((W::w(J) != 0.0 ? void(s = h * W::w(J) * k[J][i]) : void()), ...);
  return s;
}

template <class W, std::size_t... J>
constexpr std::size_t nonzeros(std::index_sequence<J...>) {
  return ((W::w(J) != 0.0 ? 1 : 0) + ... + 0);
}

// h sum_j w(j) k[j][i] over the first `Terms` stages; a single weight as (h w) k, the order of the
// hand-written Dormand-Prince stepper before, so that its results stay the same bit for bit.
template <class W, std::size_t Terms, class Stages>
[[gnu::always_inline]] inline double increment(double h, const Stages& k, std::size_t i) {
  constexpr auto js = std::make_index_sequence<Terms>{};
  if constexpr (nonzeros<W>(js) == 1)
    return single<W>(h, k, i, js);
  else
    return h * weighted<W>(k, i, js);
}

}  // namespace rk

// Hairer's 4th-order continuous extension of Dormand-Prince (Shampine 1986's coefficients, T::d).
template <class T, std::size_t N>
class ShampineDense {
 public:
  using State = std::array<double, N>;
  static constexpr std::size_t extra_stages = 0;

  template <class Stages>
  void prepare(const State& x, const State& xnew, const Stages& k, double h) {
    constexpr std::size_t S = T::stages;
    for (std::size_t i = 0; i < N; ++i) {
      const double ydiff = xnew[i] - x[i];
      const double bspl = h * k[0][i] - ydiff;
      r1_[i] = x[i];
      r2_[i] = ydiff;
      r3_[i] = bspl;
      r4_[i] = ydiff - h * k[S - 1][i] - bspl;
      r5_[i] = h * rk::weighted<rk::DRow<T>>(k, i, std::make_index_sequence<S>{});
    }
  }
  template <class Stages>
  void add_extra_stages(const Stages&, double) {}
  double value(double th, std::size_t i) const {
    const double th1 = 1.0 - th;
    return r1_[i] + th * (r2_[i] + th1 * (r3_[i] + th * (r4_[i] + th1 * r5_[i])));
  }
  Polynomial<4> poly(std::size_t i) const { return hermite_dense(r1_[i], r2_[i], r3_[i], r4_[i], r5_[i]); }

 private:
  State r1_{}, r2_{}, r3_{}, r4_{}, r5_{};
};

// x(t0 + th h) = x0 + h sum_s b_s(th) k_s with b_s(th) = sum_j T::r[s][j] th^(j+1): a polynomial of degree
// T::dense_degree in th, kept per component; T::extra_stages more stages complete it (added lazily).
template <class T, std::size_t N>
class PolynomialDense {
 public:
  using State = std::array<double, N>;
  static constexpr std::size_t extra_stages = T::extra_stages;
  static constexpr std::size_t D = T::dense_degree;

  template <class Stages>
  void prepare(const State& x, const State&, const Stages& k, double h) {
    x0_ = x;
    accumulate<0, T::stages>(k, h, false);
  }
  template <class Stages>
  void add_extra_stages(const Stages& k, double h) {
    accumulate<T::stages, T::stages + T::extra_stages>(k, h, true);
  }
  double value(double th, std::size_t i) const {
    double p = q_[D - 1][i];
    for (std::size_t j = D - 1; j-- > 0;) p = q_[j][i] + th * p;
    return x0_[i] + th * p;
  }
  Polynomial<D> poly(std::size_t i) const {
    Polynomial<D> p;
    p.c[0] = x0_[i];
    for (std::size_t j = 0; j < D; ++j) p.c[j + 1] = q_[j][i];
    return p;
  }

 private:
  template <std::size_t From, std::size_t To, class Stages>
  void accumulate(const Stages& k, double h, bool add) {
    for (std::size_t j = 0; j < D; ++j)
      for (std::size_t i = 0; i < N; ++i) {
        double s = 0.0;
        for (std::size_t st = From; st < To; ++st) s += T::r[st][j] * k[st][i];
        q_[j][i] = add ? q_[j][i] + h * s : h * s;
      }
  }
  State x0_{};
  std::array<State, D> q_{};
};

// An embedded explicit Runge-Kutta pair with FSAL (the last stage is f at the new state), max-norm error
// control on the first `controlled` components, Hairer's PI step control and the tableau's dense output.
// Dense outputs that need extra stages evaluate them at the first interior dense() of a step, with the
// system of that step (Verner's lazy interpolant; the system must outlive the step's dense calls).
template <class T, std::size_t N, template <class, std::size_t> class Dense = PolynomialDense>
class ExplicitRungeKutta {
 public:
  using State = std::array<double, N>;
  static constexpr std::size_t S = T::stages;
  static constexpr std::size_t K = S + Dense<T, N>::extra_stages;

  // Only the first `controlled` components enter the error norm (the rest are auxiliary states).
  ExplicitRungeKutta(double rtol, double atol, std::size_t controlled = N)
      : rtol_(rtol), atol_(atol), controlled_(std::min(controlled, N)) {}

  template <class Sys>
  void initialize(Sys& sys, const State& x0, double t0, double h0) {
    x_ = x0;
    t_ = t_old_ = t0;
    h_ = h0;
    fsal_pending_ = false;
    sys(x_, k_[0], t_);
    ++evaluations_;
  }

  // Attempts steps until one passes the error test; a rejected try shrinks h.
  template <class Sys>
  StepStatus step(Sys& sys, int max_tries = 100) {
    if (fsal_pending_) k_[0] = k_[S - 1];  // FSAL: kept until now for the previous step's dense output
    fsal_pending_ = false;
    bind(sys);
    for (int attempt = 0; attempt < max_tries; ++attempt) {
      const double h = h_;
      if (!(h > 1e-13 * std::max(1.0, std::abs(t_)))) return StepStatus::Underflow;
      stages(sys, h, std::make_index_sequence<S - 1>{});
      evaluations_ += S - 1;
      double err = error_norm(h);
      if (!std::isfinite(err)) err = 1e10;
      // Hairer's PI step control (Lund stabilisation, beta = 0.04): fewer rejections than pure I.
      const double fac11 = std::pow(err, T::controller_exponent);
      if (err <= 1.0) {
        const double factor = 0.9 / (fac11 * std::pow(err_old_, -0.04));
        err_old_ = std::max(err, 1e-4);
        dense_.prepare(x_, xnew_, k_, h);
        extra_ready_ = false;
        t_old_ = t_;
        t_ += h;
        x_old_ = x_;
        x_ = xnew_;
        fsal_pending_ = true;
        h_ = h * std::min(10.0, std::max(0.2, factor));
        return StepStatus::Accepted;
      }
      ++rejections_;
      h_ = h * std::max(0.2, 0.9 / fac11);
    }
    return StepStatus::TooManyTries;
  }

  // Bounds the next step (events ahead); keeps the controller's own proposal when smaller.
  void limit_next_step(double h_max) { h_ = std::min(h_, h_max); }

  double previous_time() const { return t_old_; }
  double current_time() const { return t_; }
  const State& state() const { return x_; }
  const State& previous_state() const { return x_old_; }  // the dense output at previous_time()
  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t rejections() const { return rejections_; }

  double dense(double t, std::size_t i) const {
    if constexpr (K > S) {
      if (t == t_) return x_[i];
      if (t == t_old_) return x_old_[i];
      if (!extra_ready_) complete_dense();
    }
    return dense_.value((t - t_old_) / (t_ - t_old_), i);
  }
  // Component i of the dense output as a polynomial in th = (t - previous_time()) / (current_time() - previous_time()).
  auto dense_poly(std::size_t i) const {
    if constexpr (K > S)
      if (!extra_ready_) complete_dense();
    return dense_.poly(i);
  }

 private:
  // Stage rows 1..S - 1: row s < S - 1 feeds stage s, row S - 1 is the new state (FSAL); rows >= S are the
  // dense output's extra stages. Unrolled at compile time so that zero coefficients cost nothing.
  template <class Sys, std::size_t... R>
  [[gnu::always_inline]] void stages(Sys& sys, double h, std::index_sequence<R...>) {
    (stage<R + 1>(sys, h, x_, R + 1 == S - 1 ? xnew_ : tmp_), ...);
  }
  template <std::size_t Row, class Sys>
  [[gnu::always_inline]] void stage(Sys& sys, double h, const State& x, State& y) const {
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + rk::increment<rk::ARow<T, Row>, Row>(h, k_, i);
    sys(y, k_[Row], t_old_or_now<Row>() + T::c[Row] * h);
  }
  // The base time of a stage: the step's start (t_ while stepping, t_old_ for the extra stages after it).
  template <std::size_t Row>
  double t_old_or_now() const { return Row < S ? t_ : t_old_; }

  double error_norm(double h) const {
    double err = 0.0;
    for (std::size_t i = 0; i < controlled_; ++i) {
      const double e = h * rk::weighted<rk::ERow<T>>(k_, i, std::make_index_sequence<S>{});
      const double sc = atol_ + rtol_ * std::max(std::abs(x_[i]), std::abs(xnew_[i]));
      err = std::max(err, std::abs(e) / sc);
    }
    return err;
  }

  // Type-erased system of the current step, for the lazy extra stages (only tableaus that have them).
  template <class Sys>
  void bind(Sys& sys) {
    if constexpr (K > S) {
      sys_ = &sys;
      rhs_ = [](void* s, const State& x, State& d, double t) { (*static_cast<Sys*>(s))(x, d, t); };
    }
  }
  void complete_dense() const {
    complete_dense(std::make_index_sequence<K - S>{});
    evaluations_ += K - S;
    dense_.add_extra_stages(k_, t_ - t_old_);
    extra_ready_ = true;
  }
  template <std::size_t... R>
  void complete_dense(std::index_sequence<R...>) const {
    const auto sys = [this](const State& x, State& d, double t) { rhs_(sys_, x, d, t); };
    const double h = t_ - t_old_;
    State y;
    (stage<S + R>(sys, h, x_old_, y), ...);
  }

  double rtol_, atol_;
  std::size_t controlled_;
  double err_old_ = 1e-4;
  double t_ = 0.0, t_old_ = 0.0, h_ = 0.0;
  State x_{}, x_old_{}, xnew_{}, tmp_{};
  // Mutable: the lazy extra stages and what they complete are filled in by the const dense().
  mutable std::array<State, K> k_{};
  mutable Dense<T, N> dense_;
  mutable bool extra_ready_ = false;
  mutable std::uint64_t evaluations_ = 0;
  bool fsal_pending_ = false;
  std::uint64_t rejections_ = 0;
  void* sys_ = nullptr;
  void (*rhs_)(void*, const State&, State&, double) = nullptr;
};

template <std::size_t N>
using DormandPrince = ExplicitRungeKutta<tableau::DormandPrince54, N, ShampineDense>;
template <std::size_t N>
using Tsitouras = ExplicitRungeKutta<tableau::Tsitouras54, N>;
template <std::size_t N>
using Verner = ExplicitRungeKutta<tableau::Verner65, N>;

}  // namespace saltation
