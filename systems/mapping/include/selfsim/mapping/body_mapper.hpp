// BodyMapper: the whole body map of one robot, a ZoneMapper per zone (right arm, left
// arm, torso...), applied to a motion-capture frame of the whole suit. Each zone's
// channels are taken from the frame (ReadingAssembler) and its joints written into the
// robot's joint vector; a zone whose reading is incomplete (a missing channel, a NaN) is
// skipped that frame and counted, and its joints keep their last mapped value.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/reading_assembler.hpp"
#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::mapping {

class BodyMapper {
 public:
  // Every mapper trained, for this robot (its name), its joints degrees of freedom of the
  // model, no joint in two zones. Throws selfsim::Error naming the zone and the joint.
  BodyMapper(const robot::RobotModel& model, std::vector<std::unique_ptr<ZoneMapper>> zones);

  // Maps `frame` into `out` (sized to the model's degrees of freedom on first use, at the
  // rest positions given to set_rest). True when at least one zone was mapped.
  bool map(const mocap::MocapFrame& frame, OtherJointState& out);

  // Where unmapped joints are until a zone maps them (default: zero, or the nearest limit).
  void set_rest(const Eigen::VectorXd& rest);

  struct ZoneStatus {
    std::string zone;
    std::size_t mapped = 0;    // frames this zone was mapped in
    std::size_t dropped = 0;   // frames it was skipped in (missing channel or NaN)
    std::string last_problem;  // why it was last skipped
  };
  [[nodiscard]] std::vector<ZoneStatus> status() const;
  [[nodiscard]] std::size_t zones() const { return zones_.size(); }
  [[nodiscard]] const ZoneMapper& zone(std::size_t i) const { return *zones_[i].mapper; }
  // The zones skipped in the last map() call (indices into status()).
  [[nodiscard]] const std::vector<std::size_t>& skipped() const { return skipped_; }

 private:
  struct Zone {
    std::unique_ptr<ZoneMapper> mapper;
    ReadingAssembler assembler;
    std::vector<std::size_t> dofs;  // per zone joint, its index in the robot's joint vector
    Eigen::VectorXd reading, joints;
    std::size_t mapped = 0;
  };
  std::vector<Zone> zones_;
  Eigen::VectorXd rest_;
  std::vector<std::size_t> skipped_;
  std::uint64_t frames_ = 0;
};

}  // namespace selfsim::mapping
