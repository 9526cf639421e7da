#include "saltation/physics/landing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <boost/random/uniform_real_distribution.hpp>

#include "saltation/core/constants.hpp"

namespace saltation {

double ray_cast_alpha(double incidence, double offset) {
  const Vec2 u(std::cos(incidence), -std::sin(incidence));
  const Vec2 p(offset, 1.0);  // above every sphere's contact circle (top at y = 1)
  double first = std::numeric_limits<double>::infinity();
  double alpha = std::numeric_limits<double>::quiet_NaN();
  // The path crosses y = 0 at x = offset + cot(Theta_in); contacts lie within 2 D of that line's
  // passage through the band 0 <= y <= 1, so a window of sphere indices around it suffices.
  const double x_end = offset + std::cos(incidence) / std::sin(incidence);
  const int k_lo = static_cast<int>(std::floor(std::min(offset, x_end))) - 2;
  const int k_hi = static_cast<int>(std::ceil(std::max(offset, x_end))) + 2;
  for (int k = k_lo; k <= k_hi; ++k) {
    const Vec2 d = p - Vec2(static_cast<double>(k), 0.0);
    const double b = d.dot(u), disc = b * b - (d.squaredNorm() - 1.0);
    if (disc < 0.0) continue;
    const double s = -b - std::sqrt(disc);  // entry into the contact circle
    if (s >= -1e-12 && s < first) {
      first = s;
      const Vec2 n = d + s * u;
      alpha = std::atan2(n.y(), n.x());
    }
  }
  return alpha;
}

std::vector<double> ray_cast_alphas(double incidence, std::uint64_t samples, std::uint64_t seed) {
  Engine engine = make_stream(seed, 0);
  boost::random::uniform_real_distribution<double> offset(0.0, 1.0);
  std::vector<double> out(samples);
  for (double& a : out) a = ray_cast_alpha(incidence, offset(engine));
  return out;
}

std::vector<Rebound> sample_splashes(double incidence, const BedLaw& bed, std::uint64_t samples, std::uint64_t seed) {
  std::vector<Rebound> out;
  out.reserve(samples);
  for_each_splash(incidence, bed, samples, seed, [&](const Rebound& r) { out.push_back(r); });
  return out;
}

void for_each_splash(double incidence, const BedLaw& bed, std::uint64_t samples, std::uint64_t seed,
                     const std::function<void(const Rebound&)>& visit) {
  Engine engine = make_stream(seed, 0);
  const Vec2 impact(std::cos(incidence), -std::sin(incidence));
  for (std::uint64_t i = 0; i < samples; ++i) visit(splash(impact, bed, engine));
}

BedPlace random_bed_place(Engine& engine) {
  return {0.5, boost::random::uniform_real_distribution<double>(0.0, 1.0)(engine)};
}

BedPlace place_at(const BedPlace& start, double x, double y, bool periodic) {
  const double phase = start.phase - x;
  return {y, periodic ? phase - std::floor(phase) : phase, start.key};
}

double bed_contact_alpha(double x, double y, double phase) {
  return std::atan2(y + 0.5, x - nearest_bed_centre(x, phase));
}

double ks_statistic(std::vector<double> a, std::vector<double> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::size_t i = 0, j = 0;
  double d = 0.0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;
    while (j < b.size() && b[j] <= x) ++j;
    d = std::max(d, std::abs(static_cast<double>(i) / a.size() - static_cast<double>(j) / b.size()));
  }
  return d;
}

double ks_p_value(double d, std::size_t n, std::size_t m) {
  const double ne = static_cast<double>(n) * m / (n + m);
  const double lambda = (std::sqrt(ne) + 0.12 + 0.11 / std::sqrt(ne)) * d;  // Stephens' correction
  if (lambda < 0.2) return 1.0;  // the series converges slowly there; Q(0.2) = 1 - 1e-12
  double sum = 0.0;
  for (int k = 1; k <= 100; ++k) sum += 2.0 * (k % 2 ? 1.0 : -1.0) * std::exp(-2.0 * k * k * lambda * lambda);
  return std::clamp(sum, 0.0, 1.0);
}

}  // namespace saltation
