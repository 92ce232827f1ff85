#include "selfsim/scheduler/tick_stats.hpp"

#include <algorithm>
#include <cmath>

namespace selfsim {

namespace {
constexpr double kFirstEdge = 1e-7;
constexpr double kGrowth = 1.05;
const double kLogGrowth = std::log(kGrowth);
}  // namespace

void TickStats::add(double seconds) {
  ++count_;
  total_ += seconds;
  max_ = std::max(max_, seconds);
  int bin = seconds <= kFirstEdge ? 0 : static_cast<int>(std::log(seconds / kFirstEdge) / kLogGrowth) + 1;
  bins_[std::clamp(bin, 0, kBins - 1)]++;
}

double TickStats::quantile_s(double q) const {
  if (count_ == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= target && seen > 0) return std::min(max_, kFirstEdge * std::pow(kGrowth, i));
  }
  return max_;
}

}  // namespace selfsim
