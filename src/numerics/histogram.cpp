#include "saltation/numerics/histogram.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "saltation/core/errors.hpp"

namespace saltation {

Histogram::Histogram(double lo, double hi, std::uint32_t bins)
    : lo_(lo), hi_(hi), scale_(bins / (hi - lo)), counts_(bins, 0) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo) || bins == 0)
    throw InputError("histogram needs finite min < max and bins >= 1, got min=" + std::to_string(lo) +
                     " max=" + std::to_string(hi) + " bins=" + std::to_string(bins));
}

void Histogram::merge(const Histogram& other) {
  if (other.counts_.size() != counts_.size() || other.lo_ != lo_ || other.hi_ != hi_)
    throw std::logic_error("Histogram::merge: different binning");
  add_counts(other.counts_, other.underflow_, other.overflow_);
}

void Histogram::add_counts(const std::vector<std::uint64_t>& counts, std::uint64_t underflow, std::uint64_t overflow) {
  if (counts.size() != counts_.size()) throw std::logic_error("Histogram::add_counts: different number of bins");
  for (std::size_t k = 0; k < counts_.size(); ++k) counts_[k] += counts[k];
  underflow_ += underflow;
  overflow_ += overflow;
}

std::vector<double> Histogram::edges() const {
  const std::size_t bins = counts_.size();
  std::vector<double> e(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) e[k] = lo_ + (hi_ - lo_) * static_cast<double>(k) / bins;
  return e;
}

std::uint64_t Histogram::total() const {
  std::uint64_t t = underflow_ + overflow_;
  for (auto c : counts_) t += c;
  return t;
}

void Moments::merge(const Moments& other) {
  if (other.n == 0) return;
  if (n == 0) {
    *this = other;
    return;
  }
  const double na = static_cast<double>(n), nb = static_cast<double>(other.n), nt = na + nb;
  const double d = other.mean - mean;
  mean += d * nb / nt;
  m2 += other.m2 + d * d * na * nb / nt;
  n += other.n;
}

double Moments::mean_or_nan() const { return n > 0 ? mean : std::numeric_limits<double>::quiet_NaN(); }

double Moments::variance() const {
  return n < 2 ? std::numeric_limits<double>::quiet_NaN() : m2 / static_cast<double>(n - 1);
}

double Moments::std() const { return std::sqrt(variance()); }

double batch_means_stderr(const std::vector<Moments>& batches) {
  Moments pooled;
  std::size_t filled = 0;
  for (const auto& b : batches) {
    pooled.merge(b);
    if (b.n > 0) ++filled;
  }
  if (filled < 2) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (const auto& b : batches) {
    const double dev = static_cast<double>(b.n) * (b.mean - pooled.mean);
    s += dev * dev;
  }
  const double B = static_cast<double>(filled);
  return std::sqrt(B / (B - 1.0) * s) / static_cast<double>(pooled.n);
}

}  // namespace saltation
