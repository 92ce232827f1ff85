// The virtual human's motion-capture suit: its readings are not the body's angles (an
// offset, a gain and a non-linear bend per channel, so the mapping to the robot must be
// learned), yet stay monotone so they can be learned; the suit's character comes from its
// own seed and the noise from the run's; the noise has the standard deviation asked for;
// and bad options are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "body.hpp"
#include "selfsim/util/error.hpp"
#include "suit.hpp"

using namespace selfsim;
using namespace selfsim::virtual_human;

namespace {

std::vector<std::string> body_channels() { return Body{BodyProportions{}}.channel_names(); }

// Root-mean-square residual of the least-squares line through (x, y).
double line_fit_residual(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  const double slope = sxy / sxx;
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (my + slope * (x[i] - mx));
    sum += r * r;
  }
  return std::sqrt(sum / n);
}

std::vector<double> degrees_range() {
  std::vector<double> x;
  for (int d = -900; d <= 900; ++d) x.push_back(d * 0.1);
  return x;
}

TEST(Suit, ReadingsAreNotTheTruth) {
  const Suit suit(body_channels(), SuitOptions{}, 1);
  ASSERT_EQ(suit.channels().size(), body_channels().size());
  int rotations = 0, offset = 0, gain = 0, bent = 0;
  for (std::size_t c = 0; c < suit.channels().size(); ++c) {
    const SuitChannel& ch = suit.channels()[c];
    EXPECT_EQ(ch.name, body_channels()[c]);
    EXPECT_EQ(ch.rotation, ch.name.find("rotation") != std::string::npos) << ch.name;
    if (!ch.rotation) {
      EXPECT_EQ(ch.bend, 0.0) << ch.name << ": positions are only offset and scaled";
      EXPECT_LE(std::abs(ch.offset), SuitOptions{}.offset_m) << ch.name;
      continue;
    }
    ++rotations;
    EXPECT_LE(std::abs(ch.offset), SuitOptions{}.offset_deg) << ch.name;
    EXPECT_LE(std::abs(ch.gain - 1.0), SuitOptions{}.gain_spread) << ch.name;
    EXPECT_LE(std::abs(ch.bend), SuitOptions{}.bend) << ch.name;
    offset += std::abs(suit.distort(c, 0.0)) > 0.5;  // degrees at a zero angle
    gain += std::abs((suit.distort(c, 10.0) - suit.distort(c, -10.0)) / 20.0 - 1.0) > 0.01;
    bent += std::abs(ch.bend) > 0.01;
  }
  EXPECT_EQ(rotations, 27);  // hips, neck, head and both arms, three each
  // Drawn uniformly: nearly every channel is off in each way.
  EXPECT_GE(offset, rotations * 3 / 4);
  EXPECT_GE(gain, rotations * 3 / 4);
  EXPECT_GE(bent, rotations * 3 / 4);
}

TEST(Suit, AStraightLineLeavesTheBend) {
  const Suit suit(body_channels(), SuitOptions{}, 1);
  const std::vector<double> x = degrees_range();
  int curved = 0, rotations = 0;
  for (std::size_t c = 0; c < suit.channels().size(); ++c) {
    std::vector<double> y;
    for (double v : x) y.push_back(suit.distort(c, v));
    const double residual = line_fit_residual(x, y);
    const SuitChannel& ch = suit.channels()[c];
    if (!ch.rotation) {
      EXPECT_LT(residual, 1e-9) << ch.name << ": positions are linear";
      continue;
    }
    ++rotations;
    // For bend * x|x|/90 over [-90, 90] the best line leaves 90 * bend * sqrt(1/80) RMS.
    EXPECT_NEAR(residual, 90.0 * std::abs(ch.bend) / std::sqrt(80.0), 0.02 * 90.0 * std::abs(ch.bend) + 1e-9)
        << ch.name;
    curved += residual > 0.1;  // degrees: more than the suit's noise hides
  }
  EXPECT_GE(curved, rotations * 3 / 4) << "a linear map does not fit most channels";
}

TEST(Suit, MonotoneOverAPersonsRangeForTheDefaults) {
  const std::vector<double> x = degrees_range();
  for (std::uint64_t suit_seed = 1; suit_seed <= 20; ++suit_seed) {
    SuitOptions options;
    options.suit_seed = suit_seed;
    const Suit suit(body_channels(), options, 7);
    for (std::size_t c = 0; c < suit.channels().size(); ++c) {
      double last = suit.distort(c, x.front());
      for (std::size_t i = 1; i < x.size(); ++i) {
        const double now = suit.distort(c, x[i]);
        ASSERT_GT(now, last) << suit.channels()[c].name << " with suit seed " << suit_seed << " at " << x[i];
        last = now;
      }
    }
  }
}

TEST(Suit, TheSuitSeedIsItsCharacterTheNoiseSeedOnlyItsNoise) {
  const auto channels = body_channels();
  SuitOptions options;
  options.suit_seed = 42;
  Suit a(channels, options, 1), b(channels, options, 2);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    EXPECT_EQ(a.channels()[c].offset, b.channels()[c].offset);
    EXPECT_EQ(a.channels()[c].gain, b.channels()[c].gain);
    EXPECT_EQ(a.channels()[c].bend, b.channels()[c].bend);
    EXPECT_EQ(a.distort(c, 33.0), b.distort(c, 33.0));
  }
  const std::vector<double> truth(channels.size(), 20.0);
  std::vector<double> ra, rb, ra_again;
  a.read(truth, ra);
  b.read(truth, rb);
  EXPECT_NE(ra, rb) << "another run seed, other noise";
  Suit a_again(channels, options, 1);
  a_again.read(truth, ra_again);
  EXPECT_EQ(ra, ra_again) << "the same seeds read the same";

  SuitOptions other = options;
  other.suit_seed = 43;
  const Suit c(channels, other, 1);
  int different = 0;
  for (std::size_t k = 0; k < channels.size(); ++k) different += c.channels()[k].offset != a.channels()[k].offset;
  EXPECT_EQ(different, static_cast<int>(channels.size())) << "another suit, another character";
}

