#pragma once
// Fixed-bin histograms with integer counts and streaming moments for the ensemble's hop statistics.
// Both merge exactly: counts are integers, and moments are combined in an order the caller fixes,
// so results do not depend on how work was split between threads.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>


namespace saltation {

// Equal bins on [min, max).
struct HistogramSpec {
  double min = 0.0;
  double max = 1.0;
  std::uint32_t bins = 100;
};

// Equal-width bins on [lo, hi); values below lo go to underflow, values >= hi (and NaN) to overflow.
class Histogram {
 public:
  Histogram(double lo, double hi, std::uint32_t bins);
  explicit Histogram(const HistogramSpec& spec) : Histogram(spec.min, spec.max, spec.bins) {}

  void fill(double x);
  void merge(const Histogram& other);  // other must have the same binning
  // Adds counts tallied elsewhere (another process) with this binning: counts() has bins values.
  void add_counts(const std::vector<std::uint64_t>& counts, std::uint64_t underflow, std::uint64_t overflow);

  std::vector<double> edges() const;  // bins + 1 values
  const std::vector<std::uint64_t>& counts() const { return counts_; }
  std::uint64_t underflow() const { return underflow_; }
  std::uint64_t overflow() const { return overflow_; }
  std::uint64_t total() const;  // in-range + underflow + overflow

 private:
  double lo_, hi_, scale_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t underflow_ = 0, overflow_ = 0;
};

// Count, mean and sum of squared deviations (Welford); merge() is Chan's pairwise update.
struct Moments {
  std::uint64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;

  void add(double x);
  void add(double x, double r);  // r = 1 / (n + 1): moments that count alike share one division
  void merge(const Moments& other);
  double mean_or_nan() const;
  double variance() const;  // sample variance (n - 1), NaN for n < 2
  double std() const;
};

// fill and add run for every recorded value of every hop: inline.
inline void Histogram::fill(double x) {
  if (x < lo_) {
    ++underflow_;
  } else if (x < hi_) {
    // Rounding can put x just below hi into bin `bins`; clamp it back.
    const auto bin = static_cast<std::size_t>((x - lo_) * scale_);
    ++counts_[bin < counts_.size() ? bin : counts_.size() - 1];
  } else {
    ++overflow_;  // also NaN
  }
}

inline void Moments::add(double x) { add(x, 1.0 / static_cast<double>(n + 1)); }

inline void Moments::add(double x, double r) {
  ++n;
  const double d = x - mean;
  mean += d * r;
  m2 += d * (x - mean);
}

// Standard error of the pooled mean from batch moments (the batches must be independent):
// the ratio estimator sqrt(B/(B-1) * sum_b n_b^2 (m_b - m)^2) / N over the B batches with n_b > 0,
// which is s/sqrt(B) for equal batch sizes. NaN when fewer than 2 batches hold data.
double batch_means_stderr(const std::vector<Moments>& batches);

}  // namespace saltation
