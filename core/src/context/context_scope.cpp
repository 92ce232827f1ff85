#include "selfsim/context/context_scope.hpp"

#include "selfsim/context/context.hpp"

namespace selfsim {

ContextScope::~ContextScope() { end(); }

ContextScope::ContextScope(ContextScope&& other) noexcept : context_(std::move(other.context_)) {}

ContextScope& ContextScope::operator=(ContextScope&& other) noexcept {
  if (this != &other) {
    end();
    context_ = std::move(other.context_);
  }
  return *this;
}

void ContextScope::end() noexcept {
  if (!context_) return;
  const std::shared_ptr<Context> context = std::move(context_);
  context_.reset();
  context->end({});
}

bool ContextScope::is_active() const noexcept { return context_ && context_->is_active(); }

Context& ContextScope::context() const {
  if (!context_) throw ContextError("this ContextScope holds no context (it was moved from, ended, or never opened)");
  return *context_;
}

}  // namespace selfsim
