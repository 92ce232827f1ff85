// world.virtual: the virtual world as a component (stage sense). It reads its world file
// when made, builds the Bullet scene (table, buttons, doors, human) with the config's robot
// when configured (refusing overlapping objects), provides itself as the world::VirtualWorld service named after
// the component (and, with world_view, a ground-truth segmentable_actions::WorldView), and
// each tick steps the world, emits its events and publishes its WorldState.
#include <memory>
#include <optional>

#include "bullet_world.hpp"
#include "ground_truth_view.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/util/nearest.hpp"
#include "world_file.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
namespace w = selfsim::world;
using selfsim::ParamSpec;

class VirtualWorldComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("file", "",
                        "The world file (configs/worlds/*.yaml): table, buttons, doors, human, robot's initial joints")
            .required(),
        ParamSpec::String("state", "world.state", "Channel to publish the world::WorldState on, every tick"),
        ParamSpec::Bool("robot", true, "Put the robot of the config's robot: block in the world"),
        ParamSpec::Bool("world_view", false,
                        "Also share a ground-truth segmentable_actions::WorldView (unnamed) for action libraries"),
        ParamSpec::String("robot_hand", "right_fingertip", "world_view: the link that is the robot's hand"),
        ParamSpec::String("robot_base", "right_shoulder_pitch_link",
                          "world_view: the link that is the robot's base (its shoulder)"),
        ParamSpec::Double("reach", 0.6, "world_view: how far (m) each agent reaches from its base").range(0.0, 10.0),
        ParamSpec::String("follow", "",
                          "A robot::JointState channel the world's robot follows (a real driver's measured joints; "
                          "\"\": only set_robot_joints, as actuator.virtual_robot does)")};
  }

  explicit VirtualWorldComponent(const selfsim::ComponentArgs& args)
      : name_(args.name),
        robot_ref_(args.robot),
        file_(w::load_world_file(args.params.get_string("file"))),
        state_channel_(args.params.get_string("state")),
        with_robot_(args.params.get_bool("robot")),
        with_view_(args.params.get_bool("world_view")),
        robot_hand_(args.params.get_string("robot_hand")),
        robot_base_(args.params.get_string("robot_base")),
        reach_(args.params.get_double("reach")),
        follow_channel_(args.params.get_string("follow")) {}

  void configure(selfsim::Setup& setup) override {
    std::shared_ptr<const selfsim::robot::RobotModel> model;
    if (with_robot_) model = setup.services().get<selfsim::robot::RobotModelCache>()->load(robot_ref_, name_);
    try {
      world_ = std::make_shared<w::BulletWorld>(file_, model);
    } catch (const w::WorldError& e) {
      throw w::WorldError("world.virtual '" + name_ + "' refuses its world:\n" + e.what());
    }
    if (with_view_ && model) {
      hand_link_ = link(*model, robot_hand_, "robot_hand");
      base_link_ = link(*model, robot_base_, "robot_base");
    }
    for (std::size_t k = 0; k < file_.human.size(); ++k) {
      if (file_.human[k].name == "hand") human_hand_ = k;
      if (file_.human[k].name == "upper_arm") human_base_ = k;
    }
    state_out_ = setup.produce<w::WorldState>(state_channel_);
    if (!follow_channel_.empty()) {
      if (!model)
        throw w::WorldError("world.virtual '" + name_ + "': follow needs the robot in the world (robot: true)");
      follow_ = setup.consume<selfsim::robot::JointState>(follow_channel_);
    }
    setup.provide<w::VirtualWorld>(world_, name_);
    if (with_view_) {
      view_ = std::make_shared<w::GroundTruthView>(world_->file(), world_->state());
      view_->update(world_->state(), robot_agent(), human_agent(), world_->state().time);
      try {
        setup.provide<sa::WorldView>(view_);
      } catch (const selfsim::Error&) {
        throw w::WorldError("world.virtual '" + name_ +
                            "' cannot share its world view: another component already shares the "
                            "segmentable_actions::WorldView; set world_view: false on one of them");
      }
    }
  }

  void tick(selfsim::TickContext& tick) override {
    events_.clear();
    // The measured joints of the last tick (a real driver's): the world's robot is their twin.
    if (follow_.valid() && follow_.has_value() && follow_.version() != followed_) {
      followed_ = follow_.version();
      const auto& q = follow_.latest()->positions;
      if (q.size() == world_->state().robot_joints.size() && q.allFinite())
        world_->set_robot_joints(q);
      else
        tick.emit("world_follow_refused", {{"channel", follow_channel_}, {"size", q.size()}});
    }
    world_->step(tick.t(), events_);
    for (auto& e : events_) tick.emit(e.type, std::move(e.payload));
    if (view_) view_->update(world_->state(), robot_agent(), human_agent(), tick.t());
    state_out_.publish(world_->state());
  }

 private:
  std::size_t link(const selfsim::robot::RobotModel& model, const std::string& name, const char* param) const {
    if (auto index = model.find_link(name)) return *index;
    std::vector<std::string> names;
    for (const auto& l : model.links()) names.push_back(l.name);
    std::string sentence = "world.virtual '" + name_ + "': parameter " + param + " names link '" + name +
                           "', which robot '" + model.name() + "' does not have";
    if (auto near = selfsim::nearest_name(name, names)) sentence += " (did you mean '" + *near + "'?)";
    throw w::WorldError(sentence);
  }

  [[nodiscard]] std::optional<sa::AgentState> robot_agent() const {
    if (!world_->model() || !hand_link_) return std::nullopt;
    sa::AgentState a;
    a.hand = world_->link_poses()[*hand_link_].translation();
    a.base = world_->link_poses()[*base_link_].translation();
    a.reach = reach_;
    return a;
  }

  [[nodiscard]] std::optional<sa::AgentState> human_agent() const {
    if (!human_hand_) return std::nullopt;
    sa::AgentState a;
    a.hand = world_->state().human[*human_hand_].pose.translation();
    a.base = human_base_ ? world_->human_part_top(*human_base_) : a.hand;
    a.reach = reach_;
    return a;
  }

  std::string name_;
  selfsim::RobotModelRef robot_ref_;
  w::WorldFile file_;
  std::string state_channel_;
  bool with_robot_;
  bool with_view_;
  std::string robot_hand_;
  std::string robot_base_;
  double reach_;
  std::optional<std::size_t> hand_link_, base_link_;
  std::optional<std::size_t> human_hand_, human_base_;
  std::shared_ptr<w::BulletWorld> world_;
  std::shared_ptr<w::GroundTruthView> view_;
  std::vector<w::WorldEvent> events_;
  selfsim::Publisher<w::WorldState> state_out_;
  std::string follow_channel_;
  selfsim::Subscriber<selfsim::robot::JointState> follow_;
  std::uint64_t followed_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(virtual_world, "0.1.0") {
  registrar.add<VirtualWorldComponent>(
      "world.virtual",
      "The virtual world: a Bullet scene of a table, buttons (a lockable one and its lock), sliding doors, the robot "
      "and the human's hand and arm; a fingertip pushed into a button toggles it, a hand pushing a door slides it");
}
