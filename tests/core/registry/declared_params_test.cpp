// A component type's parameter schema declared on its class (static params(), next to the
// constructor that reads it) is the one registrar.add<T>(name, summary) registers; the
// older form with the list as an argument still serves a class that declares none. A
// class that declares params() and is given a list as well does not compile (the
// static_assert in PluginRegistrar::add; DeclaresParams below is its condition).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/registry/registry.hpp"

using ::testing::ElementsAre;
using namespace selfsim;

namespace {

class Declares final : public Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::Double("gain", 2.0, "Scale").range(0, 10), ParamSpec::Path("file", "", "Input").required()};
  }
  explicit Declares(const ComponentArgs& args) : gain_(args.params.get_double("gain")) {}
  void tick(TickContext&) override {}
  [[nodiscard]] double gain() const { return gain_; }

 private:
  double gain_;
};

class DeclaresNone final : public Component {
 public:
  explicit DeclaresNone(const ComponentArgs&) {}
  void tick(TickContext&) override {}
};

// A member function named params() is not a declared schema.
class MemberNamedParams final : public Component {
 public:
  explicit MemberNamedParams(const ComponentArgs&) {}
  void tick(TickContext&) override {}
  [[nodiscard]] int params() const { return 0; }
};

static_assert(DeclaresParams<Declares>);
static_assert(!DeclaresParams<DeclaresNone>);
static_assert(!DeclaresParams<MemberNamedParams>);

std::vector<std::string> names(const std::vector<ParamSpec>& specs) {
  std::vector<std::string> out;
  for (const auto& spec : specs) out.push_back(spec.name);
  return out;
}

}  // namespace

TEST(DeclaredParams, AddTakesTheSchemaTheClassDeclares) {
  PluginRegistrar registrar;
  registrar.add<Declares>("sensor.declares", "declares its parameters");
  registrar.add<Declares>("motor.declares", "and runs in the actuate stage", Stage::Actuate);
  ASSERT_EQ(registrar.types().size(), 2u);
  const TypeInfo& plain = registrar.types()[0];
  EXPECT_THAT(names(plain.params), ElementsAre("gain", "file"));
  EXPECT_EQ(plain.params[0].max, 10.0);
  EXPECT_TRUE(plain.params[1].is_required());
  EXPECT_FALSE(plain.stage.has_value());
  EXPECT_EQ(plain.effective_stage(), Stage::Sense);
  const TypeInfo& staged = registrar.types()[1];
  EXPECT_THAT(names(staged.params), ElementsAre("gain", "file"));
  EXPECT_EQ(staged.stage, Stage::Actuate);
  ASSERT_TRUE(plain.factory);
  EXPECT_FALSE(plain.factory_with_registry);
}

TEST(DeclaredParams, AClassThatDeclaresNoneTakesTheListOrHasNoParameters) {
  PluginRegistrar registrar;
  registrar.add<DeclaresNone>("sensor.listed", "the older form", {ParamSpec::Int("n", 3, "Count")});
  registrar.add<DeclaresNone>("sensor.listed_staged", "with a stage", {ParamSpec::Int("n", 3, "Count")}, Stage::Act);
  registrar.add<DeclaresNone>("sensor.bare", "no parameters");
  registrar.add<DeclaresNone>("sensor.empty_list", "an empty list", {});
  registrar.add<MemberNamedParams>("sensor.member", "a member params() is not a schema");
  ASSERT_EQ(registrar.types().size(), 5u);
  EXPECT_THAT(names(registrar.types()[0].params), ElementsAre("n"));
  EXPECT_FALSE(registrar.types()[0].stage.has_value());
  EXPECT_THAT(names(registrar.types()[1].params), ElementsAre("n"));
  EXPECT_EQ(registrar.types()[1].stage, Stage::Act);
  EXPECT_TRUE(registrar.types()[2].params.empty());
  EXPECT_TRUE(registrar.types()[3].params.empty());
  EXPECT_FALSE(registrar.types()[3].stage.has_value());
  EXPECT_TRUE(registrar.types()[4].params.empty());
}
