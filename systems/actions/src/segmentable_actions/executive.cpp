#include "selfsim/segmentable_actions/executive.hpp"

#include <algorithm>
#include <map>
#include <unordered_set>

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

const char* to_string(ActivationState state) noexcept {
  switch (state) {
    case ActivationState::Running:
      return "running";
    case ActivationState::Succeeded:
      return "succeeded";
    case ActivationState::Failed:
      return "failed";
  }
  return "?";
}

const char* to_string(FailureKind kind) noexcept {
  switch (kind) {
    case FailureKind::None:
      return "none";
    case FailureKind::Unachievable:
      return "unachievable";
    case FailureKind::Cycle:
      return "cycle";
    case FailureKind::Error:
      return "error";
  }
  return "?";
}

namespace {

enum class Step { Running, Succeeded, Failed };

// Forwards to the real port and counts the requests of the activation being stepped.
class CountingPort final : public MotionPort {
 public:
  explicit CountingPort(MotionPort& port) : port_(port) {}
  MotionId request(const MotionRequest& request) override {
    if (counter_) ++*counter_;
    return port_.request(request);
  }
  MotionStatus status(MotionId id) const override { return port_.status(id); }
  void cancel(MotionId id) override { port_.cancel(id); }
  void count_into(std::uint64_t* counter) { counter_ = counter; }

 private:
  MotionPort& port_;
  std::uint64_t* counter_ = nullptr;
};

struct Activation;
struct SegmentFrame;

// One Condition being made true, in one context.
struct ConditionFrame {
  ConditionFrame(Activation& activation, SegmentFrame* parent, std::shared_ptr<const Condition> condition,
                 ContextScope scope, Context& context);
  ~ConditionFrame();
  ConditionFrame(const ConditionFrame&) = delete;
  ConditionFrame& operator=(const ConditionFrame&) = delete;

  Step step();
  Step step_unguarded();
  void abort();

  Activation& act;
  SegmentFrame* parent;  // the segment that needs it; null for the activation's root
  std::shared_ptr<const Condition> def;
  ContextScope own_scope;  // a precondition's bindings, when it has some
  Context* ctx;
  std::string label;
  bool on_path = false;
  bool started = false;
  std::vector<std::shared_ptr<const ActionSegment>> candidates;
  std::size_t next = 0;
  ContextScope child_scope;  // the sub-context of the segment being tried
  std::unique_ptr<SegmentFrame> child;
  std::vector<std::string> failures;
  FailureKind failure = FailureKind::None;
  std::string reason;
};

// One Action Segment being run for a Condition.
struct SegmentFrame {
  enum class Phase { Preconditions, Start, Running, Compound };

  SegmentFrame(Activation& activation, ConditionFrame* parent, std::shared_ptr<const ActionSegment> segment,
               Context& context);
  ~SegmentFrame();
  SegmentFrame(const SegmentFrame&) = delete;
  SegmentFrame& operator=(const SegmentFrame&) = delete;

  Step step();
  Step step_unguarded();
  void abort();
  Step fail(FailureKind kind, std::string why);
  // Opens the context a condition reference is evaluated in; nullopt + reason on a bad binding.
  std::optional<std::string> open_for(const Precondition& ref, ContextScope& scope, Context*& context);
  SegmentEnv env();

  Activation& act;
  ConditionFrame* parent;
  std::shared_ptr<const ActionSegment> def;
  Context* ctx;
  Phase phase = Phase::Preconditions;
  std::size_t pre_index = 0;
  int passes = 0;
  std::unique_ptr<ConditionFrame> pre;  // a precondition (or the compound's condition) being activated
  std::unique_ptr<SegmentRun> run;
  bool run_live = false;
  FailureKind failure = FailureKind::None;
  std::string reason;
};

struct Activation {
  Activation(const Repertoire& r, const WorldView& w, CountingPort& p, const ExecutiveOptions& o,
             const std::uint64_t& t)
      : repertoire(r), world(w), port(p), options(o), tick(t) {}

  // Callers test tracing() first, so no message is built when tracing is off.
  [[nodiscard]] bool tracing() const { return options.trace; }
  void note(std::string text) { report.trace.push_back(std::move(text)); }
  [[nodiscard]] bool too_deep() const { return depth > options.max_depth; }

