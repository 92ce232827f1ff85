// The motion-capture suit the virtual human wears: what it reports is not the body's
// joint angles but a reading of them, as a real suit's sensors would give, so the mapping
// to the robot must really be learned. Each channel has its own offset, gain and a
// non-linear (quadratic) bend, drawn once from the suit's seed (the suit's character, the
// same in every run), cross-talk from a neighbouring channel (a suit that slipped: each
// rotation channel also picks up a share of the next rotation of the same joint), and
// seeded Gaussian noise on every reading (the run's seed).
//   reading = offset + gain * angle + bend * angle * |angle| / 90
//             + cross_talk * neighbour's angle                         (degrees)
//   reading = offset + gain * position                                 (metres)
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace selfsim::virtual_human {

struct SuitOptions {
  double offset_deg = 12.0;   // offsets drawn uniformly in [-offset_deg, offset_deg]
  double gain_spread = 0.15;  // gains in [1 - spread, 1 + spread]
  double bend = 0.12;         // bends in [-bend, bend]
  double offset_m = 0.03;     // position offsets in [-offset_m, offset_m]
  double noise_deg = 0.3;     // standard deviation of the reading noise
  double noise_m = 0.001;
  double cross_talk = 0.08;     // cross-talk shares in [-cross_talk, cross_talk]
  std::uint64_t suit_seed = 1;  // the suit's character
};

struct SuitChannel {
  std::string name;
  bool rotation = true;
  double offset = 0.0, gain = 1.0, bend = 0.0;
  std::size_t neighbour = 0;  // the channel it picks up cross-talk from (itself: none)
  double cross_talk = 0.0;    // the share of the neighbour's angle it reads
};

class Suit {
 public:
  // `channels`: the body's channel names ("JOINT.Xrotation", "hips.Xposition"...).
  Suit(const std::vector<std::string>& channels, SuitOptions options, std::uint64_t noise_seed);

  [[nodiscard]] const std::vector<SuitChannel>& channels() const { return channels_; }
  // One channel's own distortion of its true value (offset, gain, bend; no cross-talk).
  [[nodiscard]] double distort(std::size_t channel, double truth) const;
  // The whole reading of the body's values without noise (for tests), and with it.
  void distort(const std::vector<double>& truth, std::vector<double>& reading) const;
  void read(const std::vector<double>& truth, std::vector<double>& reading);

 private:
  std::vector<SuitChannel> channels_;
  SuitOptions options_;
  std::mt19937_64 noise_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace selfsim::virtual_human
