#pragma once
// The events and observers of the integration loop (flight/engine.hpp), kept apart from its stepper and system as
// Boost.odeint keeps them (docs/flight.md). Each runs on one lane's dense output through a stepper view with
// dense(t, i), dense_poly(i), state(), previous_state(), previous_time(), current_time(), limit_next_step(h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

#include "saltation/core/progress.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/flight/setup.hpp"
#include "saltation/flight/turbulent_flow.hpp"
#include "saltation/numerics/isa.hpp"
#include "saltation/numerics/polynomial.hpp"
#include "saltation/physics/bed_row.hpp"
#include "saltation/physics/landing.hpp"

namespace saltation::flight {

// One collision with the grain's mirror image (u, -v), alpha weighted by the approach rate (docs/flight.md);
// defined once, outside the instruction-set namespace.
void stochastic_collision(double& u, double& v, const ContactLaw& contact, Engine& engine);
// An exponential deviate of the given mean from the grain's stream (the generator's code stays baseline).
double exponential_draw(double mean, Engine& engine);

SALTATION_ISA_BEGIN

// The root of g on [lo, hi] from its values there, of opposite signs (an end where g = 0 is the root). The
// secant method from the linear interpolation, inside a bracket that it keeps, so it never leaves [lo, hi]:
// a step that would leave the bracket, or is not half the step before last, bisects instead (Brent's
// safeguard; a multiple root, a grazing impact, converges linearly in ~100 evaluations); a step below tol is
// stretched to tol, which closes the bracket around a converged estimate. It ends when the bracket is at most 2 tol wide,
// tol = 5e-13 of [lo, hi] (at least 2 ulps): an impact time within 1e-12 of its step moves the impact point
// by 1e-12 of the step's travel, below the dense output's own error at any accepted rtol. Returns the end of
// smaller |g| (~6 evaluations for an impact or an apex; Boost's toms748 took as many, at 4x the cost). The events
// solve the steppers' dense polynomials by polynomial_root instead (DenseRoots), to the same tolerance in theta.
// rel_tol replaces 5e-13 when given.
template <class G>
double locate(G&& g, double lo, double hi, double glo, double ghi, double rel_tol = 5e-13) {
  if (glo == 0.0 || ghi == 0.0) return glo == 0.0 ? lo : hi;
  const double tol = std::max(rel_tol * (hi - lo), 2.0 * std::numeric_limits<double>::epsilon() *
                                                     std::max(std::abs(lo), std::abs(hi)));
  double x0 = lo, g0 = glo, x1 = hi, g1 = ghi;   // the last two iterates; x1 is an end of the bracket
  double last = 2.0 * (hi - lo), before = last;  // the last two steps
  bool stretched = false;
  while (hi - lo > 2.0 * tol) {
    double s = x1 - g1 * (x1 - x0) / (g1 - g0);
    const double step = std::abs(s - x1);
    const bool tiny = step < tol;
    if (tiny && !stretched)
      s = x1 == lo ? lo + tol : hi - tol;
    else if (tiny || !(s > lo && s < hi) || step > 0.5 * before)
      s = 0.5 * (lo + hi);
    stretched = tiny && !stretched;
    before = last;
    last = std::abs(s - x1);
    const double gs = g(s);
    if (gs == 0.0) return s;
    const bool low_side = (gs < 0.0) == (glo < 0.0);
    (low_side ? lo : hi) = s;
    (low_side ? glo : ghi) = gs;
    x0 = x1;
    g0 = g1;
    x1 = s;
    g1 = gs;
  }
  return std::abs(glo) < std::abs(ghi) ? lo : hi;
}

// Component i of the dense output at t; at the step's ends the stepper's states there, so that the checks
// every step makes cost no polynomial.
template <class Stepper>
[[gnu::always_inline]] inline double value_at(const Stepper& st, double t, std::size_t i) {
  if (t == st.current_time()) return st.state()[i];
  if (t == st.previous_time()) return st.previous_state()[i];
  return st.dense(t, i);
}

// The roots of the events on one step's dense output. A stepper with dense_poly (numerics/stepper.hpp) gives a
// component as a polynomial in theta, the fraction of the step, fetched once and solved by polynomial_root
// (Halley's method, ~2 evaluations of p and its derivatives, no conversion of t per evaluation); a point is kept as
// t and theta, so the value there needs no division either. Other steppers (exact paths in tests) are solved by
// locate on dense(t).
template <class Stepper, class = void>
struct DenseRoots {
  struct At {
    double t;
  };
  const Stepper& st;
  At at(double t) const { return {t}; }
  // The root of component i minus `level` between a and b, where it is ga and gb (to rel_tol of [a, b]).
  At root(std::size_t i, double level, At a, At b, double ga, double gb, double rel_tol = 5e-13) const {
    return {locate([&](double t) { return st.dense(t, i) - level; }, a.t, b.t, ga, gb, rel_tol)};
  }
  double value(std::size_t i, At x) const { return st.dense(x.t, i); }
};

template <class Stepper>
struct DenseRoots<Stepper, std::void_t<decltype(std::declval<const Stepper&>().dense_poly(std::size_t{}))>> {
  struct At {
    double t, theta;
  };
  const Stepper& st;
  At at(double t) const {
    const double t0 = st.previous_time(), t1 = st.current_time();
    return {t, t == t0 ? 0.0 : t == t1 ? 1.0 : (t - t0) / (t1 - t0)};
  }
  At root(std::size_t i, double level, At a, At b, double ga, double gb, double rel_tol = 5e-13) const {
    auto p = st.dense_poly(i);
    p.c[0] -= level;
    const double theta = polynomial_root(p, a.theta, b.theta, ga, gb, rel_tol);
    if (theta == a.theta || theta == b.theta) return theta == a.theta ? a : b;  // an end: its t exactly
    const double t0 = st.previous_time();
    return {t0 + theta * (st.current_time() - t0), theta};
  }
  double value(std::size_t i, At x) const { return st.dense_poly(i)(x.theta); }
};

// Event: impact, the centre crossing the contact plane y = 1/2 downward (the bed of the uniform law;
// as the loop's `bed` it flies from that plane and records nothing more).
struct ImpactEvent {
  bool landed;
  double t;  // the impact time when landed, else the end of the searched interval

