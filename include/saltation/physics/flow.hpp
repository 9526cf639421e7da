#pragma once
// Mean flow profiles over the rough bed (docs/flight.md), in scaled units: heights y / D
// from the bed crest, velocities / U (the model's velocity scale, u* for the log law).
// Inline templates on the value type (double or Lane<W>): the flight's right-hand side evaluates them per lane.
#include <type_traits>

#include "saltation/numerics/lane_math.hpp"

namespace saltation {

// Rough-bed log law u = (u*/kappa) ln(1 + z/z0), z = y + d measured from the zero plane d below
// the crest, z0 = k_s/30; zero below the zero plane and constant, u(H), above the water depth H.
// Evaluated as (u*/kappa) (ln(z + z0) - ln z0), ln z0 precomputed: one log and no division.
struct LogLawFlow {
  double shear;       // u* / U
  double inv_kappa;   // 1 / kappa
  double z0;          // k_s / 30 / D
  double zero_plane;  // d / D
  double top;         // H / D
  double scale;       // shear * inv_kappa
  double ln_z0, ln_z0_lanes;  // rhs_log(z0) for double and for lanes: exactly the log at z = 0, so u = 0 there
  double ln_z0_shared;        // the same for velocity_gradient's lanes (fast_log_reciprocal)

  LogLawFlow(double shear_, double inv_kappa_, double z0_, double zero_plane_, double top_)
      : shear(shear_), inv_kappa(inv_kappa_), z0(z0_), zero_plane(zero_plane_), top(top_),
        scale(shear_ * inv_kappa_), ln_z0(rhs_log(z0_)), ln_z0_lanes(fast_log(z0_)),
        ln_z0_shared(shared_log(z0_)) {}

  template <class T>
  [[gnu::always_inline]] T velocity(const T& y) const {
    return scale * (rhs_log(log_argument(y)) - ln_z0_of<T>());
  }
  // velocity at ya and yb (the lift's top and bottom) with rhs_log_pair: one division for both in lanes, where u
  // at z = 0 is then zero only to round-off.
  template <class T>
  [[gnu::always_inline]] void velocity_pair(const T& ya, const T& yb, T& ua, T& ub) const {
    T la, lb;
    rhs_log_pair(log_argument(ya), log_argument(yb), la, lb);
    ua = scale * (la - ln_z0_of<T>());
    ub = scale * (lb - ln_z0_of<T>());
  }
  template <class T>
  [[gnu::always_inline]] T gradient(const T& y) const {  // du/dy
    const T z = y + zero_plane;
    return select(z > 0.0 && y < top, scale / (z + z0), T(0.0));
  }
  // velocity and gradient at once: in lanes the log and 1 / (z + z0) share one division (z + z0 is the log's
  // argument where the gradient is not zero); double keeps the two formulas above, bit for bit.
  template <class T>
  [[gnu::always_inline]] void velocity_gradient(const T& y, T& u, T& dudy) const {
    if constexpr (std::is_same_v<T, double>) {
      u = velocity(y);
      dudy = gradient(y);
    } else {
      T ln, inv;
      fast_log_reciprocal(log_argument(y), ln, inv);
      u = scale * (ln - ln_z0_shared);
      dudy = select(y + zero_plane > 0.0 && y < top, scale * inv, T(0.0));
    }
  }

 private:
  template <class T>
  [[gnu::always_inline]] T log_argument(const T& y) const {  // z + z0, z clamped to [0, H + d]
    return lane_max(lane_min(y, T(top)) + zero_plane, T(0.0)) + z0;
  }
  template <class T>
  [[gnu::always_inline]] double ln_z0_of() const { return std::is_same_v<T, double> ? ln_z0 : ln_z0_lanes; }
  static double shared_log(double x) {
    double ln, inv;
    fast_log_reciprocal(x, ln, inv);
    return ln;
  }
};

struct UniformFlow {
  double u;  // flow.velocity / U
  template <class T>
  T velocity(const T&) const { return T(u); }
  template <class T>
  T gradient(const T&) const { return T(0.0); }
  template <class T>
  void velocity_gradient(const T&, T& u_out, T& dudy) const {
    u_out = T(u);
    dudy = T(0.0);
  }
};

}  // namespace saltation
