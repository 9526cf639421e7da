#pragma once
// Dormand-Prince 5(4) on W independent problems at once, one per lane (flight/lanes.hpp): the tableau, error
// norm and dense output of numerics/integrator.hpp, with every lane's own time, step size and accept/reject.
// One call of try_step() is one attempt on every lane. The PI controller raises err to its powers with
// fast_exp of a sum of multiples of fast_log(err) instead of std::pow (one log and one exp per attempt).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "saltation/numerics/lane_math.hpp"

namespace saltation {

template <std::size_t N, int W>
class LaneDormandPrince {
 public:
  using L = Lane<W>;
  using State = std::array<L, N>;
  using Scalar = std::array<double, N>;

  LaneDormandPrince(double rtol, double atol, std::size_t controlled)
      : rtol_(rtol), atol_(atol), controlled_(controlled < N ? controlled : N) {}

  // Starts lane j at (x0, t0) with step h0; dx0 is the right-hand side there (FSAL's first stage).
  void start_lane(int j, const Scalar& x0, const Scalar& dx0, double t0, double h0) {
    for (std::size_t i = 0; i < N; ++i) {
      x_[i][j] = x0[i];
      k1_[i][j] = dx0[i];
      r1_[i][j] = r2_[i][j] = r3_[i][j] = r4_[i][j] = r5_[i][j] = 0.0;
    }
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
    const L h = h_, t = t_;
    State tmp;
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * a21 * k1_[i];
    sys(tmp, k2_, t + c2 * h);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
    sys(tmp, k3_, t + c3 * h);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x_[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]);
    sys(tmp, k4_, t + c4 * h);
    for (std::size_t i = 0; i < N; ++i)
      tmp[i] = x_[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
    sys(tmp, k5_, t + c5 * h);
    for (std::size_t i = 0; i < N; ++i)
      tmp[i] = x_[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i]);
    sys(tmp, k6_, t + h);
    for (std::size_t i = 0; i < N; ++i)
      xnew_[i] = x_[i] + h * (b1 * k1_[i] + b3 * k3_[i] + b4 * k4_[i] + b5 * k5_[i] + b6 * k6_[i]);
    sys(xnew_, k7_, t + h);
    for (int j = 0; j < W; ++j) evaluations_[j] += 6;
    return control(h);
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
    Scalar s;
    for (std::size_t i = 0; i < N; ++i) s[i] = r1_[i][j];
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
    const double th = (t - t_old_[j]) / (t_[j] - t_old_[j]), th1 = 1.0 - th;
    return r1_[i][j] + th * (r2_[i][j] + th1 * (r3_[i][j] + th * (r4_[i][j] + th1 * r5_[i][j])));
  }

 private:
  static constexpr double kErrFloor = 1e-4;
  static inline const double kLogErrFloor = fast_log(kErrFloor);
  static constexpr double kLn09 = -0.10536051565782630123;  // ln 0.9

  // The max-norm error, then Hairer's PI control (beta = 0.04) lane by lane, as DormandPrince::step.
  LaneMask<W> control(const L& h) {
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                            e6 = 22.0 / 525, e7 = -1.0 / 40;
    L err = 0.0;
    for (std::size_t i = 0; i < controlled_; ++i) {
      const L e = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] + e7 * k7_[i]);
      const L sc = atol_ + rtol_ * lane_max(abs(x_[i]), abs(xnew_[i]));
      err = lane_max(err, abs(e) / sc);
    }
    err = select(err < INFINITY, err, L(1e10));
    const L log_err = fast_log(err);
    const LaneMask<W> accepted = err <= 1.0;
    // 0.9 err^-0.17 err_old^0.04 after an accepted step, 0.9 err^-0.17 after a rejected one: one exp.
    const L factor = fast_exp(kLn09 - 0.17 * log_err + select(accepted, 0.04 * log_err_old_, L(0.0)));
    const L h_accepted = h * lane_min(L(10.0), lane_max(L(0.2), factor));
    const L h_rejected = h * lane_max(L(0.2), factor);
    prepare_dense(h, accepted);
    log_err_old_ = select(accepted, lane_max(log_err, L(kLogErrFloor)), log_err_old_);
    t_old_ = select(accepted, t_, t_old_);
    t_ = select(accepted, t_ + h, t_);
    for (std::size_t i = 0; i < N; ++i) {
      x_[i] = select(accepted, xnew_[i], x_[i]);
      k1_[i] = select(accepted, k7_[i], k1_[i]);  // FSAL
    }
    h_ = select(accepted, h_accepted, h_rejected);
    return accepted;
  }

  void prepare_dense(const L& h, const LaneMask<W>& accepted) {
    static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                            d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                            d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
    for (std::size_t i = 0; i < N; ++i) {
      const L ydiff = xnew_[i] - x_[i];
      const L bspl = h * k1_[i] - ydiff;
      r1_[i] = select(accepted, x_[i], r1_[i]);
      r2_[i] = select(accepted, ydiff, r2_[i]);
      r3_[i] = select(accepted, bspl, r3_[i]);
      r4_[i] = select(accepted, ydiff - h * k7_[i] - bspl, r4_[i]);
      r5_[i] = select(accepted,
                      h * (d1 * k1_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] + d7 * k7_[i]), r5_[i]);
    }
  }

  double rtol_, atol_;
  std::size_t controlled_;
  L t_ = 0.0, t_old_ = 0.0, h_ = 0.0, log_err_old_ = 0.0;
  State x_{}, xnew_{}, k1_{}, k2_{}, k3_{}, k4_{}, k5_{}, k6_{}, k7_{};
  State r1_{}, r2_{}, r3_{}, r4_{}, r5_{};
  std::array<std::uint64_t, W> evaluations_{};
};

}  // namespace saltation