  const Repertoire& repertoire;
  const WorldView& world;
  CountingPort& port;
  const ExecutiveOptions& options;
  const std::uint64_t& tick;
  ActivationReport report;
  std::unordered_set<std::string> on_path;  // labels of the conditions on the current path
  std::size_t depth = 0;
  // Declared before root: the root's contexts are below this one and end first.
  ContextScope scope;
  std::unique_ptr<ConditionFrame> root;
};

// ---------------------------------------------------------------------------------------

ConditionFrame::ConditionFrame(Activation& activation, SegmentFrame* parent_segment,
                               std::shared_ptr<const Condition> condition, ContextScope scope, Context& context)
    : act(activation), parent(parent_segment), def(std::move(condition)), own_scope(std::move(scope)), ctx(&context) {
  ++act.depth;
  label = def->label(*ctx);
  if (act.too_deep()) {
    failure = FailureKind::Error;
    reason = "the hierarchy is deeper than " + std::to_string(act.options.max_depth) + " at " + label;
    return;
  }
  if (act.on_path.count(label)) {
    // The chain from the earlier occurrence down to this one.
    std::vector<std::string> chain{label};
    for (SegmentFrame* seg = parent; seg != nullptr; seg = seg->parent->parent) {
      chain.push_back(seg->def->name());
      chain.push_back(seg->parent->label);
      if (seg->parent->label == label) break;
    }
    std::reverse(chain.begin(), chain.end());
    std::string text;
    for (const auto& link : chain) text += (text.empty() ? "" : " <- ") + link;
    failure = FailureKind::Cycle;
    reason = "cycle in preconditions: " + text;
    if (act.tracing()) act.note(reason);
    return;
  }
  act.on_path.insert(label);
  on_path = true;
}

ConditionFrame::~ConditionFrame() {
  child.reset();
  child_scope.end();
  if (on_path) act.on_path.erase(label);
  --act.depth;
}

void ConditionFrame::abort() {
  if (child) child->abort();
}

Step ConditionFrame::step() {
  try {
    return step_unguarded();
  } catch (const std::exception& e) {
    child.reset();
    child_scope.end();
    failure = FailureKind::Error;
    reason = label + ": " + e.what();
    return Step::Failed;
  }
}

Step ConditionFrame::step_unguarded() {
  if (failure != FailureKind::None) return Step::Failed;
  if (!started) {
    started = true;
    if (def->is_met(*ctx, act.world)) {
      if (act.tracing()) act.note(label + ": already met");
      return Step::Succeeded;
    }
    candidates = act.repertoire.segments_for(*def);
    if (act.tracing())
      act.note(label + ": not met; " + std::to_string(candidates.size()) + " action segment(s) to try");
  }
  while (true) {
    if (child) {
      const Step s = child->step();
      if (s == Step::Running) return Step::Running;
      const std::string segment = child->def->name();
      if (s == Step::Failed) {
        if (child->failure == FailureKind::Cycle || child->failure == FailureKind::Error) {
          failure = child->failure;
          reason = child->reason;
          child.reset();
          child_scope.end();
          return Step::Failed;
        }
        failures.push_back(child->reason);
        if (act.tracing()) act.note(label + ": " + segment + " failed");
      } else {
        if (act.tracing()) act.note(label + ": " + segment + " finished");
      }
      child.reset();
      child_scope.end();
      if (def->is_met(*ctx, act.world)) {
        if (act.tracing()) act.note(label + ": met");
        return Step::Succeeded;
      }
      if (s == Step::Succeeded) failures.push_back(segment + ": finished, but " + label + " is still not met");
      continue;
    }
    if (next >= candidates.size()) {
      failure = FailureKind::Unachievable;
      if (candidates.empty()) {
        reason = "no action segment can achieve " + def->name();
      } else if (failures.size() == 1) {
        reason = failures.front();
      } else {
        reason = "all " + std::to_string(failures.size()) + " action segments failed: ";
        for (std::size_t i = 0; i < failures.size(); ++i) reason += (i ? "; " : "") + failures[i];
      }
      return Step::Failed;
    }
    std::shared_ptr<const ActionSegment> segment = candidates[next++];
    Context* context = ctx;
    if (!def->child_bindings().empty()) {
      BoundValues bound = resolve_bindings(def->child_bindings(), *ctx, act.world);
      if (bound.error) {
        failures.push_back(segment->name() + ": " + *bound.error);
        continue;
      }
      child_scope = ctx->begin_context(def->name());
      for (auto& [key, value] : bound.values) child_scope->set_value(key, std::move(value));
      context = &*child_scope;
    }
    if (auto why = segment->cannot_finish(*context, act.world)) {
      failures.push_back(segment->name() + ": cannot finish: " + *why);
      if (act.tracing()) act.note(label + ": " + segment->name() + " cannot finish: " + *why);
      child_scope.end();
      continue;
    }
    if (act.tracing()) act.note(label + ": try " + segment->name());
    child = std::make_unique<SegmentFrame>(act, this, std::move(segment), *context);
  }
}

// ---------------------------------------------------------------------------------------

SegmentFrame::SegmentFrame(Activation& activation, ConditionFrame* parent_condition,
                           std::shared_ptr<const ActionSegment> segment, Context& context)
    : act(activation), parent(parent_condition), def(std::move(segment)), ctx(&context) {
  ++act.depth;
}

SegmentFrame::~SegmentFrame() {
  pre.reset();
  if (run && run_live) {
    try {
      SegmentEnv e = env();
      run->abort(e);
    } catch (...) {  // a context that ended: nothing more to stop
    }
  }
  --act.depth;
}

SegmentEnv SegmentFrame::env() { return SegmentEnv{*ctx, act.world, act.port, act.tick, def->name()}; }

void SegmentFrame::abort() {
  if (pre) pre->abort();
  if (run && run_live) {
    SegmentEnv e = env();
    run->abort(e);
    run_live = false;
  }
}

Step SegmentFrame::fail(FailureKind kind, std::string why) {
  failure = kind;
  reason = std::move(why);
  return Step::Failed;
}

std::optional<std::string> SegmentFrame::open_for(const Precondition& ref, ContextScope& scope, Context*& context) {
  context = ctx;
  if (ref.bindings.empty()) return std::nullopt;
  BoundValues bound = resolve_bindings(ref.bindings, *ctx, act.world);
  if (bound.error) return bound.error;
  scope = ctx->begin_context(ref.condition);
  for (auto& [key, value] : bound.values) scope->set_value(key, std::move(value));
  context = &*scope;
  return std::nullopt;
}

Step SegmentFrame::step() {
  try {
    return step_unguarded();
  } catch (const std::exception& e) {
    pre.reset();
    if (run && run_live) {
      run_live = false;
      try {
        SegmentEnv en = env();
        run->abort(en);
      } catch (...) {
      }
    }
    return fail(FailureKind::Error, def->name() + ": " + e.what());
  }
}

Step SegmentFrame::step_unguarded() {
  const std::string& name = def->name();
  if (act.too_deep()) {
    return fail(FailureKind::Error,
                "the hierarchy is deeper than " + std::to_string(act.options.max_depth) + " at " + name);
  }
  while (phase == Phase::Preconditions) {
    const auto& preconditions = def->preconditions();
    if (pre) {
      const Step s = pre->step();
      if (s == Step::Running) return Step::Running;
      if (s == Step::Failed) {
        if (pre->failure == FailureKind::Cycle || pre->failure == FailureKind::Error) {
          const FailureKind kind = pre->failure;
          std::string why = pre->reason;
          pre.reset();
          return fail(kind, std::move(why));
        }
        std::string why = name + ": precondition " + pre->label + " could not be met: " + pre->reason;
        pre.reset();
        return fail(FailureKind::Unachievable, std::move(why));
      }
      if (act.tracing()) act.note(name + ": precondition " + pre->label + " achieved");
      pre.reset();
      ++pre_index;
      continue;
    }
    if (pre_index < preconditions.size()) {
      const Precondition& ref = preconditions[pre_index];
      std::shared_ptr<const Condition> condition = act.repertoire.condition(ref.condition);
      if (!condition) {
        return fail(FailureKind::Unachievable, name + ": precondition " + ref.condition + " is not a known condition");
      }
      ContextScope scope;
      Context* context = nullptr;
      if (auto bad = open_for(ref, scope, context)) {
        return fail(FailureKind::Unachievable, name + ": precondition " + ref.condition + ": " + *bad);
      }
      if (condition->is_met(*context, act.world)) {
        ++pre_index;
        continue;
      }
      if (act.tracing()) act.note(name + ": precondition " + condition->label(*context) + " not met; activating it");
      pre = std::make_unique<ConditionFrame>(act, this, std::move(condition), std::move(scope), *context);
      continue;
    }
    // All handled: verify that achieving a later one did not undo an earlier one.
    std::optional<std::size_t> undone;
    for (std::size_t i = 0; i < preconditions.size() && !undone; ++i) {
      std::shared_ptr<const Condition> condition = act.repertoire.condition(preconditions[i].condition);
      ContextScope scope;
      Context* context = nullptr;
      if (!condition || open_for(preconditions[i], scope, context) || !condition->is_met(*context, act.world))
        undone = i;
    }
    if (undone) {
      if (++passes >= act.options.precondition_passes) {
        return fail(FailureKind::Unachievable, name + ": precondition " + preconditions[*undone].condition +
                                                   " no longer holds after " + std::to_string(passes) + " passes");
      }
      if (act.tracing())
        act.note(name + ": precondition " + preconditions[*undone].condition + " no longer holds; again");
      pre_index = *undone;
      continue;
    }
    phase = Phase::Start;
  }

  if (phase == Phase::Start) {
    if (auto why = def->cannot_finish(*ctx, act.world)) {
      return fail(FailureKind::Unachievable, name + ": cannot finish: " + *why);
    }
    if (const Precondition* inner = def->compound()) {
      std::shared_ptr<const Condition> condition = act.repertoire.condition(inner->condition);
      if (!condition) {
        return fail(FailureKind::Unachievable,
                    name + ": compound action " + inner->condition + " is not a known condition");
      }
      ContextScope scope;
      Context* context = nullptr;
      if (auto bad = open_for(*inner, scope, context)) {
        return fail(FailureKind::Unachievable, name + ": compound action " + inner->condition + ": " + *bad);
      }
      if (act.tracing()) act.note(name + ": running compound action " + condition->label(*context));
      pre = std::make_unique<ConditionFrame>(act, this, std::move(condition), std::move(scope), *context);
      phase = Phase::Compound;
    } else {
      if (act.tracing()) act.note(name + ": start");
      run = def->make_run();
      run_live = true;
      SegmentEnv e = env();
      const RunStatus s = run->start(e);
      phase = Phase::Running;
      if (s.state == RunStatus::State::Done) {
        run_live = false;
        if (act.tracing()) act.note(name + ": done");
        return Step::Succeeded;
      }
      if (s.state == RunStatus::State::CannotFinish) {
        run_live = false;
        return fail(FailureKind::Unachievable, name + ": " + s.reason);
      }
      return Step::Running;
    }
  }

  if (phase == Phase::Compound) {
    const Step s = pre->step();
    if (s == Step::Running) return Step::Running;
    if (s == Step::Succeeded) {
      if (act.tracing()) act.note(name + ": compound action " + pre->label + " achieved");
      pre.reset();
      return Step::Succeeded;
    }
    if (pre->failure == FailureKind::Cycle || pre->failure == FailureKind::Error) {
      const FailureKind kind = pre->failure;
      std::string why = pre->reason;
      pre.reset();
      return fail(kind, std::move(why));
    }
    std::string why = name + ": compound action " + pre->label + " could not be met: " + pre->reason;
    pre.reset();
    return fail(FailureKind::Unachievable, std::move(why));
  }

  // Running: Cannot Finish is asked every tick; the action's own Do Until ends it.
  if (auto why = def->cannot_finish(*ctx, act.world)) {
    SegmentEnv e = env();
    run->abort(e);
    run_live = false;
    return fail(FailureKind::Unachievable, name + ": cannot finish: " + *why);
  }
  SegmentEnv e = env();
  const RunStatus s = run->update(e);
  if (s.state == RunStatus::State::Running) return Step::Running;
  run_live = false;
  if (s.state == RunStatus::State::Done) {
    if (act.tracing()) act.note(name + ": done");
    return Step::Succeeded;
  }
  return fail(FailureKind::Unachievable, name + ": " + s.reason);
}

}  // namespace

