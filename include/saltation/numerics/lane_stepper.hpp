#pragma once
// Dormand-Prince 5(4) on W independent problems at once, one per lane (flight/lanes.hpp): the tableau, error
// norm and dense output of numerics/integrator.hpp, with every lane's own time, step size and accept/reject.
// One call of try_step() is one attempt on every lane. The PI controller raises err to its powers with
// fast_exp of a sum of multiples of fast_log(err) instead of std::pow (one log and one exp per attempt).
// The error norm covers the first C components, a compile-time count so that its loop is vector code. The dense
// output is lazy: an attempt keeps its stages, and a lane's polynomial is built (scalar, with the operations of
// the vector formula, so the same bits) when dense() first asks for it, or when the lane's next attempt is
// rejected (the attempt after that overwrites the stages); most steps never need one (loop.hpp, value_at).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "saltation/numerics/lane_math.hpp"
#include "saltation/numerics/polynomial.hpp"

namespace saltation {

template <std::size_t N, int W, std::size_t C = N>
class LaneDormandPrince {
  static_assert(C <= N, "the error norm covers the first C of the N components");

 public:
  using L = Lane<W>;
  using State = std::array<L, N>;
  using Scalar = std::array<double, N>;

  LaneDormandPrince(double rtol, double atol) : rtol_(rtol), atol_(atol) {}

  // Starts lane j at (x0, t0) with step h0; dx0 is the right-hand side there (FSAL's first stage).
  void start_lane(int j, const Scalar& x0, const Scalar& dx0, double t0, double h0) {
    for (std::size_t i = 0; i < N; ++i) {
      x_[i][j] = x0[i];
      k1_[i][j] = dx0[i];
      r1_[i][j] = r2_[i][j] = r3_[i][j] = r4_[i][j] = r5_[i][j] = 0.0;
    }
    fresh_.m[j] = 0;
    t_[j] = t_old_[j] = t0;
    h_[j] = h0;
    log_err_old_[j] = kLogErrFloor;
    evaluations_[j] = 1;
  }

  // One attempt on every lane; returns the lanes that passed the error test (the others shrank h).
  template <class Sys>
  LaneMask<W> try_step(const Sys& sys) {
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5;
    static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                            a54 = -212.0 / 729;
    static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                            a65 = -5103.0 / 18656;
    static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                            b6 = 11.0 / 84;
    Stages& s = stages_[1 - cur_];  // the other set holds the stages of lanes whose polynomial is unbuilt
    const L h = h_, t = t_;
    s.h = h;
    for (std::size_t i = 0; i < N; ++i) {
      s.x[i] = x_[i];
      s.k1[i] = k1_[i];
    }
    State tmp;
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * a21 * k1_[i];
    sys(tmp, k2_, t + c2 * h);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
    sys(tmp, s.k3, t + c3 * h);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * s.k3[i]);
    sys(tmp, s.k4, t + c4 * h);
    for (std::size_t i = 0; i < N; ++i)
      tmp[i] = x_[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * s.k3[i] + a54 * s.k4[i]);
    sys(tmp, s.k5, t + c5 * h);
    for (std::size_t i = 0; i < N; ++i)
      tmp[i] = x_[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * s.k3[i] + a64 * s.k4[i] + a65 * s.k5[i]);
    sys(tmp, s.k6, t + h);
    for (std::size_t i = 0; i < N; ++i)
      s.xnew[i] = x_[i] + h * (b1 * k1_[i] + b3 * s.k3[i] + b4 * s.k4[i] + b5 * s.k5[i] + b6 * s.k6[i]);
    sys(s.xnew, s.k7, t + h);
    for (int j = 0; j < W; ++j) evaluations_[j] += 6;
    return control(h, s);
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
  // Lane j's state at previous_time(j): its dense polynomial's constant term.
  Scalar previous_state(int j) const {
    const State& x0 = fresh_.m[j] ? stages_[cur_].x : r1_;
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = x0[i][j];
    return s;
  }
  // Lane j's first stage, the right-hand side at current_time (FSAL), and its replacement after a jump of the
  // right-hand side there (flight/lanes.hpp, at a fluid sample).
  Scalar derivative(int j) const {
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = k1_[i][j];
    return s;
  }
  void set_derivative(int j, const Scalar& dx) {
    for (std::size_t i = 0; i < N; ++i) k1_[i][j] = dx[i];
  }
  double dense(int j, double t, std::size_t i) const {
    if (fresh_.m[j]) build_dense(j, stages_[cur_]);
    const double th = (t - t_old_[j]) / (t_[j] - t_old_[j]), th1 = 1.0 - th;
    return r1_[i][j] + th * (r2_[i][j] + th1 * (r3_[i][j] + th * (r4_[i][j] + th1 * r5_[i][j])));
  }
  // Every lane's dense output at its own time t (a lane's polynomial built first where dense() would build it):
  // the same operations as dense(), so the same bits.
  void dense_lanes(const L& t, State& s) const {
    for (int j = 0; j < W; ++j)
      if (fresh_.m[j]) build_dense(j, stages_[cur_]);
    const L th = (t - t_old_) / (t_ - t_old_), th1 = 1.0 - th;
    for (std::size_t i = 0; i < N; ++i) s[i] = r1_[i] + th * (r2_[i] + th1 * (r3_[i] + th * (r4_[i] + th1 * r5_[i])));
  }
  const L& previous_times() const { return t_old_; }
  const L& current_times() const { return t_; }
  // Lane j's component i of the dense output as a polynomial in th = (t - previous_time(j)) / (its step).
  Polynomial<4> dense_poly(int j, std::size_t i) const {
    if (fresh_.m[j]) build_dense(j, stages_[cur_]);
    return hermite_dense(r1_[i][j], r2_[i][j], r3_[i][j], r4_[i][j], r5_[i][j]);
  }

