#include "selfsim/segmentable_actions/action_segment.hpp"

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

SegmentRun::~SegmentRun() = default;

ActionSegment::ActionSegment(Spec spec) : spec_(std::move(spec)) {
  if (spec_.name.empty()) throw SegmentableActionsError("an action segment needs a name");
}

ActionSegment::~ActionSegment() = default;

std::optional<std::string> ActionSegment::cannot_finish(const Context& /*context*/, const WorldView& /*world*/) const {
  return std::nullopt;
}

namespace {

ActionSegment::Spec with_motion(ActionSegment::Spec spec, const MotionSpec& motion) {
  if (spec.motions.empty() && !motion.motion.empty()) spec.motions.push_back(motion.motion);
  return spec;
}

// One motion: request it, then follow its status.
class MotionRun final : public SegmentRun {
 public:
  explicit MotionRun(const MotionSegment& segment) : segment_(segment) {}

  RunStatus start(SegmentEnv& env) override {
    MotionRequest request = segment_.make_request(env.context);
    request.requester = env.segment;
    description_ = request.describe();
    id_ = env.motions.request(request);
    started_ = env.tick;
    return update(env);
  }

  RunStatus update(SegmentEnv& env) override {
    const MotionStatus status = env.motions.status(id_);
    switch (status.state) {
      case MotionState::Succeeded:
        finished_ = true;
        return RunStatus::done();
      case MotionState::Failed:
        finished_ = true;
        return RunStatus::cannot_finish("motion " + description_ + " failed: " + status.reason);
      case MotionState::Running:
        break;
    }
    if (env.tick - started_ >= segment_.motion_spec().timeout_ticks) {
      env.motions.cancel(id_);
      finished_ = true;
      return RunStatus::cannot_finish("motion " + description_ + " did not finish within " +
                                      std::to_string(segment_.motion_spec().timeout_ticks) + " ticks");
    }
    return RunStatus::running();
  }

  void abort(SegmentEnv& env) override {
    if (!finished_ && id_ != 0) env.motions.cancel(id_);
    finished_ = true;
  }

 private:
  const MotionSegment& segment_;
  std::string description_;
  MotionId id_ = 0;
  std::uint64_t started_ = 0;
  bool finished_ = false;
};

}  // namespace

MotionSegment::MotionSegment(Spec spec, MotionSpec motion)
    : ActionSegment(with_motion(std::move(spec), motion)), motion_(std::move(motion)) {
  if (motion_.motion.empty()) throw SegmentableActionsError("motion segment '" + name() + "' names no motion");
}

std::optional<std::string> MotionSegment::cannot_finish(const Context& context, const WorldView& world) const {
  if (!motion_.target_key.empty()) {
    std::optional<Value> v = context.find(motion_.target_key);
    if (!v) return "no '" + motion_.target_key + "' parameter";
    const auto* ref = std::get_if<ObjectRef>(&*v);
    if (ref == nullptr) return "'" + motion_.target_key + "' is " + describe(*v) + ", not an object";
    const WorldObject* object = world.find(ref->id);
    if (object == nullptr) return ref->id + " is not in the world";
    if (!motion_.target_class.empty() && object->object_class != motion_.target_class) {
      return ref->id + " is a " + object->object_class + ", not a " + motion_.target_class;
    }
  }
  if (!motion_.position_key.empty()) {
    std::optional<Value> v = context.find(motion_.position_key);
    if (!v) return "no '" + motion_.position_key + "' parameter";
    if (!std::holds_alternative<Eigen::Vector3d>(*v)) {
      return "'" + motion_.position_key + "' is " + describe(*v) + ", not a position";
    }
  }
  for (const auto& [param, key] : motion_.parameter_keys) {
    if (!context.contains(key)) return "no '" + key + "' parameter";
  }
  return std::nullopt;
}

MotionRequest MotionSegment::make_request(const Context& context) const {
  MotionRequest request;
  request.motion = motion_.motion;
  request.requester = name();
  if (!motion_.target_key.empty()) request.target = context.get<ObjectRef>(motion_.target_key);
  if (!motion_.position_key.empty()) request.position = context.get<Eigen::Vector3d>(motion_.position_key);
  for (const auto& [param, key] : motion_.parameter_keys) {
    std::optional<Value> v = context.find(key);
    if (!v) throw SegmentableActionsError("motion segment '" + name() + "': no '" + key + "' parameter");
    request.parameters.emplace(param, std::move(*v));
  }
  return request;
}

std::unique_ptr<SegmentRun> MotionSegment::make_run() const { return std::make_unique<MotionRun>(*this); }

CompoundSegment::CompoundSegment(Spec spec, Precondition inner)
    : ActionSegment(std::move(spec)), inner_(std::move(inner)) {
  if (inner_.condition.empty()) throw SegmentableActionsError("compound segment '" + name() + "' names no condition");
}

std::unique_ptr<SegmentRun> CompoundSegment::make_run() const {
  throw SegmentableActionsError("compound segment '" + name() + "' is run by the executive, not by a SegmentRun");
}

}  // namespace selfsim::segmentable_actions