// ---------------------------------------------------------------------------------------

struct Executive::Impl {
  Impl(std::shared_ptr<const Repertoire> r, std::shared_ptr<const WorldView> w, std::shared_ptr<MotionPort> m,
       ExecutiveOptions o)
      : repertoire(std::move(r)), world(std::move(w)), motions(std::move(m)), port(*motions), options(o) {}

  void finish(Activation& a, Step s, const std::string& cancelled = {}) {
    ActivationReport& r = a.report;
    r.finished_tick = tick;
    if (!cancelled.empty()) {
      r.state = ActivationState::Failed;
      r.failure = FailureKind::Error;
      r.message = "activation of " + r.label + " " + cancelled;
    } else if (s == Step::Succeeded) {
      r.state = ActivationState::Succeeded;
      r.message = r.label + " achieved";
    } else {
      r.state = ActivationState::Failed;
      r.failure = a.root->failure == FailureKind::None ? FailureKind::Error : a.root->failure;
      r.message = "activation of " + r.label + " failed: " + a.root->reason;
    }
    if (a.tracing()) a.note(r.message);
    finished_queue.push_back(r.id);
  }

  // Keeps a finished report, dropping the oldest beyond the limit (unless still queued).
  void keep(ActivationId id, ActivationReport report) {
    finished.emplace(id, std::move(report));
    while (finished.size() > std::max<std::size_t>(options.kept_reports, 1) &&
           std::find(finished_queue.begin(), finished_queue.end(), finished.begin()->first) == finished_queue.end()) {
      finished.erase(finished.begin());
    }
  }

