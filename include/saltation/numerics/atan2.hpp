#pragma once
// atan2 without glibc's call: the Cephes rational for atan on |t| <= tan(pi/8) after the octant reduction
// (t = y/x, (y - x)/(y + x) or -x/y), within 2 ulp of std::atan2 (tests/numerics/test_atan2.cpp). The hop's
// two angles (physics/bed.hpp: incidence_angle, takeoff_angle) use it: glibc's atan2 was 5.5 % of a mean-flow run.
#include <cmath>
#include <limits>

namespace saltation {

// atan2(y, x) in radians, (-pi, pi]; zeros, infinities and NaN go to std::atan2.
inline double fast_atan2(double y, double x) {
  constexpr double kPi = 3.14159265358979311600, kPiLo = 1.22464679914735317723e-16;  // pi = kPi + kPiLo
  constexpr double kPio2 = 1.57079632679489655800, kPio4 = 0.78539816339744827900;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - kPio2
  const double ax = std::abs(x), ay = std::abs(y);
  double n = ay, d = ax, base = 0.0, lo = 0.0;  // atan(ay / ax) = base + lo + atan(n / d)
  if (ay > 2.41421356237309504880 * ax) {       // above 3 pi / 8
    n = -ax;
    d = ay;
    base = kPio2;
    lo = kMoreBits;
  } else if (ay > 0.41421356237309504880 * ax) {  // above pi / 8
    n = ay - ax;
    d = ay + ax;
    base = kPio4;
    lo = 0.5 * kMoreBits;
  }
  if (!(d > 0.0 && d < std::numeric_limits<double>::infinity())) return std::atan2(y, x);
  const double t = n / d, z = t * t, z2 = z * z, z4 = z2 * z2;
  const double p = (-6.485021904942025371773e1 + -1.228866684490136173410e2 * z) +
                   z2 * (-7.500855792314704667340e1 + -1.615753718733365076637e1 * z) +
                   z4 * -8.750608600031904122785e-1;
  const double q = (1.945506571482613964425e2 + 4.853903996359136964868e2 * z) +
                   z2 * (4.328810604912902668951e2 + 1.650270098316988542046e2 * z) +
                   z4 * (2.485846490142306297962e1 + z);
  double r = base + (lo + (t + t * z * (p / q)));
  if (x < 0.0) r = (kPi - r) + kPiLo;
  return y < 0.0 || (y == 0.0 && std::signbit(y)) ? -r : r;
}

}  // namespace saltation
