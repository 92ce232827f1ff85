// One zone of the body map (an arm, the head, the torso): which of the suit's channels the
// robot reads for it, which of its joints it drives, and its prior one-to-one
// correspondence between them (DefaultPair), which the learned maps start from. Also the
// babbled poses a zone's map is fitted to (TrainingSample).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace selfsim::mapping {

// The robot's prior guess for one joint: joint (rad) = gain * (reading - offset), the
// reading being the channel's value (degrees or metres). gain is in radians per reading
// unit: pi/180 for a degree channel that turns the same way as the joint, -pi/180 for one
// that turns the other way.
struct DefaultPair {
  std::string joint;
  std::string channel;
  double gain = 1.0;
  double offset = 0.0;
};

struct ZoneLayout {
  std::string robot;
  std::string zone;
  std::vector<std::string> channels;  // suit channels, "SEGMENT.CHANNEL"
  std::vector<std::string> joints;    // the robot's joints
  std::vector<DefaultPair> defaults;  // exactly one per joint

  // Throws selfsim::Error, a sentence naming the zone, when a name is empty or repeated,
  // or a joint has no default, or more than one, or its default reads a channel the zone
  // does not have, or a gain or offset is not a finite number (a gain of 0 ignores the
  // channel, so it is refused too).
  void validate() const;
};

// One babbled pose: what the suit read while the person imitated it, and the joint angles
// the robot held.
struct TrainingSample {
  Eigen::VectorXd reading;  // one value per channel of the zone, in its order
  Eigen::VectorXd joints;   // one angle per joint of the zone, in its order, radians
};

// A valid layout's defaults as the maths uses them, one term per joint in joint order.
class DefaultMapping {
 public:
  DefaultMapping() = default;
  explicit DefaultMapping(const ZoneLayout& layout);  // `layout` is valid

  // joints = D(reading). No allocation.
  void apply(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const;
  [[nodiscard]] Eigen::Index channel_of(Eigen::Index joint) const { return terms_[joint].channel; }
  [[nodiscard]] double gain_of(Eigen::Index joint) const { return terms_[joint].gain; }
  [[nodiscard]] Eigen::Index joints() const { return static_cast<Eigen::Index>(terms_.size()); }

 private:
  struct Term {
    Eigen::Index channel = 0;
    double gain = 1.0;
    double offset = 0.0;
  };
  std::vector<Term> terms_;
};

}  // namespace selfsim::mapping
