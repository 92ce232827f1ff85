#include "suit.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::virtual_human {

Suit::Suit(const std::vector<std::string>& channels, SuitOptions options, std::uint64_t noise_seed)
    : options_(options), noise_(noise_seed) {
  if (!(options.offset_deg >= 0 && options.gain_spread >= 0 && options.gain_spread < 1 && options.bend >= 0 &&
        options.offset_m >= 0 && options.noise_deg >= 0 && options.noise_m >= 0 && options.cross_talk >= 0 &&
        options.cross_talk < 0.5)) {
    throw Error(
        "the virtual human's suit: offsets, bends and noise must be at least 0, gain_spread in [0, 1) and cross_talk "
        "in [0, 0.5)");
  }
  std::mt19937_64 character(options.suit_seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const auto& name : channels) {
    SuitChannel c;
    c.name = name;
    c.rotation = name.find("rotation") != std::string::npos;
    const double o = unit(character), g = unit(character), b = unit(character);
    c.offset = c.rotation ? o * options.offset_deg : o * options.offset_m;
    c.gain = 1.0 + g * options.gain_spread;
    c.bend = c.rotation ? b * options.bend : 0.0;
    c.neighbour = channels_.size();
    channels_.push_back(c);
  }
  // Cross-talk from its own generator, so that a suit's offsets, gains and bends do not
  // depend on it: each rotation channel reads a share of the next rotation channel of
  // its joint (the first, after the last).
  std::mt19937_64 slip(options.suit_seed ^ 0x5eedc0ffeeULL);
  const auto joint_of = [](const std::string& name) { return name.substr(0, name.find('.')); };
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    SuitChannel& c = channels_[i];
    const double share = unit(slip);
    if (!c.rotation) continue;
    std::vector<std::size_t> joint;
    for (std::size_t k = 0; k < channels_.size(); ++k) {
      if (channels_[k].rotation && joint_of(channels_[k].name) == joint_of(c.name)) joint.push_back(k);
    }
    if (joint.size() < 2) continue;
    const auto at = static_cast<std::size_t>(std::find(joint.begin(), joint.end(), i) - joint.begin());
    c.neighbour = joint[(at + 1) % joint.size()];
    c.cross_talk = share * options.cross_talk;
  }
}

double Suit::distort(std::size_t channel, double truth) const {
  const SuitChannel& c = channels_[channel];
  return c.offset + c.gain * truth + c.bend * truth * std::abs(truth) / 90.0;
}

void Suit::distort(const std::vector<double>& truth, std::vector<double>& reading) const {
  reading.resize(channels_.size());
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const SuitChannel& c = channels_[i];
    reading[i] = distort(i, truth[i]) + c.cross_talk * truth[c.neighbour];
  }
}

void Suit::read(const std::vector<double>& truth, std::vector<double>& reading) {
  distort(truth, reading);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const double sigma = channels_[i].rotation ? options_.noise_deg : options_.noise_m;
    reading[i] += sigma * unit_(noise_);
  }
}

}  // namespace selfsim::virtual_human