TEST(Suit, NoiseHasTheConfiguredStandardDeviation) {
  const auto channels = body_channels();
  SuitOptions options;
  options.noise_deg = 0.5;
  options.noise_m = 0.002;
  Suit suit(channels, options, 11);
  const std::size_t position = 0;  // hips.Xposition
  const std::size_t rotation = *Body{BodyProportions{}}.channel("right_elbow.Xrotation");
  ASSERT_FALSE(suit.channels()[position].rotation);
  ASSERT_TRUE(suit.channels()[rotation].rotation);
  std::vector<double> truth(channels.size(), 0.0);
  truth[position] = 0.4;
  truth[rotation] = 35.0;
  constexpr int kSamples = 10000;
  double sum_p = 0, sq_p = 0, sum_r = 0, sq_r = 0;
  std::vector<double> reading;
  for (int k = 0; k < kSamples; ++k) {
    suit.read(truth, reading);
    ASSERT_EQ(reading.size(), channels.size());
    const double p = reading[position] - suit.distort(position, truth[position]);
    const double r = reading[rotation] - suit.distort(rotation, truth[rotation]);
    sum_p += p;
    sq_p += p * p;
    sum_r += r;
    sq_r += r * r;
  }
  const double mean_p = sum_p / kSamples, mean_r = sum_r / kSamples;
  const double sd_p = std::sqrt(sq_p / kSamples - mean_p * mean_p);
  const double sd_r = std::sqrt(sq_r / kSamples - mean_r * mean_r);
  EXPECT_NEAR(sd_r, 0.5, 0.05);
  EXPECT_NEAR(sd_p, 0.002, 0.0002);
  EXPECT_NEAR(mean_r, 0.0, 4 * 0.5 / std::sqrt(kSamples)) << "the noise has no bias";
  EXPECT_NEAR(mean_p, 0.0, 4 * 0.002 / std::sqrt(kSamples));

  SuitOptions quiet;
  quiet.noise_deg = 0.0;
  quiet.noise_m = 0.0;
  Suit exact(channels, quiet, 11);
  exact.read(truth, reading);
  std::vector<double> without_noise;
  exact.distort(truth, without_noise);
  EXPECT_EQ(reading, without_noise);
}

TEST(Suit, BadOptionsAreRefused) {
  const auto channels = body_channels();
  const auto refused = [&](auto change) {
    SuitOptions o;
    change(o);
    try {
      Suit suit(channels, o, 1);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("the virtual human's suit"));
      return true;
    }
    return false;
  };
  EXPECT_TRUE(refused([](SuitOptions& o) { o.offset_deg = -1; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.gain_spread = 1.0; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.gain_spread = -0.1; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.bend = -0.1; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.offset_m = -0.01; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.noise_deg = -0.3; }));
  EXPECT_TRUE(refused([](SuitOptions& o) { o.noise_m = std::nan(""); }));
  EXPECT_FALSE(refused([](SuitOptions& o) { o.noise_deg = 0.0; }));
}

}  // namespace

TEST(Suit, EachRotationChannelReadsAShareOfItsJointsNextRotation) {
  const auto channels = body_channels();
  const Suit suit(channels, SuitOptions{}, 1);
  const auto joint_of = [](const std::string& name) { return name.substr(0, name.find('.')); };
  int slipped = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const SuitChannel& ch = suit.channels()[c];
    if (!ch.rotation) {
      EXPECT_EQ(ch.neighbour, c) << ch.name << ": positions read no other channel";
      continue;
    }
    ASSERT_NE(ch.neighbour, c) << ch.name;
    EXPECT_EQ(joint_of(channels[ch.neighbour]), joint_of(ch.name)) << ch.name;
    EXPECT_LE(std::abs(ch.cross_talk), SuitOptions{}.cross_talk) << ch.name;
    // Moving only the neighbour moves this channel's reading by the share.
    std::vector<double> truth(channels.size(), 0.0), at_zero, moved;
    suit.distort(truth, at_zero);
    truth[ch.neighbour] = 30.0;
    suit.distort(truth, moved);
    EXPECT_NEAR(moved[c] - at_zero[c], 30.0 * ch.cross_talk, 1e-12) << ch.name;
    slipped += std::abs(ch.cross_talk) > 0.01;
  }
  EXPECT_GE(slipped, 20) << "nearly every rotation channel slipped";

  SuitOptions tight;
  tight.cross_talk = 0.0;
  const Suit fitted(channels, tight, 1);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    EXPECT_EQ(fitted.channels()[c].cross_talk, 0.0);
    // Cross-talk has its own generator: the suit's character is the same without it.
    EXPECT_EQ(fitted.channels()[c].offset, suit.channels()[c].offset);
    EXPECT_EQ(fitted.channels()[c].bend, suit.channels()[c].bend);
  }
  SuitOptions loose;
  loose.cross_talk = 0.6;
  EXPECT_THROW(Suit(channels, loose, 1), selfsim::Error);
}