  // Searches [t0, te]. A step that starts on the plane (takeoff) is bracketed from its apex instead;
  // a rise below round-off lands at its apex. A takeoff step that ends below the plane rising again (a grazing
  // takeoff: the grain rose, sank below the plane and the near-bed lift turned it up within one step) has no
  // apex bracket: its descent is found by scan_from_plane. Landing at t0 = 0 is a takeoff that does not leave
  // the plane (the loop's NoTakeoff).
  template <class Stepper>
  [[gnu::always_inline]] static ImpactEvent locate_in(const Stepper& st, double t0, double te) {
    const double g_end = value_at(st, te, 1) - 0.5;
    if (!(g_end < 0.0)) return {false, te};
    const DenseRoots<Stepper> d{st};
    auto a = d.at(t0);
    const auto e = d.at(te);
    double ga = value_at(st, t0, 1) - 0.5;
    if (ga <= 0.0) {
      const double va = value_at(st, t0, 3), vb = value_at(st, te, 3);
      if (va > 0.0 && vb > 0.0) return {true, scan_from_plane(d, a, e, g_end)};
      if (va > 0.0) a = d.root(3, 0.0, a, e, va, vb);
      ga = d.value(1, a) - 0.5;
    }
    return {true, ga > 0.0 ? d.root(1, 0.5, a, e, ga, g_end).t : a.t};
  }

  // The first descent through the plane in (a, e] of a step that starts on it moving up and ends below it: of 8
  // equal samples of (a, b], b = e, the first not above the plane brackets it with the sample before; when that is
  // the first sample, the rise lies within the first eighth, b moves there and the scan repeats. After 16 scans
  // (8^-16 of the step) the rise is below round-off: a.t, no takeoff.
  template <class Roots>
  [[gnu::noinline]] static double scan_from_plane(const Roots& d, typename Roots::At a, typename Roots::At e,
                                                  double g_end) {
    auto b = e;
    double gb = g_end;
    for (int scan = 0; scan < 16; ++scan) {
      auto above = a;
      double g_above = 0.0;
      for (int k = 1; k <= 8; ++k) {
        const auto s = k == 8 ? b : d.at(a.t + (b.t - a.t) * (k / 8.0));
        const double gs = k == 8 ? gb : d.value(1, s) - 0.5;
        if (gs > 0.0) {
          above = s;
          g_above = gs;
          continue;
        }
        if (k > 1) return d.root(1, 0.5, above, s, g_above, gs).t;
        b = s;
        gb = gs;
        break;
      }
    }
    return a.t;
  }

