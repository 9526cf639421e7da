#pragma once
// A scalar problem on the one lane of RungeKutta<T, N, 1> (numerics/stepper.hpp), with a scalar stepper's
// interface: step() attempts until one is accepted (at most 100 tries).
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "saltation/numerics/stepper.hpp"

namespace saltation::testing {

template <class Stepper>
class SingleLane {
  static_assert(Stepper::width == 1, "a scalar problem runs on width 1");

 public:
  using Scalar = typename Stepper::Scalar;
  static constexpr std::size_t N = std::tuple_size_v<Scalar>;

  SingleLane(double rtol, double atol) : st_(rtol, atol) {}

  // sys(x, dx, t) on std::array<double, N>, the stepper started at (x0, t0) with step h0.
  template <class Sys>
  void initialize(const Sys& sys, const Scalar& x0, double t0, double h0) {
    Scalar dx0;
    sys(x0, dx0, t0);
    st_.start_lane(0, x0, dx0, t0, h0);
  }
  template <class Sys>
  bool step(const Sys& sys) {
    const auto on_lane = [&sys](const typename Stepper::State& x, typename Stepper::State& d, Lane<1> t) {
      Scalar xs, ds;
      for (std::size_t i = 0; i < N; ++i) xs[i] = x[i][0];
      sys(xs, ds, t[0]);
      for (std::size_t i = 0; i < N; ++i) d[i] = ds[i];
    };
    for (int tries = 0; tries < 100; ++tries)
      if (st_.try_step(on_lane)[0]) return true;
    return false;
  }

  void limit_next_step(double h) { st_.limit_next_step(0, h); }
  double previous_time() const { return st_.previous_time(0); }
  double current_time() const { return st_.current_time(0); }
  Scalar state() const { return st_.state(0); }
  Scalar previous_state() const { return st_.previous_state(0); }
  double dense(double t, std::size_t i) const { return st_.dense(0, t, i); }
  auto dense_poly(std::size_t i) const { return st_.dense_poly(0, i); }
  std::uint64_t evaluations() const { return st_.evaluations(0); }

 private:
  Stepper st_;
};

}  // namespace saltation::testing
