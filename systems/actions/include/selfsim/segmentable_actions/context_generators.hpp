// Context generator modules (thesis 5.1.1, 5.4.1): each answers, from a given agent's
// perspective (the robot's or the human's), whether the context an Action Segment needs
// is present, and which parameters the agent is using: "is there a button near the
// human's hand, and which?". fill() writes what it found into a context, e.g. a
// simulation context in which the segment's goal is then evaluated. The reusable set:
//   NearestToHand  the object of a class nearest the agent's hand, within a radius
//   PointedAt      the object of a class the agent points at, within an angle
//   WithinReach    the object of a class nearest the agent's hand among those within its reach
//   Related        another generator's find mapped through a relation of the found object:
//                  "the button that the lock nearest the hand locks" (its distance kept)
// Ties are broken by object id, so answers never depend on the world's storage order.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

// What a module found: the parameters to write, how well it fits and a sentence for logs.
struct FoundContext {
  std::vector<std::pair<std::string, Value>> parameters;
  std::string summary;  // "blue (button) 0.03 m from the human's hand"
  // How far the context is from the agent's act, smaller fitting better: metres from the
  // hand (NearestToHand, WithinReach) or radians off the pointing line (PointedAt).
  // Inference ranks the candidates of one motion by it.
  double distance = 0.0;
};

class ContextGenerator {
 public:
  ContextGenerator() = default;
  ContextGenerator(const ContextGenerator&) = delete;
  ContextGenerator& operator=(const ContextGenerator&) = delete;
  virtual ~ContextGenerator();

  // "nearest button to the hand within 0.15 m", for logs.
  [[nodiscard]] virtual std::string describe() const = 0;
  // The context found from `agent`'s perspective, or nullopt if it does not fit.
  [[nodiscard]] virtual std::optional<FoundContext> generate(const WorldView& world, Agent agent) const = 0;
  // generate(), then writes its parameters into `context`. False (context untouched) if none.
  [[nodiscard]] bool fill(Context& context, const WorldView& world, Agent agent) const;
};

class NearestToHand final : public ContextGenerator {
 public:
  NearestToHand(std::string object_class, double radius, std::string key = "target");
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<FoundContext> generate(const WorldView& world, Agent agent) const override;

 private:
  std::string class_;
  double radius_;
  std::string key_;
};

class PointedAt final : public ContextGenerator {
 public:
  // max_angle in radians between the pointing direction and the direction to the object.
  PointedAt(std::string object_class, double max_angle, std::string key = "target");
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<FoundContext> generate(const WorldView& world, Agent agent) const override;

 private:
  std::string class_;
  double max_angle_;
  std::string key_;
};

class WithinReach final : public ContextGenerator {
 public:
  explicit WithinReach(std::string object_class, std::string key = "target");
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<FoundContext> generate(const WorldView& world, Agent agent) const override;

 private:
  std::string class_;
  std::string key_;
};

// Wraps a generator and maps what it found through a relation: the ObjectRef it wrote
// under `key` is replaced by the object that the found object's `relation` property names
// (Related(NearestToHand("lock", r), "locks"): the lock nearest the hand, answered as the
// button it locks, for a segment whose goal is about that button). The distance is the
// inner generator's; the other parameters are kept. Nothing is found when the inner
// generator finds nothing, wrote no ObjectRef under `key`, or the found object lacks the
// relation (a lock that locks nothing).
class Related final : public ContextGenerator {
 public:
  Related(std::shared_ptr<const ContextGenerator> inner, std::string relation, std::string key = "target");
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<FoundContext> generate(const WorldView& world, Agent agent) const override;

 private:
  std::shared_ptr<const ContextGenerator> inner_;
  std::string relation_;
  std::string key_;
};

}  // namespace selfsim::segmentable_actions
