// A component whose configure() throws leaves nothing behind: the channels (and services)
// it declared before it threw are rolled back, so a fixed component declaring the same
// ones is accepted, whether it is hot-added after the failure or built in the same config.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/runtime/runtime.hpp"

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace selfsim;

namespace {

// sensor.half_configured: declares its channels, then finds its configuration wrong.
class HalfConfigured final : public Component {
 public:
  explicit HalfConfigured(const ComponentArgs&) {}
  void configure(Setup& setup) override {
    out_ = setup.produce<double>("shared.value");
    in_ = setup.consume<double>("shared.input");
    throw Error("half_configured: the gain is wrong");
  }
  void tick(TickContext&) override {}

 private:
  Publisher<double> out_;
  Subscriber<double> in_;
};

// sensor.value_maker: the fixed one, producing the same channel.
class ValueMaker final : public Component {
 public:
  explicit ValueMaker(const ComponentArgs&) {}
  void configure(Setup& setup) override { out_ = setup.produce<double>("shared.value"); }
  void tick(TickContext&) override { out_.publish(1.5); }

 private:
  Publisher<double> out_;
};

// actions.value_reader: emits the first value it reads.
class ValueReader final : public Component {
 public:
  explicit ValueReader(const ComponentArgs&) {}
  void configure(Setup& setup) override { in_ = setup.consume_optional<double>("shared.value"); }
  void tick(TickContext& tick) override {
    if (seen_ || !in_.has_value()) return;
    seen_ = true;
    tick.emit("value_read", {{"value", *in_.latest()}});
  }

 private:
  Subscriber<double> in_;
  bool seen_ = false;
};

template <typename T>
TypeInfo type_info(const std::string& name, Stage stage) {
  return TypeInfo{name, "test type", stage, {}, [](const ComponentArgs& a) -> std::unique_ptr<Component> {
                    return std::make_unique<T>(a);
                  }};
}

void register_types(Registry& registry) {
  std::vector<TypeInfo> types{type_info<HalfConfigured>("sensor.half_configured", Stage::Sense),
                              type_info<ValueMaker>("sensor.value_maker", Stage::Sense),
                              type_info<ValueReader>("actions.value_reader", Stage::Act)};
  std::vector<std::string> names;
  for (const auto& t : types) names.push_back(t.name);
  registry.commit(PluginInfo{"rollback", "1.0.0", "", "", "", names}, nullptr, types);
}

Config config(const std::string& components) {
  return parse_config("scheduler: {rate_hz: 100, clock: sim, duration_s: 0.05}\ncomponents:\n" + components,
                      "rollback.yaml");
}

bool declared_by(const std::vector<Bus::Endpoint>& endpoints, const std::string& component) {
  for (const auto& e : endpoints) {
    if (e.component == component) return true;
  }
  return false;
}

}  // namespace

TEST(FailedBuild, AHotAddThatThrowsInConfigureLeavesNoChannelsAndTheFixedOneIsAccepted) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(config("  - {name: reader, type: actions.value_reader}\n"), log);
  register_types(runtime.registry());
  runtime.prepare();

  try {
    runtime.hot_add(parse_component("{name: maker, type: sensor.half_configured}", "control"));
    FAIL() << "a component whose configure() threw was added";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_THAT(e.problems()[0], HasSubstr("half_configured: the gain is wrong"));
  }
  EXPECT_FALSE(declared_by(runtime.bus().producers(), "maker"));
  EXPECT_FALSE(declared_by(runtime.bus().consumers(), "maker"));
  EXPECT_THAT(runtime.bus().channel_names(), ElementsAre("shared.value"));  // the reader's; shared.input is gone

  // The fixed config, under the same name, producing the same channel.
  EXPECT_NO_THROW(runtime.hot_add(parse_component("{name: maker, type: sensor.value_maker}", "control")));
  runtime.run();
  bool read = false;
  for (const auto& e : log.events()) read = read || (e.type == "value_read" && e.payload["value"] == 1.5);
  EXPECT_TRUE(read) << "the fixed producer's value never reached the reader";
}

TEST(FailedBuild, AFailedComponentOfAConfigIsTheOnlyProblemNotAlsoItsChannels) {
  EventLog log;
  Runtime runtime(config("  - {name: broken, type: sensor.half_configured}\n"
                         "  - {name: fixed, type: sensor.value_maker}\n"),
                  log);
  register_types(runtime.registry());
  try {
    runtime.prepare();
    FAIL() << "a config with a component whose configure() threw was prepared";
  } catch (const ValidationError& e) {
    EXPECT_THAT(e.problems(), ElementsAre(HasSubstr("half_configured: the gain is wrong")));
  }
  EXPECT_FALSE(declared_by(runtime.bus().producers(), "broken"));
  EXPECT_TRUE(declared_by(runtime.bus().producers(), "fixed"));
}