  std::shared_ptr<const Repertoire> repertoire;
  std::shared_ptr<const WorldView> world;
  std::shared_ptr<MotionPort> motions;
  CountingPort port;
  ExecutiveOptions options;
  std::uint64_t tick = 0;
  ActivationId next_id = 1;
  std::map<ActivationId, std::unique_ptr<Activation>> running;
  std::map<ActivationId, ActivationReport> finished;
  std::vector<ActivationId> finished_queue;
};

Executive::Executive(std::shared_ptr<const Repertoire> repertoire, std::shared_ptr<const WorldView> world,
                     std::shared_ptr<MotionPort> motions, ExecutiveOptions options) {
  if (!repertoire || !world || !motions) {
    throw SegmentableActionsError("the executive needs a repertoire, a world view and a motion port");
  }
  impl_ = std::make_unique<Impl>(std::move(repertoire), std::move(world), std::move(motions), options);
}

Executive::~Executive() {
  if (!impl_) return;
  for (auto& [id, activation] : impl_->running) {
    try {
      activation->root->abort();
    } catch (...) {
    }
  }
  impl_->running.clear();
}

bool Executive::query(const std::string& condition, const Context& context) const {
  auto c = impl_->repertoire->condition(condition);
  if (!c) throw SegmentableActionsError("cannot query '" + condition + "': no loaded action library defines it");
  return c->is_met(context, *impl_->world);
}

