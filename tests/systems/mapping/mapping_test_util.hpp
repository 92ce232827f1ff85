// A synthetic motion-capture suit for the body-mapping tests: a zone of joints, each read
// by one channel in degrees, distorted as sensors/virtual_human's suit distorts (an offset,
// a gain, a quadratic bend, noise) plus cross-talk from the neighbouring joint. Everything
// is drawn from seeds, so each test is the same on every run.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/util/error.hpp"

namespace mapping_test {

using selfsim::mapping::DefaultPair;
using selfsim::mapping::TrainingSample;
using selfsim::mapping::ZoneLayout;
using selfsim::mapping::ZoneMapper;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct SuitOptions {
  double offset_deg = 12.0;  // offsets in [-offset_deg, offset_deg]
  double gain_spread = 0.15;
  double bend = 0.12;
  double cross_talk = 0.1;  // share of the next joint's angle each channel also reads
  double noise_deg = 0.3;
};

class SyntheticSuit {
 public:
  SyntheticSuit(int joints, SuitOptions options, std::uint64_t seed = 7) : options_(options) {
    std::mt19937_64 character(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < joints; ++k) {
      Channel c;
      c.offset = unit(character) * options.offset_deg;
      c.gain = (1.0 + unit(character) * options.gain_spread) * (k == 2 ? -1.0 : 1.0);  // channel 2 is mirrored
      c.bend = unit(character) * options.bend;
      channels_.push_back(c);
    }
  }

  [[nodiscard]] int joints() const { return static_cast<int>(channels_.size()); }

  // The robot's prior: joint k read by channel k, one degree a degree, the sign known.
  [[nodiscard]] ZoneLayout layout() const {
    ZoneLayout layout{.robot = "leo", .zone = "right_arm"};
    for (int k = 0; k < joints(); ++k) {
      layout.channels.push_back("right_arm_" + std::to_string(k) + ".Zrotation");
      layout.joints.push_back("right_arm_" + std::to_string(k));
      layout.defaults.push_back(DefaultPair{layout.joints.back(), layout.channels.back(),
                                            (channels_[k].gain < 0 ? -1.0 : 1.0) / kDegPerRad, 0.0});
    }
    return layout;
  }

  // A prior that knows each channel's offset and gain: exact for a suit without bend,
  // cross-talk or noise.
  [[nodiscard]] ZoneLayout calibrated_layout() const {
    ZoneLayout layout = this->layout();
    for (int k = 0; k < joints(); ++k) {
      layout.defaults[k].gain = 1.0 / (channels_[k].gain * kDegPerRad);
      layout.defaults[k].offset = channels_[k].offset;
    }
    return layout;
  }

  [[nodiscard]] Eigen::VectorXd read(const Eigen::VectorXd& joints_rad, std::mt19937_64& rng) const {
    std::normal_distribution<double> noise(0.0, options_.noise_deg);
    const Eigen::VectorXd deg = joints_rad * kDegPerRad;
    Eigen::VectorXd reading(joints());
    for (int k = 0; k < joints(); ++k) {
      const Channel& c = channels_[k];
      const double d = deg[k];
      reading[k] = c.offset + c.gain * d + c.bend * d * std::abs(d) / 90.0 +
                   options_.cross_talk * deg[(k + 1) % joints()] + (options_.noise_deg > 0 ? noise(rng) : 0.0);
    }
    return reading;
  }

  [[nodiscard]] Eigen::VectorXd random_pose(std::mt19937_64& rng, double range_rad = 1.0) const {
    std::uniform_real_distribution<double> angle(-range_rad, range_rad);
    Eigen::VectorXd pose(joints());
    for (int k = 0; k < joints(); ++k) pose[k] = angle(rng);
    return pose;
  }

  [[nodiscard]] std::vector<TrainingSample> babble(int poses, std::mt19937_64& rng) const {
    std::vector<TrainingSample> samples;
    for (int i = 0; i < poses; ++i) {
      const Eigen::VectorXd pose = random_pose(rng);
      samples.push_back({read(pose, rng), pose});
    }
    return samples;
  }

  // The root mean square joint error (radians) of `mapper` over `poses` fresh poses.
  [[nodiscard]] double joint_rms(const ZoneMapper& mapper, int poses, std::mt19937_64& rng) const {
    double sum = 0.0;
    Eigen::VectorXd mapped(joints());
    for (int i = 0; i < poses; ++i) {
      const Eigen::VectorXd pose = random_pose(rng);
      mapper.map(read(pose, rng), mapped);
      sum += (mapped - pose).squaredNorm();
    }
    return std::sqrt(sum / (poses * joints()));
  }

 private:
  struct Channel {
    double offset = 0.0, gain = 1.0, bend = 0.0;
  };
  SuitOptions options_;
  std::vector<Channel> channels_;
};

// The sentence of the selfsim::Error `f` throws, or "" when it throws none.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const selfsim::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace mapping_test
