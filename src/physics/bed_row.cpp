#include "saltation/physics/bed_row.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <boost/random/uniform_real_distribution.hpp>

#include "saltation/core/constants.hpp"
#include "saltation/core/vec.hpp"

namespace saltation {

namespace {
// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective mix of 64 bits.
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
// A uniform deviate in (0, 1) from 53 bits of h.
double open_unit(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53; }
// The normal's probability within kElevationTruncation deviations of its mean.
const double kTruncatedMass = std::erf(kElevationTruncation / std::sqrt(2.0));
}  // namespace

BedSphere random_bed_sphere(const BedGeometry& g, std::uint64_t key, std::int64_t k) {
  const std::uint64_t h = mix(key ^ mix(static_cast<std::uint64_t>(k) * 0x9e3779b97f4a7c15ULL));
  const double xi = g.spacing_jitter * (2.0 * open_unit(h) - 1.0);
  // The truncated normal by inversion: the quantile of a uniform deviate over the mass within the truncation.
  const double q = (open_unit(mix(h + 0x9e3779b97f4a7c15ULL)) - 0.5) * kTruncatedMass;
  return {static_cast<double>(k) + xi, -0.5 + g.elevation_sd * centred_normal_quantile(q)};
}

double bed_contact_top(const BedGeometry& g) {
  return g.periodic() ? 0.5 : 0.5 + kElevationTruncation * g.elevation_sd;
}

namespace {
// The bed surface at x over spheres a and b (a left of b): the upper envelope of the two spheres (radius 1/2);
// a gap between them is bridged at the lower centre's height (the bottom of a gap is the layer below, which the
// row does not model).
double surface(const BedSphere& a, const BedSphere& b, double x) {
  double h = -std::numeric_limits<double>::infinity();
  for (const BedSphere& s : {a, b}) {
    const double dx = x - s.x;
    if (std::abs(dx) < 0.5) h = std::max(h, s.y + std::sqrt(0.25 - dx * dx));
  }
  return std::isfinite(h) ? h : std::min(a.y, b.y);
}
}  // namespace

double mean_bed_level(const BedGeometry& g) {
  if (g.periodic()) return pi / 8.0 - 0.5;  // the mean of sqrt(1/4 - x^2) over a period, below the crest
  constexpr std::int64_t kSpheres = 1 << 11;
  constexpr int kPoints = 512;  // midpoint rule per pair: the envelope's square-root edges limit its order
  constexpr std::uint64_t kKey = 0x5a17a710bedULL;
  double sum = 0.0;
  BedSphere a = random_bed_sphere(g, kKey, 0);
  for (std::int64_t k = 1; k <= kSpheres; ++k) {
    const BedSphere b = random_bed_sphere(g, kKey, k);
    for (int i = 0; i < kPoints; ++i) sum += surface(a, b, a.x + (b.x - a.x) * (i + 0.5) / kPoints) * (b.x - a.x);
    a = b;
  }
  return sum / kPoints / (a.x - random_bed_sphere(g, kKey, 0).x);
}

BedSphere pocket_centre(const BedSphere& a, const BedSphere& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, d2 = dx * dx + dy * dy;
  if (!(d2 < 4.0)) return a.y > b.y ? BedSphere{a.x, a.y + 1.0} : BedSphere{b.x, b.y + 1.0};
  const double h = std::sqrt(1.0 / d2 - 0.25);  // half the chord over |d|
  // The crossing on the upper side of the line a -> b: the normal (-dy, dx) points up for dx > 0.
  const double sign = dx >= 0.0 ? 1.0 : -1.0;
  return {0.5 * (a.x + b.x) - sign * h * dy, 0.5 * (a.y + b.y) + sign * h * dx};
}

std::uint64_t draw_bed_key(const BedGeometry& g, Engine& engine) { return g.periodic() ? 0 : engine(); }

namespace {
struct Approach {
  Vec2 u, w;  // the direction of travel and its normal (u turned by +90 degrees)
};

// Whether the path at offset delta from the struck centre (along w) meets `struck` before every sphere of others.
bool first_hit(double delta, const Approach& a, const BedSphere& struck, const BedSphere* others, int n) {
  const double entry = -std::sqrt(std::max(0.0, 1.0 - delta * delta));
  for (int j = 0; j < n; ++j) {
    const Vec2 d(others[j].x - struck.x, others[j].y - struck.y);
    const double dj = delta - d.dot(a.w);
    if (std::abs(dj) < 1.0 && d.dot(a.u) - std::sqrt(1.0 - dj * dj) < entry) return false;
  }
  return true;
}

// The offsets where the winner can change: the edges of each shadow, and the crossings of the contact circles.
int breakpoints(const Approach& a, const BedSphere& struck, const BedSphere* others, int n, double* out) {
  int m = 0;
  out[m++] = -1.0;
  out[m++] = 1.0;
  for (int j = 0; j < n; ++j) {
    const Vec2 d(others[j].x - struck.x, others[j].y - struck.y);
    out[m++] = d.dot(a.w) - 1.0;
    out[m++] = d.dot(a.w) + 1.0;
    const double dist2 = d.squaredNorm();
    if (dist2 < 4.0 && dist2 > 0.0) {
      const double h = std::sqrt(1.0 - dist2 / 4.0) / std::sqrt(dist2);
      const Vec2 mid = 0.5 * d, perp(-d.y() * h, d.x() * h);
      out[m++] = (mid + perp).dot(a.w);
      out[m++] = (mid - perp).dot(a.w);
    }
  }
  std::sort(out, out + m);
  return m;
}
}  // namespace

AlphaWindow admissible_window(const BedSphere& struck, const BedSphere* others, int n_others, double incidence) {
  const Approach a{Vec2(std::cos(incidence), -std::sin(incidence)), Vec2(std::sin(incidence), std::cos(incidence))};
  std::array<double, 2 + 4 * 8> cuts{};
  const int n = std::min(n_others, 8);
  const int m = breakpoints(a, struck, others, n, cuts.data());
  AlphaWindow window;
  // alpha(delta) = (pi - T) - asin(delta): the entry point's normal turns from -u by asin(delta) towards w. The
  // last value is kept: an interval's lower cut is often the upper cut of the one before.
  double last_delta = std::numeric_limits<double>::quiet_NaN(), last_alpha = 0.0;
  const auto alpha = [&](double delta) {
    if (delta != last_delta) {
      last_delta = delta;
      last_alpha = (pi - incidence) - std::asin(std::clamp(delta, -1.0, 1.0));
    }
    return last_alpha;
  };
  for (int i = 0; i + 1 < m; ++i) {
    const double lo = std::max(cuts[i], -1.0), hi = std::min(cuts[i + 1], 1.0);
    if (!(hi > lo) || !first_hit(0.5 * (lo + hi), a, struck, others, n)) continue;
    const double alpha_lo = alpha(lo);
    AlphaWindow::Part part{alpha(hi), alpha_lo};
    if (window.count > 0 && window.parts[window.count - 1].lo == part.hi)
      window.parts[window.count - 1].lo = part.lo;  // adjacent: one part
    else if (window.count < static_cast<int>(window.parts.size()))
      window.parts[window.count++] = part;
    else
      continue;
    window.measure += part.hi - part.lo;
  }
  return window;
}

double sample_uniform_alpha(const AlphaWindow& window, Engine& engine) {
  if (window.count == 0) return std::numeric_limits<double>::quiet_NaN();
  if (!(window.measure > 0.0)) return window.parts[0].lo;
  double r = boost::random::uniform_real_distribution<double>(0.0, window.measure)(engine);
  for (int i = 0; i < window.count; ++i) {
    const double width = window.parts[i].hi - window.parts[i].lo;
    if (r <= width || i + 1 == window.count) return window.parts[i].lo + std::min(r, width);
    r -= width;
  }
  return window.parts[window.count - 1].hi;
}

}  // namespace saltation
