#include "recording.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "saltation/core/errors.hpp"

namespace saltation {

namespace detail {
std::vector<JointHistogram> joint_histograms(const Scene& scene) {
  std::vector<JointHistogram> joint;
  for (const auto& [x, y] : kJointAxes) joint.emplace_back(x, y, scene);
  return joint;
}


constexpr double kMaxHistogramBytes = 1024.0 * 1024.0 * 1024.0;

// uint64 bins: each quantity's histogram twice, all and rebound, and the joint ones, x bins times y bins.
std::vector<Tally> thread_tallies(const Scene& scene, int threads) {
  std::array<double, kQuantityCount> bins{};
  for (int q = 0; q < kQuantityCount; ++q) bins[q] = histogram_spec(scene, static_cast<Quantity>(q)).bins;
  double total = 0.0;
  for (double b : bins) total += 2.0 * b;
  for (const auto& [x, y] : kJointAxes) total += bins[static_cast<int>(x)] * bins[static_cast<int>(y)];
  const double bytes = 8.0 * total * (threads + 1);
  if (bytes > kMaxHistogramBytes) {
    const auto widest = std::max_element(bins.begin(), bins.end()) - bins.begin();
    throw InputError(fmt::format("histograms.{}.bins = {}: the histograms of {} thread(s) would take {:.3g} GiB "
                                 "(the joint ones have x bins times y bins), above the limit of 1 GiB; use fewer "
                                 "bins or fewer threads", to_string(static_cast<Quantity>(widest)), bins[widest],
                                 threads, bytes / kMaxHistogramBytes));
  }
  return std::vector<Tally>(static_cast<std::size_t>(threads), Tally(scene));
}

}  // namespace detail

namespace {
// Bins per unit of x on `spec`.
double bin_scale(const HistogramSpec& spec) { return spec.bins / (spec.max - spec.min); }

// The bin of x on `spec` (scale = bin_scale(spec)) as Histogram::fill finds it, or -1 outside [min, max).
std::ptrdiff_t bin_of(const HistogramSpec& spec, double scale, double x) {
  if (!(x >= spec.min && x < spec.max)) return -1;
  const auto bin = static_cast<std::ptrdiff_t>((x - spec.min) * scale);
  return std::min<std::ptrdiff_t>(bin, spec.bins - 1);
}

}  // namespace

void record_value(double x, Histogram& histogram, Moments& moments, std::uint64_t& nonfinite) {
  record_value(x, histogram, moments, nonfinite, 1.0 / static_cast<double>(moments.n + 1));
}

void CoMoments::add(double x, double y) {
  ++n;
  const double dx = x - mean_x, dy = y - mean_y, r = 1.0 / static_cast<double>(n);
  mean_x += dx * r;
  mean_y += dy * r;
  m2x += dx * (x - mean_x);
  m2y += dy * (y - mean_y);
  cxy += dx * (y - mean_y);
}

void CoMoments::merge(const CoMoments& o) {
  if (o.n == 0) return;
  if (n == 0) {
    *this = o;
    return;
  }
  const double na = static_cast<double>(n), nb = static_cast<double>(o.n), total = na + nb;
  const double dx = o.mean_x - mean_x, dy = o.mean_y - mean_y, f = na * nb / total;
  m2x += o.m2x + dx * dx * f;
  m2y += o.m2y + dy * dy * f;
  cxy += o.cxy + dx * dy * f;
  mean_x += dx * nb / total;
  mean_y += dy * nb / total;
  n += o.n;
}

double CoMoments::correlation() const {
  if (n < 2 || !(m2x > 0.0) || !(m2y > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return cxy / std::sqrt(m2x * m2y);
}

JointHistogram::JointHistogram(Quantity qx, Quantity qy, const Scene& scene)
    : x(qx), y(qy), x_spec(histogram_spec(scene, qx)), y_spec(histogram_spec(scene, qy)),
      counts(static_cast<std::size_t>(x_spec.bins) * y_spec.bins, 0), x_scale(bin_scale(x_spec)),
      y_scale(bin_scale(y_spec)) {}

void JointHistogram::fill(double vx, double vy) {
  if (!std::isfinite(vx) || !std::isfinite(vy)) {
    ++nonfinite;
    return;
  }
  const std::ptrdiff_t i = bin_of(x_spec, x_scale, vx), j = bin_of(y_spec, y_scale, vy);
  if (i < 0 || j < 0) {
    ++outside;
    return;
  }
  ++counts[static_cast<std::size_t>(i) * y_spec.bins + static_cast<std::size_t>(j)];
}

void JointHistogram::merge(const JointHistogram& o) {
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] += o.counts[k];
  outside += o.outside;
  nonfinite += o.nonfinite;
}

const char* joint_name(int j) { return j == detail::kIncidenceTakeoff ? "incidence_takeoff" : "length_height"; }

}  // namespace saltation