  // Descending: end the next step at the linearly predicted impact, so that its stages do not reach below
  // the plane, where the near-bed flow is steep and then zero; a falling grain accelerates, so the step
  // mostly lands (1.5 x the prediction cost 0.25 rejections per hop, docs/performance.md "Evaluations per hop").
  template <class Stepper>
  [[gnu::always_inline]] static void limit_next_step(Stepper& st) {
    const auto& x = st.state();
    if (x[3] < 0.0) st.limit_next_step(std::max((x[1] - 0.5) / -x[3], 1e-3));
  }
  static constexpr double start_height() { return 0.5; }
  template <class Stepper>
  static void record(const Stepper&, double, Flight&) {}
};

// Event (bed.collision_angle_pdf = landing-position, or the random bed): the first contact with the bed row of
// landing.hpp and bed_row.hpp, the centre within D of the nearest sphere centre. Searched on the dense output by
// conservative advancement: the next sample is no farther along the path than the distance to the nearest contact
// circle (speed bounded by 1.25 x the larger end speed), but at least kChord D of path or 1/kSamples of the step,
// whichever is shorter, so only a path that crosses a contact circle along a chord shorter than kChord (depth
// < kChord^2 / 8 = 5e-5 D) can be missed; a grain leaving a contact (a rebound, its gap near 0) costs at most
// max(kSamples, L / kChord) samples for a step of path length L. A step whose ends are above the
// highest contact circle near them, with no lowest point between, is skipped unsearched. A takeoff in contact (a
// rebound) must clear the bed first; one that does not within its first step lands where it started (at t = 0:
// the loop ends it as NoTakeoff).
class BedContactEvent {
 public:
  BedContactEvent() = default;
  // `spheres`: the grain's cache of its bed (start.key), shared over its hops; without it the event draws its own.
  explicit BedContactEvent(const BedPlace& start, const BedGeometry& bed = BedGeometry{},
                           const BedSphereCache* spheres = nullptr)
      : start_(start), bed_(bed), shared_(spheres), own_(bed, start.key), top_(bed_contact_top(bed)),
        lowest_(kPocket - (bed.periodic() ? 0.0 : kElevationTruncation * bed.elevation_sd)) {}
  double start_height() const { return start_.y; }
  static constexpr int kWindow = 8;  // the most spheres local_top takes the top of

  // A step that LaneBedClearance found above the bed, ended at te: what locate_in returns for it.
  ImpactEvent passes_above(double te) {
    cleared_ = true;
    return {false, te};
  }
  // The top of the contact circle of the random bed's sphere k (local_top's values).
  double circle_top(std::int64_t k) const { return sphere(k).y + 1.0; }

  template <class Stepper>
  [[gnu::always_inline]] ImpactEvent locate_in(const Stepper& st, double t0, double te) {
    const auto gap_at = [&](double t) { return gap(value_at(st, t, 0), value_at(st, t, 1)); };
    const Point a = point_at(st, t0), e = point_at(st, te);
    if (above_bed(a, e)) {
      cleared_ = true;
      return {false, te};
    }
    const auto speed = [](const Point& p) { return std::sqrt(p[2] * p[2] + p[3] * p[3]); };
    const double vmax = std::max(1.25 * std::max(speed(a), speed(e)), 1e-300);
    const double least = std::min((te - t0) / kSamples, kChord / vmax);
    double ta = t0, ga = gap(a[0], a[1]);
    cleared_ = cleared_ || ga > 0.0;
    while (ta < te) {
      const double distance = std::sqrt(std::max(ga, 0.0) + 1.0) - 1.0;
      const double tb = std::min(te, ta + std::max(distance / vmax, least)), gb = gap_at(tb);
      if (gb < 0.0 && cleared_) return {true, ga > 0.0 ? locate(gap_at, ta, tb, ga, gb) : ta};
      cleared_ = cleared_ || gb > 0.0;
      ta = tb;
      ga = gb;
    }
    return {!cleared_, cleared_ ? te : t0};
  }

