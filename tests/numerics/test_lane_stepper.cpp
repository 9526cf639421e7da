// The stepper on W lanes (numerics/stepper.hpp), for every tableau: each lane has the bits of the same problem
// alone on width 1, and the lazy dense output (a lane's polynomial, built when first asked for or when the lane's
// next attempt is rejected) has the bits of one built right after its accepted step.
#include <catch2/catch.hpp>

#include <array>
#include <cstddef>
#include <vector>

#include "saltation/numerics/stepper.hpp"

using namespace saltation;

namespace {
constexpr int W = 4;

// A nonlinear oscillator on T = double or Lane<W>, smooth enough for rtol 1e-9 and steep enough to reject.
struct Oscillator {
  template <class T>
  void operator()(const std::array<T, 4>& x, std::array<T, 4>& d, T) const {
    d[0] = x[2];
    d[1] = x[3];
    d[2] = -x[0] * (1.0 + x[1] * x[1]);
    d[3] = -4.0 * x[1] - 0.1 * x[0] * x[2];
  }
};

// Lane j's problem started on lane `lane` of st.
template <class Stepper>
void start(Stepper& st, int lane, int j) {
  const std::array<double, 4> x{1.0 + j, 0.5 - 0.2 * j, 0.3 * j, 1.0};
  std::array<double, 4> dx;
  Oscillator{}(x, dx, 0.0);
  st.start_lane(lane, x, dx, 0.0, 2.0);  // far too long a first step: rejections
}

template <class Stepper>
Stepper started() {
  Stepper st(1e-9, 1e-12);
  for (int j = 0; j < Stepper::width; ++j) start(st, j, j);
  return st;
}

// Lane j's dense output at the step's start, at three inner points and its end, and previous_state().
template <class Stepper>
std::vector<double> samples(const Stepper& st, int j) {
  const double t0 = st.previous_time(j), t1 = st.current_time(j);
  std::vector<double> v;
  for (const double f : {0.0, 0.25, 0.5, 0.9, 1.0})
    for (std::size_t i = 0; i < 4; ++i) v.push_back(st.dense(j, t0 + f * (t1 - t0), i));
  for (const double x : st.previous_state(j)) v.push_back(x);
  return v;
}

// Lane j's accepted step: its dense samples, times, evaluation count and state.
template <class Stepper>
std::vector<double> step_record(const Stepper& st, int j) {
  std::vector<double> v = samples(st, j);
  v.insert(v.end(), {st.previous_time(j), st.current_time(j), static_cast<double>(st.evaluations(j))});
  for (const double x : st.state(j)) v.push_back(x);
  return v;
}
}  // namespace

TEMPLATE_TEST_CASE("lane stepper: the lazy dense output has the bits of one built at once", "[numerics][lanes]",
                   (DormandPrince<4, W>), (Tsitouras<4, W>), (Verner<4, W>)) {
  const Oscillator sys;
  TestType eager = started<TestType>(), lazy = started<TestType>();
  std::array<std::vector<std::vector<double>>, W> built_at_once, built_late;
  std::array<bool, W> waiting{};  // lazy lane j's last accepted step not yet sampled
  int after_rejection = 0;
  for (int attempt = 0; attempt < 300; ++attempt) {
    const LaneMask<W> a = eager.try_step(sys), b = lazy.try_step(sys);
    for (int j = 0; j < W; ++j) {
      REQUIRE(a[j] == b[j]);
      if (a[j]) built_at_once[j].push_back(samples(eager, j));
      if (waiting[j] && !b[j]) {  // sampled after a rejection: built before this attempt overwrote its stages
        built_late[j].push_back(samples(lazy, j));
        ++after_rejection;
        waiting[j] = false;
      }
      if (b[j]) {
        if (waiting[j]) built_late[j].push_back({});  // a step never sampled
        waiting[j] = built_at_once[j].size() % 2 == 0;
        if (!waiting[j]) built_late[j].push_back(samples(lazy, j));
      }
    }
  }
  CHECK(after_rejection > 0);
  for (int j = 0; j < W; ++j) {
    REQUIRE(built_late[j].size() + waiting[j] == built_at_once[j].size());
    for (std::size_t s = 0; s < built_late[j].size(); ++s) {
      if (built_late[j][s].empty()) continue;
      CHECK(built_late[j][s] == built_at_once[j][s]);  // bit for bit
      CHECK(built_at_once[j][s][20] == built_at_once[j][s][0]);  // previous_state() is the value at t0
    }
  }
}

TEMPLATE_TEST_CASE("lane stepper: dense_poly is each lane's dense output in the fraction of its step",
                   "[numerics][lanes]", (DormandPrince<4, W>), (Tsitouras<4, W>), (Verner<4, W>)) {
  const Oscillator sys;
  TestType st = started<TestType>();
  int checked = 0;
  for (int attempt = 0; attempt < 40; ++attempt) {
    const LaneMask<W> accepted = st.try_step(sys);
    for (int j = 0; j < W; ++j) {
      if (!accepted[j]) continue;
      const double t0 = st.previous_time(j), t1 = st.current_time(j);
      for (std::size_t i = 0; i < 4; ++i)
        for (const double th : {0.0, 0.3, 0.7, 1.0})
          CHECK(st.dense_poly(j, i)(th) == Approx(st.dense(j, t0 + th * (t1 - t0), i)).epsilon(1e-13).margin(1e-15));
      CHECK(st.dense_poly(j, 1)(0.0) == st.previous_state(j)[1]);
      ++checked;
    }
  }
  CHECK(checked > 20);
}

TEMPLATE_TEST_CASE("lane stepper: each lane has the bits of its problem alone on width 1", "[numerics][lanes]",
                   (DormandPrince<4, W>), (Tsitouras<4, W>), (Verner<4, W>)) {
  using One = RungeKutta<typename TestType::Tableau, 4, 1>;
  const Oscillator sys;
  TestType lanes = started<TestType>();
  std::array<One, W> alone{One(1e-9, 1e-12), One(1e-9, 1e-12), One(1e-9, 1e-12), One(1e-9, 1e-12)};
  std::array<std::vector<std::vector<double>>, W> wide, narrow;
  for (int j = 0; j < W; ++j) start(alone[j], 0, j);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const LaneMask<W> accepted = lanes.try_step(sys);
    for (int j = 0; j < W; ++j) {
      const LaneMask<1> a = alone[j].try_step(sys);
      REQUIRE(a[0] == accepted[j]);
      if (!a[0]) continue;
      wide[j].push_back(step_record(lanes, j));
      narrow[j].push_back(step_record(alone[j], 0));
    }
  }
  for (int j = 0; j < W; ++j) {
    CHECK(wide[j].size() > 20);
    CHECK(wide[j] == narrow[j]);  // bit for bit (no NaN among them)
  }
}