 private:
  static constexpr double kErrFloor = 1e-4;
  static inline const double kLogErrFloor = fast_log(kErrFloor);
  static constexpr double kLn09 = -0.10536051565782630123;  // ln 0.9

  // One attempt's stages (k2 is not needed by the dense output) and its start: lane j's dense polynomial is
  // built from them.
  struct Stages {
    L h = 0.0;
    State x{}, k1{}, k3{}, k4{}, k5{}, k6{}, k7{}, xnew{};
  };

  // The max-norm error, then Hairer's PI control (beta = 0.04) lane by lane, as DormandPrince::step.
  LaneMask<W> control(const L& h, const Stages& s) {
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                            e6 = 22.0 / 525, e7 = -1.0 / 40;
    // err = max_i |e_i| / sc_i as num / den, the largest ratio found by cross-multiplying: one division, not C
    // (a NaN ratio is passed over, as lane_max does).
    L num = 0.0, den = 1.0;
    for (std::size_t i = 0; i < C; ++i) {
      const L e = h * (e1 * k1_[i] + e3 * s.k3[i] + e4 * s.k4[i] + e5 * s.k5[i] + e6 * s.k6[i] + e7 * s.k7[i]);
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
    // 0.9 err^-0.17 err_old^0.04 after an accepted step, 0.9 err^-0.17 after a rejected one: one exp.
    const L factor = fast_exp(kLn09 - 0.17 * log_err + select(accepted, 0.04 * log_err_old_, L(0.0)));
    const L h_accepted = h * lane_min(L(10.0), lane_max(L(0.2), factor));
    const L h_rejected = h * lane_max(L(0.2), factor);
    keep_dense(accepted);
    log_err_old_ = select(accepted, lane_max(log_err, L(kLogErrFloor)), log_err_old_);
    t_old_ = select(accepted, t_, t_old_);
    t_ = select(accepted, t_ + h, t_);
    for (std::size_t i = 0; i < N; ++i) {
      x_[i] = select(accepted, s.xnew[i], x_[i]);
      k1_[i] = select(accepted, s.k7[i], k1_[i]);  // FSAL
    }
    h_ = select(accepted, h_accepted, h_rejected);
    return accepted;
  }

  // After an attempt: a lane rejected now keeps its last polynomial, built from the previous attempt's stages
  // before the next attempt overwrites them; the accepted lanes' polynomials wait in this attempt's stages.
  void keep_dense(const LaneMask<W>& accepted) {
    for (int j = 0; j < W; ++j)
      if (fresh_.m[j] && !accepted.m[j]) build_dense(j, stages_[cur_]);
    fresh_ = accepted;
    cur_ = 1 - cur_;
  }

  // Lane j's dense coefficients from the stages of its last accepted step (the vector formula's operations).
  // Not inlined: it runs at most once per step, and inlined at every dense() call it slowed the lanes' compile.
  [[gnu::noinline]] void build_dense(int j, const Stages& s) const {
    static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                            d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                            d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
    const double h = s.h[j];
    for (std::size_t i = 0; i < N; ++i) {
      const double ydiff = s.xnew[i][j] - s.x[i][j];
      const double bspl = h * s.k1[i][j] - ydiff;
      r1_[i][j] = s.x[i][j];
      r2_[i][j] = ydiff;
      r3_[i][j] = bspl;
      r4_[i][j] = ydiff - h * s.k7[i][j] - bspl;
      r5_[i][j] = h * (d1 * s.k1[i][j] + d3 * s.k3[i][j] + d4 * s.k4[i][j] + d5 * s.k5[i][j] + d6 * s.k6[i][j] +
                       d7 * s.k7[i][j]);
    }
    fresh_.m[j] = 0;
  }

  double rtol_, atol_;
  L t_ = 0.0, t_old_ = 0.0, h_ = 0.0, log_err_old_ = 0.0;
  State x_{}, k1_{}, k2_{};
  std::array<Stages, 2> stages_{};  // the last attempt's (cur_) and the one before
  int cur_ = 0;
  // The dense coefficients, and the lanes whose coefficients are still to be built from stages_[cur_]: a cache
  // that the const dense() fills (mutable: the values seen are those of an eager build).
  mutable State r1_{}, r2_{}, r3_{}, r4_{}, r5_{};
  mutable LaneMask<W> fresh_{};
  std::array<std::uint64_t, W> evaluations_{};
};

}  // namespace saltation
