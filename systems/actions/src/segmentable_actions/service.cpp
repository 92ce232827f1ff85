#include "selfsim/segmentable_actions/service.hpp"

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

ActionSystemService::ActionSystemService()
    : robot_(tree_.begin_root("robot")), repertoire_(std::make_shared<Repertoire>()) {}

ActionSystemService::~ActionSystemService() {
  executive_.reset();
  robot_.end();
}

Executive& ActionSystemService::bind(std::shared_ptr<const WorldView> world, std::shared_ptr<MotionPort> motions,
                                     ExecutiveOptions options) {
  std::lock_guard lock(mutex_);
  if (executive_) {
    if (world != world_ || motions != motions_) {
      throw SegmentableActionsError("the action system is already bound to another world view or motion port");
    }
    return *executive_;
  }
  executive_ = std::make_unique<Executive>(repertoire_, world, motions, options);
  world_ = std::move(world);
  motions_ = std::move(motions);
  return *executive_;
}

Executive* ActionSystemService::executive() noexcept {
  std::lock_guard lock(mutex_);
  return executive_.get();
}

std::vector<ActivationReport> ActionSystemService::tick(std::uint64_t index) {
  std::lock_guard lock(mutex_);
  if (!executive_ || (ticked_ && index == last_index_)) return {};
  ticked_ = true;
  last_index_ = index;
  executive_->tick();
  return executive_->take_finished();
}

}  // namespace selfsim::segmentable_actions