  // Descending: end the next step a little past the linearly predicted passage through the lowest contact height
  // (a pocket of the regular row, sqrt(3)/2 - 1/2, lowered by the random bed's deepest sphere); ImpactEvent's plane
  // is flat, this row is not.
  template <class Stepper>
  [[gnu::always_inline]] void limit_next_step(Stepper& st) const {
    const auto& x = st.state();
    if (x[3] < 0.0) st.limit_next_step(std::max(1.5 * (x[1] - lowest_) / -x[3], 1e-3));
  }

  // The contact's alpha, the struck sphere and the grain's place there, from which a rebound starts the next hop.
  template <class Stepper>
  void record(const Stepper& st, double t_end, Flight& f) const {
    const double x = st.dense(t_end, 0), y = st.dense(t_end, 1);
    if (bed_.periodic()) {
      f.contact_alpha = bed_contact_alpha(x, y, start_.phase);
    } else {
      const std::int64_t k = nearest_sphere(x, y).k;
      const BedSphere c = sphere(k);
      f.contact_alpha = std::atan2(y - c.y, x - c.x);
      f.struck_sphere = k;
    }
    f.end = place_at(start_, x, y, bed_.periodic());
  }

 private:
  static constexpr double kSamples = 16.0;
  static constexpr double kChord = 0.02;
  static constexpr double kPocket = 0.36602540378443865;
  using Point = std::array<double, 4>;  // x, y, u, v

  // Whether the path between the step's ends a and e stays above every contact circle: its ends above the highest
  // one (near them, on the random bed, when x moves one way) and no lowest point between (v_y not - then +).
  bool above_bed(const Point& a, const Point& e) const {
    if (a[3] < 0.0 && e[3] > 0.0) return false;
    if (a[1] > top_ && e[1] > top_) return true;
    if (bed_.periodic()) return false;
    if ((a[2] > 0.0) != (e[2] > 0.0)) return false;
    const double local = local_top(std::min(a[0], e[0]) - 1.0, std::max(a[0], e[0]) + 1.0);
    return a[1] > local && e[1] > local;
  }

  // x, y, u, v at t: value_at's values (the stepper's states at its step's ends), each state read once.
  template <class Stepper>
  static Point point_at(const Stepper& st, double t) {
    const bool current = t == st.current_time();
    if (current || t == st.previous_time()) {
      const auto s = current ? st.state() : st.previous_state();
      return {s[0], s[1], s[2], s[3]};
    }
    return {st.dense(t, 0), st.dense(t, 1), st.dense(t, 2), st.dense(t, 3)};
  }

  // The highest contact-circle top of the random bed's spheres centred in [xa, xb] (the global top for a long span).
  double local_top(double xa, double xb) const {
    const double j = bed_.spacing_jitter;
    const std::int64_t k0 = index_floor(xa - start_.phase - j), k1 = index_floor(xb - start_.phase + j) + 1;
    if (k1 - k0 > kWindow) return top_;
    double top = -std::numeric_limits<double>::infinity();
    for (std::int64_t k = k0; k <= k1; ++k) top = std::max(top, circle_top(k));
    return top;
  }

  // |p - c|^2 - 1 for the nearest bed sphere centre c: negative inside its contact circle.
  double gap(double x, double y) const {
    return bed_.periodic() ? bed_gap(x, y, start_.phase) : nearest_sphere(x, y).d2 - 1.0;
  }
  // The random bed's sphere nearest to (x, y), among the three whose index is nearest x (|xi| < 1/2), and the
  // squared distance to its centre.
  struct Nearest {
    std::int64_t k;
    double d2;
  };
  Nearest nearest_sphere(double x, double y) const {
    const std::int64_t k0 = index_floor(x - start_.phase + 0.5);
    Nearest best{k0, std::numeric_limits<double>::infinity()};
    for (std::int64_t k = k0 - 1; k <= k0 + 1; ++k) {
      const BedSphere c = sphere(k);
      const double d2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
      if (d2 < best.d2) best = {k, d2};
    }
    return best;
  }
  static std::int64_t index_floor(double x) { return static_cast<std::int64_t>(std::floor(x)); }
  // Sphere k in the flight frame.
  BedSphere sphere(std::int64_t k) const {
    const BedSphere& s = shared_ ? (*shared_)(k) : own_(k);
    return {s.x + start_.phase, s.y};
  }

