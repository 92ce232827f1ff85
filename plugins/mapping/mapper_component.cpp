// mapper.linear, mapper.rbf, mapper.rbf_residual: the learned body map as a component
// (stage map). It loads one mapping file per zone (each fitted by that kind of mapper,
// for this robot), maps every motion-capture frame of `input` onto the robot's joints and
// publishes them on `output` (mapping::OtherJointState) and, from a second copy of the
// robot's kinematic model in that pose, the person's hands and head in the robot's base
// frame on `effectors` (mapping::OtherEffectors): each channel's latest value, and one
// event per mapped frame. A zone whose reading lacks a channel or
// holds a NaN is skipped that frame and counted (`mapping_dropped`).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "person_output.hpp"
#include "selfsim/mapping/body_mapper.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

namespace mapping = selfsim::mapping;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class MapperComponent : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::StringList(
            "mappings", {},
            "Mapping files, one per zone (relative to the config), each fitted by this kind of mapper "
            "for this robot (format in systems/mapping/README.md)"),
        ParamSpec::String("input", "mocap", "Channel of the motion-capture MocapFrame readings"),
        ParamSpec::String("output", "human.joint_state", "Channel of the person's pose in the robot's joints"),
        ParamSpec::String("effectors", "human.effectors",
                          "Channel of the person's hands and head in the robot's base frame (\"\": none)"),
        ParamSpec::String("right_hand_link", "right_hand", "The robot's link that stands for the person's right hand"),
        ParamSpec::String("left_hand_link", "left_hand", "The robot's link that stands for the person's left hand"),
        ParamSpec::String("head_link", "head", "The robot's link that stands for the person's head"),
        ParamSpec::Int("report_every", 100,
                       "Emit mapping_dropped for the first skipped frame of a zone and then "
                       "every Nth")
            .range(1, 1e9)};
  }

  MapperComponent(const ComponentArgs& args, std::string kind)
      : name_(args.name),
        kind_(std::move(kind)),
        robot_ref_(args.robot),
        input_(args.params.get_string("input")),
        report_every_(static_cast<std::size_t>(args.params.get_int("report_every"))),
        person_(args.params.get_string("output"), args.params.get_string("effectors")) {
    links_.right_hand = args.params.get_string("right_hand_link");
    links_.left_hand = args.params.get_string("left_hand_link");
    links_.head = args.params.get_string("head_link");
    const auto files = args.params.get_string_list("mappings");
    if (files.empty()) {
      throw selfsim::Error("mapper." + kind_ + " '" + name_ + "' needs at least one mapping file in 'mappings'");
    }
    for (const auto& file : files) {
      std::filesystem::path path(file);
      if (path.is_relative() && !args.config_dir.empty()) path = std::filesystem::path(args.config_dir) / path;
      auto zone = mapping::load_mapping(path);
      if (zone->kind() != kind_) {
        throw selfsim::Error("mapper." + kind_ + " '" + name_ + "': " + path.string() + " holds a mapper." +
                             std::string(zone->kind()) + " map of zone '" + zone->layout().zone +
                             "'; use a component of type mapper." + std::string(zone->kind()) + " for it");
      }
      zones_.push_back(std::move(zone));
    }
  }

  void configure(selfsim::Setup& setup) override {
    auto model = setup.services().get<selfsim::robot::RobotModelCache>()->load(robot_ref_, name_);
    if (!mapper_) {
      mapper_ = std::make_unique<mapping::BodyMapper>(*model, std::move(zones_));
      reported_.assign(mapper_->zones(), 0);
    }
    person_.configure(setup, model, links_);
    in_ = setup.consume<selfsim::mocap::MocapFrame>(input_);
  }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& frame : in_.events()) {
      const bool mapped = mapper_->map(frame, joints_);
      report_skipped(tick);
      if (!mapped) continue;
      person_.publish(joints_);
    }
  }

 private:
  void report_skipped(selfsim::TickContext& tick) {
    if (mapper_->skipped().empty()) return;
    const auto status = mapper_->status();
    for (std::size_t z : mapper_->skipped()) {
      if (reported_[z]++ % report_every_ != 0) continue;
      tick.emit("mapping_dropped", {{"zone", status[z].zone},
                                    {"problem", status[z].last_problem},
                                    {"dropped", status[z].dropped},
                                    {"mapped", status[z].mapped}});
    }
  }

  std::string name_, kind_;
  selfsim::RobotModelRef robot_ref_;
  std::string input_;
  std::size_t report_every_;
  mapping::EffectorLinks links_;
  std::vector<std::unique_ptr<mapping::ZoneMapper>> zones_;  // until configure() builds the body map
  std::unique_ptr<mapping::BodyMapper> mapper_;
  std::vector<std::size_t> reported_;
  mapping::OtherJointState joints_;
  selfsim::Subscriber<selfsim::mocap::MocapFrame> in_;
  selfsim::mapping_plugin::PersonOutput person_;
};

struct LinearMapperComponent final : MapperComponent {
  explicit LinearMapperComponent(const ComponentArgs& args) : MapperComponent(args, "linear") {}
};
struct RbfMapperComponent final : MapperComponent {
  explicit RbfMapperComponent(const ComponentArgs& args) : MapperComponent(args, "rbf") {}
};
struct RbfResidualMapperComponent final : MapperComponent {
  explicit RbfResidualMapperComponent(const ComponentArgs& args) : MapperComponent(args, "rbf_residual") {}
};

}  // namespace

void register_motor_babbling(selfsim::PluginRegistrar& registrar);  // babbling_component.cpp
void register_imitation(selfsim::PluginRegistrar& registrar);       // imitation_component.cpp
void register_retarget(selfsim::PluginRegistrar& registrar);        // retarget_component.cpp
void register_face_babbling(selfsim::PluginRegistrar& registrar);   // face_babbling_component.cpp
void register_face_mapper(selfsim::PluginRegistrar& registrar);     // face_mapper_component.cpp

SELFSIM_PLUGIN(mapping, "0.2.0") {
  register_motor_babbling(registrar);
  register_imitation(registrar);
  register_retarget(registrar);
  register_face_babbling(registrar);
  register_face_mapper(registrar);
  registrar.add<LinearMapperComponent>(
      "mapper.linear", "Body map, the baseline: each robot joint an affine function of its suit channel");
  registrar.add<RbfMapperComponent>("mapper.rbf",
                                    "Body map: radial basis functions with an affine tail on the whole map");
  registrar.add<RbfResidualMapperComponent>(
      "mapper.rbf_residual",
      "Body map, the thesis's: the default one-to-one mapping plus radial basis functions on its error");
}
