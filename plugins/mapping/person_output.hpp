// PersonOutput: how the body-map components (mapper.KIND, mapper.retarget) publish the
// person as they see them: the pose in the robot's joints on `output` and, from a second
// copy of the robot's model in that pose, the hands and head in its base frame on
// `effectors` ("" for none). Each channel holds the latest value and gets one event per
// mapped frame.
#pragma once

#include <memory>
#include <string>

#include "selfsim/component/component.hpp"
#include "selfsim/mapping/other_body.hpp"

namespace selfsim::mapping_plugin {

class PersonOutput {
 public:
  PersonOutput(std::string output, std::string effectors)
      : output_(std::move(output)), effectors_channel_(std::move(effectors)) {}

  // Builds the second copy of the robot once (refusing links the model lacks) and declares
  // the channels (every configure).
  void configure(Setup& setup, std::shared_ptr<const robot::RobotModel> model, const mapping::EffectorLinks& links) {
    if (!body_) body_ = std::make_unique<mapping::OtherBody>(std::move(model), links);
    out_ = setup.produce<mapping::OtherJointState>(output_);
    if (!effectors_channel_.empty()) effectors_out_ = setup.produce<mapping::OtherEffectors>(effectors_channel_);
  }

  void publish(const mapping::OtherJointState& joints) {
    out_.publish(joints);
    out_.post(joints);
    if (effectors_channel_.empty()) return;
    body_->follow(joints, effectors_);
    effectors_out_.publish(effectors_);
    effectors_out_.post(effectors_);
  }

 private:
  std::string output_, effectors_channel_;
  std::unique_ptr<mapping::OtherBody> body_;
  mapping::OtherEffectors effectors_;
  Publisher<mapping::OtherJointState> out_;
  Publisher<mapping::OtherEffectors> effectors_out_;
};

}  // namespace selfsim::mapping_plugin