  BedPlace start_;
  BedGeometry bed_;
  const BedSphereCache* shared_ = nullptr;
  BedSphereCache own_;
  double top_ = 0.5, lowest_ = kPocket;
  bool cleared_ = false;  // the gap has been positive: the grain is off the bed
};

// BedContactEvent's above_bed for every lane's accepted step at once, by the same rule from the same values (so
// with the same outcome): the lanes it clears skip the scalar search (the random bed's contact search in lanes,
// docs/performance.md). Each lane keeps the contact-circle tops of kSpan spheres in a row of its grain's bed; a
// lane whose window of spheres leaves its row is left to the scalar check this step, and its row is redrawn.
template <int W>
class LaneBedClearance {
 public:
  using L = Lane<W>;
  LaneBedClearance() = default;
  explicit LaneBedClearance(const BedGeometry& bed)
      : top_(bed_contact_top(bed)), jitter_(bed.spacing_jitter), periodic_(bed.periodic()) {}

  // Lane j starts a hop over the bed row of `phase`: its row of tops is drawn at its first low step.
  void start(int j, double phase) {
    phase_[j] = phase;
    first_[j] = std::numeric_limits<double>::quiet_NaN();
  }
  // Of `lanes`, those whose step from a to e (the states at its ends) stays above the bed. top_of(j, k): the
  // circle top of sphere k under lane j (BedContactEvent::circle_top).
  template <class State, class TopOf>
  LaneMask<W> clear(const State& a, const State& e, const LaneMask<W>& lanes, const TopOf& top_of) {
    const LaneMask<W> no_lowest = !(a[3] < 0.0 && e[3] > 0.0), high = a[1] > top_ && e[1] > top_;
    if (periodic_) return lanes && no_lowest && high;
    const LaneMask<W> ua = a[2] > 0.0, ue = e[2] > 0.0, one_way = (ua && ue) || (!ua && !ue);
    const L k0 = lane_floor(lane_min(a[0], e[0]) - 1.0 - phase_ - jitter_);
    const L k1 = lane_floor(lane_max(a[0], e[0]) + 1.0 - phase_ + jitter_) + 1.0;
    const L m0 = k0 - first_, m1 = k1 - first_;
    const LaneMask<W> narrow = one_way && k1 - k0 <= static_cast<double>(BedContactEvent::kWindow);
    const LaneMask<W> inside = m0 >= 0.0 && m1 < static_cast<double>(kSpan);
    L local = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < kSpan; ++i) {
      const L at = static_cast<double>(i);
      local = select(at >= m0 && at <= m1, lane_max(local, tops_[i]), local);
    }
    const LaneMask<W> low = narrow && inside && a[1] > local && e[1] > local;
    const LaneMask<W> redraw = lanes && no_lowest && !high && narrow && !inside;
    for (int j = 0; j < W; ++j)
      if (redraw[j]) fill(j, static_cast<std::int64_t>(k0[j]), top_of);
    return lanes && no_lowest && (high || low);
  }

 private:
  static constexpr int kSpan = 16;
  template <class TopOf>
  void fill(int j, std::int64_t k0, const TopOf& top_of) {
    first_[j] = static_cast<double>(k0 - 1);
    for (int i = 0; i < kSpan; ++i) tops_[i][j] = top_of(j, k0 - 1 + i);
  }
  double top_ = 0.5, jitter_ = 0.0;
  bool periodic_ = true;
  L phase_ = 0.0, first_ = std::numeric_limits<double>::quiet_NaN();  // first_: the row's first sphere index
  std::array<L, kSpan> tops_{};
};

// Event: the stochastic grain-collision clock, Poisson arrivals of rate 1 / t_mft (never when off).
class CollisionClock {
 public:
  CollisionClock() = default;
  CollisionClock(const FlightSetup& m, Engine& engine)
      : mean_(m.mean_free_time), next_(m.stochastic ? exponential_draw(mean_, engine) : kNever) {}
  double next() const { return next_; }
  void advance(Engine& engine) { next_ += exponential_draw(mean_, engine); }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  double mean_ = 1.0;
  double next_ = kNever;
};

