// actions.blocks: the thesis's example of why sub-contexts are needed (section 4.6).
//   block_at(target, destination)  the block is at the destination
//   block_clear(destination)       no block other than target is at the destination. Its
//       segment is move_block again, in its own sub-context where target := the block
//       in the way and destination := the nearest free place beside it, so the parent's
//       parameters are intact when the nested move is done.
//   move_block                     motion move_block at target to destination;
//                                  precondition block_clear; goal block_at
#include <cmath>

#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentable_actions/library_component.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
using sa::Binding;
using selfsim::Context;
using selfsim::ObjectRef;

// The block (other than `except`) within `tolerance` of `place`, lowest id first.
const sa::WorldObject* block_on(const sa::WorldView& world, const Eigen::Vector3d& place, const std::string& except,
                                double tolerance) {
  const sa::WorldObject* found = nullptr;
  world.visit([&](const sa::WorldObject& o) {
    if (found == nullptr && o.object_class == "block" && o.id != except && (o.position - place).norm() <= tolerance) {
      found = &o;
    }
  });
  return found;
}

sa::ActionLibrary blocks_library(double tolerance, double spacing, double radius) {
  auto block_at = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"block_at", {"target", "destination"}, {}, {}},
      [tolerance](const Context& c, const sa::WorldView& w) {
        auto ref = c.try_get<ObjectRef>("target");
        auto place = c.try_get<Eigen::Vector3d>("destination");
        const sa::WorldObject* b = ref ? w.find(ref->id) : nullptr;
        return b != nullptr && place && (b->position - *place).norm() <= tolerance;
      });
  Binding in_the_way = Binding::computed(
      "target", "the block on destination",
      [tolerance](const Context& parent, const sa::WorldView& w, std::string& why) -> std::optional<selfsim::Value> {
        const auto place = parent.get<Eigen::Vector3d>("destination");
        const auto self = parent.try_get<ObjectRef>("target");
        const sa::WorldObject* b = block_on(w, place, self ? self->id : "", tolerance);
        if (b == nullptr) {
          why = "no block is in the way";
          return std::nullopt;
        }
        return selfsim::Value{ObjectRef{b->id}};
      });
  Binding free_place =
      Binding::computed("destination", "a free place beside destination",
                        [tolerance, spacing](const Context& parent, const sa::WorldView& w,
                                             std::string& why) -> std::optional<selfsim::Value> {
                          const auto place = parent.get<Eigen::Vector3d>("destination");
                          for (int k = 1; k <= 20; ++k) {
                            for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0),
                                                               Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0)}) {
                              const Eigen::Vector3d candidate = place + dir * spacing * k;
                              if (block_on(w, candidate, "", tolerance) == nullptr) return selfsim::Value{candidate};
                            }
                          }
                          why = "no free place within 20 spacings";
                          return std::nullopt;
                        });
  auto block_clear = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"block_clear", {"destination"}, {"move_block"}, {in_the_way, free_place}},
      [tolerance](const Context& c, const sa::WorldView& w) {
        auto place = c.try_get<Eigen::Vector3d>("destination");
        if (!place) return false;
        auto self = c.try_get<ObjectRef>("target");
        return block_on(w, *place, self ? self->id : "", tolerance) == nullptr;
      });
  auto move_block = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{
          "move_block", "block_at", {"block_clear"}, {}, std::make_shared<sa::NearestToHand>("block", radius)},
      sa::MotionSpec{
          .motion = "move_block", .target_key = "target", .target_class = "block", .position_key = "destination"});
  return sa::ActionLibrary{"blocks", {block_at, block_clear}, {move_block}};
}

class BlocksLibrary final : public sa::ActionLibraryComponent {
 public:
  static std::vector<selfsim::ParamSpec> params() {
    auto list = sa::ActionLibraryComponent::common_params();
    list.push_back(
        selfsim::ParamSpec::Double("tolerance", 0.05, "A block this near (m) a place is on it").range(0.001, 1.0));
    list.push_back(
        selfsim::ParamSpec::Double("spacing", 0.1, "Step (m) when looking for a free place").range(0.001, 1.0));
    list.push_back(
        selfsim::ParamSpec::Double("hand_radius", 0.15, "Context generator: how near the hand (m)").range(0.0, 2.0));
    return list;
  }

  explicit BlocksLibrary(const selfsim::ComponentArgs& args)
      : ActionLibraryComponent(args,
                               blocks_library(args.params.get_double("tolerance"), args.params.get_double("spacing"),
                                              args.params.get_double("hand_radius"))) {}
};

}  // namespace

SELFSIM_PLUGIN(actions_blocks, "1.0.0") {
  registrar.add<BlocksLibrary>("actions.blocks",
                               "Block moving: block_at, block_clear, move_block (nested in a sub-context)");
}
