#pragma once
/// \file interval_histogram.hpp
/// IntervalHistogram: times between events (a control loop's wake-ups) counted in 1 us bins up
/// to 100 ms, longer ones in the last bin; sized once, so add() is allocation-free on a real-time
/// thread, and quantile() gives the 99.9th percentile a loop's statistics report. One definition
/// for ControlLoop and the benchmarks that measure the platform beside it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace taskmatrix::detail {

/// Times between events in 1 us bins (see the file's comment).
class IntervalHistogram {
public:
  /// Bins, 1 us each: up to 100 ms.
  static constexpr std::size_t bins = 100000;

  IntervalHistogram() : counts_(bins, 0) {}

  /// Counts an interval of `ns` nanoseconds. Allocation-free.
  void add(long long ns) noexcept {
    const long long bin = std::clamp<long long>(ns / 1000, 0, static_cast<long long>(bins) - 1);
    ++counts_[static_cast<std::size_t>(bin)];
    ++count_;
    const double seconds = static_cast<double>(ns) * 1e-9;
    sum_ += seconds;
    worst_ = std::max(worst_, seconds);
  }
  /// Intervals counted.
  long count() const noexcept { return count_; }
  /// Their mean, s (0 when none).
  double mean() const noexcept { return count_ > 0 ? sum_ / static_cast<double>(count_) : 0.0; }
  /// The longest, s.
  double worst() const noexcept { return worst_; }
  /// The time that `fraction` of the intervals took at most, s: the top of the bin where that
  /// share is reached, never above the longest (0 when none).
  double quantile(double fraction) const noexcept {
    if (count_ == 0) return 0.0;
    const long wanted = static_cast<long>(std::ceil(fraction * static_cast<double>(count_)));
    long seen = 0;
    for (std::size_t bin = 0; bin < counts_.size(); ++bin)
      if ((seen += counts_[bin]) >= wanted) return std::min((static_cast<double>(bin) + 1) * 1e-6, worst_);
    return worst_;
  }

private:
  std::vector<long> counts_;
  long count_ = 0;
  double sum_ = 0, worst_ = 0;
};

}  // namespace taskmatrix::detail
