// Timing of something that runs once per tick: count, mean, max and a percentile
// estimate from a fixed-size histogram (no allocation per tick).
#pragma once

#include <array>
#include <cstdint>

namespace selfsim {

class TickStats {
 public:
  void add(double seconds);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] double mean_s() const { return count_ ? total_ / static_cast<double>(count_) : 0.0; }
  [[nodiscard]] double max_s() const { return max_; }
  [[nodiscard]] double total_s() const { return total_; }
  // Upper edge of the histogram bin holding quantile q (0..1); bins are 5% wide in log scale.
  [[nodiscard]] double quantile_s(double q) const;

 private:
  static constexpr int kBins = 400;  // 100 ns .. ~30 s
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double total_ = 0.0;
  double max_ = 0.0;
};

}  // namespace selfsim
