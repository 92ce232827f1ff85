// Activation planning cost against hierarchy size: from activate() to the first motion
// request, for hierarchies of up to 1,000 action segments (target: under 1 ms at 1,000).
//   Chain  c0 <- s0 (precondition c1) <- s1 ... <- s(n-1): the first motion is at depth n
//   Wide   one condition with n segments; the first n-1 cannot finish (wrong target
//          class), the last one moves
//   Tree   conditions with 3 segments each, all but one branch unachievable, ~n segments
#include <benchmark/benchmark.h>

#include "selfsim/context/context_tree.hpp"
#include "selfsim/segmentable_actions/executive.hpp"

namespace sa = selfsim::segmentable_actions;
using selfsim::Context;
using selfsim::ObjectRef;
using selfsim::Value;

namespace {

// A world with one button and nothing met, and a motion port where motions never end.
class StillWorld final : public sa::WorldView, public sa::MotionPort {
 public:
  StillWorld() : button_{"b", "button", Eigen::Vector3d::Zero(), {}} {}
  const sa::WorldObject* find(std::string_view id) const override { return id == "b" ? &button_ : nullptr; }
  void visit(const std::function<void(const sa::WorldObject&)>& f) const override { f(button_); }
  std::optional<sa::AgentState> agent(sa::Agent) const override { return std::nullopt; }
  sa::MotionId request(const sa::MotionRequest&) override { return ++requests; }
  sa::MotionStatus status(sa::MotionId) const override { return {}; }
  void cancel(sa::MotionId) override {}
  std::uint64_t requests = 0;

 private:
  sa::WorldObject button_;
};

std::shared_ptr<const sa::Condition> never_met(std::string name) {
  return std::make_shared<sa::PredicateCondition>(sa::Condition::Spec{std::move(name), {"target"}, {}, {}},
                                                  [](const Context&, const sa::WorldView&) { return false; });
}

std::shared_ptr<const sa::ActionSegment> push(std::string name, std::string goal, std::vector<sa::Precondition> pre,
                                              const char* target_class = "button") {
  return std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{std::move(name), std::move(goal), std::move(pre), {}, nullptr},
      sa::MotionSpec{.motion = "push", .target_class = target_class});
}

sa::ActionLibrary chain(int n) {
  sa::ActionLibrary lib{"chain", {}, {}};
  for (int i = 0; i < n; ++i) {
    lib.conditions.push_back(never_met("c" + std::to_string(i)));
    std::vector<sa::Precondition> pre;
    if (i + 1 < n) pre.emplace_back("c" + std::to_string(i + 1));
    lib.segments.push_back(push("s" + std::to_string(i), "c" + std::to_string(i), pre));
  }
  return lib;
}

sa::ActionLibrary wide(int n) {
  sa::ActionLibrary lib{"wide", {never_met("c0")}, {}};
  for (int i = 0; i < n; ++i)
    lib.segments.push_back(push("s" + std::to_string(i), "c0", {}, i + 1 < n ? "lock" : "button"));
  return lib;
}

// Each condition has 3 segments: two need a condition with no segments (fail at once), the
// third needs the next level. Depth n/3.
sa::ActionLibrary tree(int n) {
  sa::ActionLibrary lib{"tree", {never_met("impossible")}, {}};
  const int levels = std::max(1, n / 3);
  for (int i = 0; i < levels; ++i) {
    const std::string c = "c" + std::to_string(i);
    lib.conditions.push_back(never_met(c));
    lib.segments.push_back(push(c + "_a", c, {"impossible"}));
    lib.segments.push_back(push(c + "_b", c, {"impossible"}));
    std::vector<sa::Precondition> pre;
    if (i + 1 < levels) pre.emplace_back("c" + std::to_string(i + 1));
    lib.segments.push_back(push(c + "_c", c, pre));
  }
  return lib;
}

void first_motion(benchmark::State& state, sa::ActionLibrary (*make)(int)) {
  const int n = static_cast<int>(state.range(0));
  auto repertoire = std::make_shared<sa::Repertoire>();
  repertoire->add(make(n));
  auto world = std::make_shared<StillWorld>();
  sa::Executive executive(repertoire, world, world, {.trace = false, .max_depth = 100000});
  selfsim::ContextTree tree;
  selfsim::ContextScope robot = tree.begin_root("robot");
  for (auto _ : state) {
    const std::uint64_t before = world->requests;
    const auto id = executive.activate("c0", *robot, {{"target", Value{ObjectRef{"b"}}}});
    executive.tick();     // plans down to the first motion and requests it
    state.PauseTiming();  // tearing the activation down is not part of choosing the motion
    if (world->requests != before + 1) state.SkipWithError("no motion was requested");
    executive.cancel(id);
    (void)executive.take_finished();
    state.ResumeTiming();
  }
  state.counters["segments"] = static_cast<double>(repertoire->segment_names().size());
}

}  // namespace

BENCHMARK_CAPTURE(first_motion, chain, &chain)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(first_motion, wide, &wide)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(first_motion, tree, &tree)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