ActivationId Executive::activate(const std::string& condition, Context& parent,
                                 std::vector<std::pair<std::string, Value>> parameters) {
  auto c = impl_->repertoire->condition(condition);
  if (!c) throw SegmentableActionsError("cannot activate '" + condition + "': no loaded action library defines it");
  const ActivationId id = impl_->next_id++;
  auto a = std::make_unique<Activation>(*impl_->repertoire, *impl_->world, impl_->port, impl_->options, impl_->tick);
  a->scope = parent.begin_context("activation_" + std::to_string(id));
  for (auto& [key, value] : parameters) a->scope->set_value(key, std::move(value));
  a->root = std::make_unique<ConditionFrame>(*a, nullptr, std::move(c), ContextScope{}, *a->scope);
  a->report.id = id;
  a->report.label = a->root->label;
  a->report.started_tick = impl_->tick;
  if (a->tracing()) a->note("activate " + a->report.label);
  impl_->running.emplace(id, std::move(a));
  return id;
}

void Executive::tick() {
  Impl& m = *impl_;
  ++m.tick;
  for (auto it = m.running.begin(); it != m.running.end();) {
    Activation& a = *it->second;
    m.port.count_into(&a.report.motions_requested);
    const Step s = a.root->step();
    m.port.count_into(nullptr);
    if (s == Step::Running) {
      ++it;
      continue;
    }
    m.finish(a, s);
    m.keep(it->first, std::move(a.report));
    it = m.running.erase(it);
  }
}

std::uint64_t Executive::ticks() const noexcept { return impl_->tick; }

void Executive::cancel(ActivationId id) {
  Impl& m = *impl_;
  auto it = m.running.find(id);
  if (it == m.running.end()) return;
  Activation& a = *it->second;
  a.root->abort();
  m.finish(a, Step::Failed, "was cancelled");
  m.keep(id, std::move(a.report));
  m.running.erase(it);
}

const ActivationReport& Executive::report(ActivationId id) const {
  if (auto it = impl_->running.find(id); it != impl_->running.end()) return it->second->report;
  if (auto it = impl_->finished.find(id); it != impl_->finished.end()) return it->second;
  throw SegmentableActionsError("no activation has id " + std::to_string(id));
}

bool Executive::running(ActivationId id) const { return impl_->running.count(id) != 0; }

std::size_t Executive::running_count() const { return impl_->running.size(); }

std::vector<ActivationReport> Executive::take_finished() {
  std::vector<ActivationReport> out;
  for (ActivationId id : impl_->finished_queue) out.push_back(impl_->finished.at(id));
  impl_->finished_queue.clear();
  return out;
}

const ActivationReport& Executive::run_until_done(ActivationId id, std::uint64_t max_ticks,
                                                  const std::function<void()>& between) {
  for (std::uint64_t i = 0; i < max_ticks && running(id); ++i) {
    tick();
    if (between) between();
  }
  return report(id);
}

const Repertoire& Executive::repertoire() const noexcept { return *impl_->repertoire; }
const WorldView& Executive::world() const noexcept { return *impl_->world; }

}  // namespace selfsim::segmentable_actions
