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

std::vector<ActivationReport> ActionSystemService::tick(std::uint64_t index, bool* ticked) {
  std::lock_guard lock(mutex_);
  if (ticked != nullptr) *ticked = false;
  if (!executive_) return {};
  if (ticked_ && index == last_index_) return last_finished_;
  ticked_ = true;
  last_index_ = index;
  executive_->tick();
  last_finished_ = executive_->take_finished();
  for (const ActivationReport& report : last_finished_) {
    kept_.push_back(report);
    ++finished_count_;
  }
  while (kept_.size() > kKeptReports) kept_.pop_front();
  if (ticked != nullptr) *ticked = true;
  return last_finished_;
}

ActionSystemService::Finished ActionSystemService::finished_since(std::uint64_t cursor) const {
  std::lock_guard lock(mutex_);
  Finished out;
  out.cursor = finished_count_;
  if (cursor >= finished_count_) return out;
  const std::uint64_t first_kept = finished_count_ - kept_.size();
  if (cursor < first_kept) {
    out.missed = first_kept - cursor;
    cursor = first_kept;
  }
  for (auto it = kept_.begin() + static_cast<std::ptrdiff_t>(cursor - first_kept); it != kept_.end(); ++it) {
    out.reports.push_back(*it);
  }
  return out;
}

}  // namespace selfsim::segmentable_actions
