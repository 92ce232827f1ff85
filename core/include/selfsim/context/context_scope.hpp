// The RAII form of begin_context / end_context: a ContextScope owns one open context and
// ends it when destroyed (or on end()). An action that runs for many ticks keeps its
// scope as a member; a Condition keeps the scope of the sub-context it opened for its
// children. Move-only: moving hands the open context over, copying is not allowed.
#pragma once

#include <memory>
#include <utility>

namespace selfsim {

class Context;

class [[nodiscard]] ContextScope {
 public:
  ContextScope() noexcept = default;  // empty: holds no context
  ~ContextScope();

  ContextScope(const ContextScope&) = delete;
  ContextScope& operator=(const ContextScope&) = delete;
  ContextScope(ContextScope&& other) noexcept;
  // Ends the context this scope held before taking over other's.
  ContextScope& operator=(ContextScope&& other) noexcept;

  // Ends the context, and first every context still open below it. Idempotent; the scope
  // is empty afterwards.
  void end() noexcept;

  // True if the scope holds a context (it was not moved from or ended).
  [[nodiscard]] bool has_context() const noexcept { return context_ != nullptr; }
  // True if the scope holds a context that is still open. False when an ancestor's end
  // also ended this one: the scope still holds it, but every use of it throws.
  [[nodiscard]] bool is_active() const noexcept;

  // The context; throws ContextError if the scope is empty.
  [[nodiscard]] Context& context() const;
  Context* operator->() const { return &context(); }
  Context& operator*() const { return context(); }

 private:
  friend class Context;
  friend class ContextTree;
  explicit ContextScope(std::shared_ptr<Context> context) noexcept : context_(std::move(context)) {}

  std::shared_ptr<Context> context_;
};

}  // namespace selfsim
