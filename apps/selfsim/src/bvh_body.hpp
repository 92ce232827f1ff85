// BvhBody: a motion-capture file seen in the robot's own body, frame by frame, for the
// commands that read BVH (`selfsim map`, `selfsim recognize`): with `retarget` any humanoid
// skeleton is retargeted onto the robot without calibration; with mapping files (one per
// zone) the body maps calibration learned are applied to the file's channels. Each frame
// gives the person's joints and the robot model's hands and head in its base frame.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mapping/body_mapper.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/retarget.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/suit_mapping.hpp"

namespace selfsim::cli {

struct BvhBodyOptions {
  std::vector<std::string> mappers{"retarget"};  // "retarget", or mapping files
  std::string up;                                // retarget: the file's up axis ("": from its frames)
  bool left_handed = false;                      // retarget: mirror a left-handed frame
  std::string units = "cm";                      // mapping files: the file's length unit
};

// Adds --mapper, --up, --left-handed and --units to a command, filling `options`.
void add_bvh_body_options(CLI::App& command, BvhBodyOptions& options);

class BvhBody {
 public:
  // Throws selfsim::Error (or InputError) for a skeleton it cannot retarget or a mapping
  // file that does not fit the robot or the file's channels.
  BvhBody(const mocap::BvhClip& clip, std::shared_ptr<const robot::RobotModel> model, const BvhBodyOptions& options);

  // Frame f in the robot's joints and effectors; false when the learned maps skipped it.
  bool frame(std::size_t f, mapping::OtherJointState& joints, mapping::OtherEffectors& effectors);
  [[nodiscard]] bool retargeting() const noexcept { return retargeter_ != nullptr; }
  // "retargeting (arms from ...)" or "the learned maps", and the zones' skipped frames.
  [[nodiscard]] std::string describe() const;

 private:
  const mocap::BvhClip& clip_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::unique_ptr<mapping::Retargeter> retargeter_;
  std::unique_ptr<mocap::SuitMapping> suit_;
  std::unique_ptr<mapping::BodyMapper> mapper_;
  mapping::OtherBody body_;
  mocap::MocapFrame frame_;
};

}  // namespace selfsim::cli
