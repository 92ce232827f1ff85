// mapper.retarget: any humanoid suit or BVH stream onto the robot without calibration (stage
// map). `skeleton` is a BVH file with the suit's hierarchy (its joint names are the frames'
// segment names, as sensor.bvh_file and sensor.bvh_stream publish them); each frame on
// `input` is put back into the skeleton's channel order and retargeted (mapping::Retargeter)
// onto the robot's arms, torso and head, published like mapper.KIND's output: the person's
// joints on `output` and the model's hands and head on `effectors`. A frame lacking one of
// the skeleton's channels or holding a NaN is skipped and counted (`mapping_dropped`).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "person_output.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/retarget.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace mocap = selfsim::mocap;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class RetargetComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::Path("skeleton", "", "A BVH file with the suit's hierarchy (and frames, to find its up axis)")
                .required(),
            ParamSpec::String("skeleton_units", "cm", "The skeleton file's length unit (frames' positions are metres)"),
            ParamSpec::String("up", "", "The skeleton's up axis: x, y, z, -x, -y, -z (\"\": from its frames)"),
            ParamSpec::Bool("left_handed", false, "The skeleton's frame is left-handed (mirror it)"),
            ParamSpec::String("input", "mocap", "Channel of the motion-capture MocapFrame readings"),
            ParamSpec::String("output", "human.joint_state", "Channel of the person's pose in the robot's joints"),
            ParamSpec::String("effectors", "human.effectors",
                              "Channel of the person's hands and head in the robot's base frame (\"\": none)"),
            ParamSpec::Int("report_every", 100, "Emit mapping_dropped for the first skipped frame and then every Nth")
                .range(1, 1e9)};
  }

  explicit RetargetComponent(const ComponentArgs& args)
      : args_(args),
        input_(args.params.get_string("input")),
        report_every_(static_cast<std::size_t>(args.params.get_int("report_every"))),
        metres_per_unit_(mocap::units_to_metres(args.params.get_string("skeleton_units"))),
        person_(args.params.get_string("output"), args.params.get_string("effectors")) {}

  void configure(selfsim::Setup& setup) override {
    auto model = setup.services().get<selfsim::robot::RobotModelCache>()->load(args_.robot, args_.name);
    if (!retargeter_) {
      mapping::RetargetOptions options;
      options.up = args_.params.get_string("up");
      if (args_.params.get_bool("left_handed")) options.left_handed = true;
      retargeter_ = std::make_unique<mapping::Retargeter>(mocap::BvhClip::load(args_.params.get_string("skeleton")),
                                                          model, mapping::RetargetRobot{}, options);
      joints_.positions = model->neutral_configuration();
      joints_.mapped.assign(model->dof(), 0);
      for (const auto dof : retargeter_->driven_dofs()) joints_.mapped[static_cast<std::size_t>(dof)] = 1;
      const auto& clip = retargeter_->skeleton();
      for (const auto& joint : clip.joints()) {
        for (const auto c : joint.channels) {
          names_.push_back(joint.name + "." + mocap::to_string(c));
          scale_.push_back(mocap::is_rotation(c) ? 1.0 : 1.0 / metres_per_unit_);
        }
      }
      values_.resize(names_.size());
    }
    person_.configure(setup, model, mapping::EffectorLinks{});
    in_ = setup.consume<mocap::MocapFrame>(input_);
  }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& frame : in_.events()) {
      if (!assemble(frame)) {
        if (dropped_++ % report_every_ == 0) {
          tick.emit("mapping_dropped",
                    {{"zone", "retarget"}, {"problem", problem_}, {"dropped", dropped_}, {"mapped", mapped_}});
        }
        continue;
      }
      retargeter_->map(values_, joints_.positions);
      joints_.time = frame.t;
      joints_.frame = mapped_++;
      person_.publish(joints_);
    }
  }

 private:
  // The frame's values in the skeleton's channel order; false (problem_ says why) when one
  // is missing or not finite.
  bool assemble(const mocap::MocapFrame& frame) {
    if (frame.channels != table_) {
      table_ = frame.channels;
      index_.assign(names_.size(), SIZE_MAX);
      for (std::size_t i = 0; i < names_.size(); ++i) {
        if (const auto at = frame.index_of(names_[i])) index_[i] = *at;
      }
    }
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (index_[i] == SIZE_MAX || index_[i] >= frame.values.size()) {
        problem_ = "the frame has no channel '" + names_[i] + "' of the skeleton";
        return false;
      }
      const double v = frame.values[index_[i]];
      if (!std::isfinite(v)) {
        problem_ = "channel '" + names_[i] + "' is not a finite number";
        return false;
      }
      values_[i] = v * scale_[i];
    }
    return true;
  }

  ComponentArgs args_;
  std::string input_;
  std::size_t report_every_;
  double metres_per_unit_;
  std::unique_ptr<mapping::Retargeter> retargeter_;
  std::vector<std::string> names_;
  std::vector<double> scale_, values_;
  std::shared_ptr<const std::vector<std::string>> table_;
  std::vector<std::size_t> index_;
  std::string problem_;
  std::size_t dropped_ = 0, mapped_ = 0;
  mapping::OtherJointState joints_;
  selfsim::Subscriber<mocap::MocapFrame> in_;
  selfsim::mapping_plugin::PersonOutput person_;
};

}  // namespace

void register_retarget(selfsim::PluginRegistrar& registrar);
void register_retarget(selfsim::PluginRegistrar& registrar) {
  registrar.add<RetargetComponent>("mapper.retarget",
                                   "Body map without calibration: any humanoid BVH skeleton retargeted onto the robot");
}
