#include "suit.hpp"

#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::virtual_human {

Suit::Suit(const std::vector<std::string>& channels, SuitOptions options, std::uint64_t noise_seed)
    : options_(options), noise_(noise_seed) {
  if (!(options.offset_deg >= 0 && options.gain_spread >= 0 && options.gain_spread < 1 && options.bend >= 0 &&
        options.offset_m >= 0 && options.noise_deg >= 0 && options.noise_m >= 0)) {
    throw Error("the virtual human's suit: offsets, bends and noise must be at least 0 and gain_spread in [0, 1)");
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
    channels_.push_back(c);
  }
}

double Suit::distort(std::size_t channel, double truth) const {
  const SuitChannel& c = channels_[channel];
  return c.offset + c.gain * truth + c.bend * truth * std::abs(truth) / 90.0;
}

void Suit::read(const std::vector<double>& truth, std::vector<double>& reading) {
  reading.resize(channels_.size());
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const double sigma = channels_[i].rotation ? options_.noise_deg : options_.noise_m;
    reading[i] = distort(i, truth[i]) + sigma * unit_(noise_);
  }
}

}  // namespace selfsim::virtual_human
