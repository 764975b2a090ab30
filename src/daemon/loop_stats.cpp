#include "p3dx/daemon/loop_stats.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::daemon {

void DurationHistogram::add(double seconds) {
  const double s = std::max(0.0, seconds);
  std::size_t bin = 0;
  if (s < kFineBins * 1e-6) {
    bin = static_cast<std::size_t>(s * 1e6);
  } else {
    const double ms = (s - kFineBins * 1e-6) * 1e3;
    bin = kFineBins + std::min<std::size_t>(static_cast<std::size_t>(ms), kCoarseBins - 1);
  }
  ++bins_[std::min(bin, bins_.size() - 1)];
  ++count_;
  max_ = std::max(max_, s);
}

double DurationHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank =
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      // Upper edge of the bin, never above the exact maximum.
      const double edge =
          i < static_cast<std::size_t>(kFineBins)
              ? (static_cast<double>(i) + 1.0) * 1e-6
              : kFineBins * 1e-6 + (static_cast<double>(i - kFineBins) + 1.0) * 1e-3;
      return std::min(edge, max_);
    }
  }
  return max_;
}

void LoopStats::record(double wake_s, double deadline_s, double compute_s) {
  if (cycles_ == 0) first_wake_s_ = wake_s;
  last_wake_s_ = wake_s;
  ++cycles_;
  lateness_.add(wake_s - deadline_s);
  compute_.add(compute_s);
}

double LoopStats::nextDeadline(double deadline_s, double now_s) {
  double next = deadline_s + period_s_;
  if (now_s > next) {
    addOverrun();
    next += std::ceil((now_s - next) / period_s_) * period_s_;
  }
  return next;
}

LoopFigures LoopStats::figures() const {
  LoopFigures f;
  f.period_s = period_s_;
  f.period_mean_s =
      cycles_ > 1 ? (last_wake_s_ - first_wake_s_) / static_cast<double>(cycles_ - 1) : period_s_;
  f.lateness_p50_s = lateness_.quantile(0.5);
  f.lateness_p99_s = lateness_.quantile(0.99);
  f.lateness_max_s = lateness_.max();
  f.compute_p50_s = compute_.quantile(0.5);
  f.compute_p99_s = compute_.quantile(0.99);
  f.compute_max_s = compute_.max();
  f.overruns = overruns_;
  f.cycles = cycles_;
  return f;
}

}  // namespace p3dx::daemon