// Observer: the highest centre position, from the root of v_y where it changes sign from + to -.
struct ApexObserver {
  // The height is stationary there: a root kRootTol of the step off moves it by about 4 kRootTol^2 = 4e-14 of
  // the step's rise (y'' (h kRootTol)^2 / 2), far below the dense output's own error; the root then mostly takes
  // 1 evaluation, not 2 (test_events bounds the apex against the closed form).
  static constexpr double kRootTol = 1e-7;
  double y_max = 0.5;
  template <class Stepper>
  [[gnu::always_inline]] void observe(const Stepper& st, double t0, double t_end) {
    const double v_end = value_at(st, t_end, 3);
    if (v_end <= 0.0 && t_end > t0) {
      const double v_start = value_at(st, t0, 3);
      if (v_start > 0.0) {
        const DenseRoots<Stepper> d{st};
        y_max = std::max(y_max, d.value(1, d.root(3, 0.0, d.at(t0), d.at(t_end), v_start, v_end, kRootTol)));
      }
    }
    y_max = std::max(y_max, value_at(st, t_end, 1));
  }
};

// Observer: the takeoff, every accepted step's end and `dense_samples` dense samples per step, in SI (nothing
// without an observer).
class TrajectoryRecorder {
 public:
  TrajectoryRecorder() = default;
  TrajectoryRecorder(const FlightSetup& m, const TrajectoryObserver* observer, int dense_samples)
      : m_(&m), observer_(observer && *observer ? observer : nullptr), dense_samples_(dense_samples) {}
  template <class State>
  void start(const State& x) const {
    if (observer_) emit(0.0, x[0], x[1], x[2], x[3], true);
  }
  template <class Stepper>
  [[gnu::always_inline]] void observe(const Stepper& st, double t0, double t1, double t_end) const {
    if (!observer_) return;
    for (int i = 1; i <= dense_samples_; ++i) {
      const double t = t0 + (t1 - t0) * i / (dense_samples_ + 1.0);
      if (t >= t_end) break;
      emit(t, st.dense(t, 0), st.dense(t, 1), st.dense(t, 2), st.dense(t, 3), false);
    }
    emit(t_end, st.dense(t_end, 0), st.dense(t_end, 1), st.dense(t_end, 2), st.dense(t_end, 3), true);
  }

 private:
  void emit(double t, double px, double py, double pu, double pv, bool end) const {
    (*observer_)(TrajectorySample{t * m_->T, Vec2(px * m_->D, py * m_->D), Vec2(pu * m_->U, pv * m_->U), end});
  }
  const FlightSetup* m_ = nullptr;
  const TrajectoryObserver* observer_ = nullptr;
  int dense_samples_ = 0;
};

// (The per-step pieces above are forced inline: inside the loop the compiler shares their dense-output
// evaluations.)

// A hop's first step: a fraction of the takeoff's time scale |v0| / g'
// (g' the submerged weight per unit inertia), scaled with the tolerance as a 5(4) pair's step (rtol^(1/5)).
// A fixed 0.05 D/U for the Basset history (its sqrt(t) onset sets the first step) and Verner's pair (another
// order).
inline double takeoff_step(const FlightSetup& m, double vx, double vy) {
  if (m.selection.basset || m.scene.integrator.stepper == StepperKind::Verner) return 0.05;
  const double g = m.params.weight * m.params.inv_mass;
  // |v| without hypot's care: a speed whose square overflows or underflows fails the check below all the same.
  const double h = 0.08 * std::sqrt(vx * vx + vy * vy) / g * m.takeoff_rtol_scale;
  return h > 1e-6 && h < 1e6 ? h : 0.05;  // a weightless grain or no speed: the fixed start
}

// The hop's results at t_end, in SI.
template <class Stepper>
void finish(const FlightSetup& m, const Stepper& st, double t_end, double y_max, Flight& f) {
  f.rhs_evaluations += st.evaluations();
  f.length = st.dense(t_end, 0) * m.D;
  f.height = (y_max - 0.5) * m.D;
  f.duration = t_end * m.T;
  f.impact_velocity = Vec2(st.dense(t_end, 2), st.dense(t_end, 3)) * m.U;
  f.mean_velocity = f.duration > 0.0 ? f.length / f.duration : 0.0;
}

SALTATION_ISA_END
}  // namespace saltation::flight
