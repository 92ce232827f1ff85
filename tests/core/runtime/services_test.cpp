// Declared services: a component provides a service or requires one in configure(); the
// runtime (and so `selfsim validate`) refuses a config whose required service nobody
// provides, with a sentence naming the component, its type and the service; the handle
// gives the service from start() on; an optional one may be missing; a component joining
// a running system with a missing service is rejected (component_rejected), not left waiting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "selfsim/runtime/runtime.hpp"

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace selfsim;

namespace selfsim::services_test {
struct Gadget {
  int value = 0;
};
struct Widget {};
}  // namespace selfsim::services_test

namespace selfsim {
template <>
struct ServiceProvidedBy<services_test::Gadget> {
  static constexpr const char* text = "a sensor.gadget_maker named '{instance}' provides it";
};
}  // namespace selfsim

namespace {

using services_test::Gadget;
using services_test::Widget;

// sensor.gadget_maker: provides a Gadget named after itself, holding 42.
class GadgetMaker final : public Component {
 public:
  explicit GadgetMaker(const ComponentArgs& args) : name_(args.name) {}
  void configure(Setup& setup) override {
    auto gadget = std::make_shared<Gadget>();
    gadget->value = 42;
    setup.provide<Gadget>(gadget, name_);
  }
  void tick(TickContext&) override {}

 private:
  std::string name_;
};

// actions.gadget_user: requires the Gadget named by `gadget`, optionally an unnamed Widget;
// reads them in start() and emits what it found on its first tick.
class GadgetUser final : public Component {
 public:
  explicit GadgetUser(const ComponentArgs& args) : gadget_name_(args.params.get_string("gadget")) {}
  void configure(Setup& setup) override {
    gadget_ = setup.require<Gadget>(gadget_name_);
    widget_ = setup.require_optional<Widget>();
  }
  void start() override {
    gadget_at_start_ = gadget_.get();
    has_widget_ = widget_.get() != nullptr;
  }
  void tick(TickContext& tick) override {
    if (ticked_) return;
    ticked_ = true;
    tick.emit("gadget_seen", {{"value", gadget_at_start_->value},
                              {"same_in_tick", gadget_.get() == gadget_at_start_},
                              {"widget", has_widget_}});
  }

 private:
  std::string gadget_name_;
  Required<Gadget> gadget_;
  Required<Widget> widget_;
  std::shared_ptr<Gadget> gadget_at_start_;
  bool has_widget_ = false;
  bool ticked_ = false;
};

void register_types(Registry& registry) {
  TypeInfo maker{"sensor.gadget_maker",
                 "Provides a Gadget named after the component",
                 Stage::Sense,
                 {},
                 [](const ComponentArgs& a) -> std::unique_ptr<Component> { return std::make_unique<GadgetMaker>(a); }};
  TypeInfo user{"actions.gadget_user",
                "Requires the Gadget named by 'gadget'",
                Stage::Act,
                {ParamSpec::String("gadget", "tool", "The gadget it requires")},
                [](const ComponentArgs& a) -> std::unique_ptr<Component> { return std::make_unique<GadgetUser>(a); }};
  registry.commit(PluginInfo{"gadgets", "1.0.0", "", "", "", {maker.name, user.name}}, nullptr, {maker, user});
}

Config gadget_config(const std::string& components, bool real_clock = false) {
  return parse_config(std::string("plugins:\n  search_paths: [") + SELFSIM_TEST_PLUGIN_DIR + "]\n" +
                          "scheduler: {rate_hz: 100, clock: " + (real_clock ? "real" : "sim") +
                          ", duration_s: " + (real_clock ? "0" : "0.05") + "}\ncomponents:\n" + components,
                      "gadgets.yaml");
}

std::vector<std::string> prepare_problems(Runtime& runtime) {
  try {
    runtime.prepare();
  } catch (const ValidationError& e) {
    return e.problems();
  }
  return {};
}

std::vector<Event> of_type(const EventLog& log, const std::string& type) {
  std::vector<Event> out;
  for (const auto& e : log.events()) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

}  // namespace

TEST(Services, ReadableTypeNamesAreDemangledWithoutTheSelfsimPrefix) {
  EXPECT_EQ(readable_type_name(typeid(Gadget)), "services_test::Gadget");
  EXPECT_EQ(readable_type_name(typeid(Services)), "Services");
  EXPECT_EQ(readable_type_name(typeid(int)), "int");
}

namespace {
// A service type two plugins could both have: "(anonymous namespace)::Secret" is one name.
struct Secret {};
}  // namespace

TEST(Services, ATypeInAnAnonymousNamespaceIsRefusedWhereverItIsShared) {
  Bus bus;
  Services services;
  selfsim::Setup setup(bus, services, "tool", "sensor.gadget_maker");
  const auto refused = [](const std::string& start) {
    return ::testing::ThrowsMessage<Error>(
        ::testing::AllOf(HasSubstr(start + " with the type (anonymous namespace)::Secret, which is declared in an "
                                           "anonymous namespace; declare it in a named namespace"),
                         HasSubstr("would be confused with each other")));
  };
  EXPECT_THAT([&] { setup.provide<Secret>(std::make_shared<Secret>(), "s"); },
              refused("component 'tool' (sensor.gadget_maker) provides the service 's'"));
  EXPECT_THAT([&] { (void)setup.require<Secret>(); },
              refused("component 'tool' (sensor.gadget_maker) requires the service"));
  EXPECT_THAT([&] { (void)setup.require_optional<Secret>(); },
              refused("component 'tool' (sensor.gadget_maker) requires the service"));
  EXPECT_THAT([&] { services.put<Secret>(std::make_shared<Secret>()); }, refused("a shared service"));
  EXPECT_THAT([&] { (void)services.get<Secret>(); }, refused("a shared cache is asked for"));
  EXPECT_TRUE(services.providers().empty());
  EXPECT_TRUE(services.requirements().empty());
  EXPECT_EQ(services.find<Secret>("s"), nullptr);
}

TEST(Services, ProvidersAndRequirementsAreRecordedLikeTheBusRecordsItsEndpoints) {
  Bus bus;
  Services services;
  selfsim::Setup maker(bus, services, "tool", "sensor.gadget_maker");
  maker.provide<Gadget>(std::make_shared<Gadget>(), "tool");
  selfsim::Setup user(bus, services, "arm", "actions.gadget_user");
  auto gadget = user.require<Gadget>("tool");
  auto widget = user.require_optional<Widget>();
  ASSERT_EQ(services.providers().size(), 1u);
  EXPECT_EQ(services.providers()[0].component, "tool");
  EXPECT_EQ(services.providers()[0].readable, "services_test::Gadget");
  ASSERT_EQ(services.requirements().size(), 2u);
  EXPECT_EQ(services.requirements()[0].component_type, "actions.gadget_user");
  EXPECT_TRUE(services.requirements()[1].optional);
  EXPECT_TRUE(services.requirement_errors().empty());
  EXPECT_EQ(gadget.get(), services.find<Gadget>("tool"));
  EXPECT_EQ(widget.get(), nullptr);  // optional: nobody provides it, and that is fine
}

TEST(Services, ASecondProviderOfTheSameServiceIsRefusedNamingTheFirst) {
  Bus bus;
  Services services;
  selfsim::Setup first(bus, services, "tool", "sensor.gadget_maker");
  first.provide<Gadget>(std::make_shared<Gadget>(), "tool");
  selfsim::Setup second(bus, services, "other", "sensor.gadget_maker");
  try {
    second.provide<Gadget>(std::make_shared<Gadget>(), "tool");
    FAIL() << "a second Gadget 'tool' was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "component 'other' (sensor.gadget_maker) provides the service services_test::Gadget 'tool', which "
                 "component 'tool' already provides");
  }
}

TEST(Services, ARequiredServiceNobodyProvidesIsNamedWhenAskedFor) {
  Bus bus;
  Services services;
  selfsim::Setup user(bus, services, "arm", "actions.gadget_user");
  auto gadget = user.require<Gadget>("tool");
  EXPECT_EQ(gadget.find(), nullptr);
  EXPECT_THROW((void)gadget.get(), Error);
  EXPECT_THAT(
      services.requirement_errors("arm"),
      ElementsAre("component 'arm' (actions.gadget_user) requires the service services_test::Gadget 'tool', "
                  "which no component of this config provides (a sensor.gadget_maker named 'tool' provides it)"));
  EXPECT_TRUE(services.requirement_errors("someone_else").empty());
}

TEST(RuntimeServices, ARequiredServiceWithNoProviderIsRefusedBeforeTheFirstTick) {
  EventLog log;
  Runtime runtime(gadget_config("  - {name: arm, type: actions.gadget_user}\n"), log);
  register_types(runtime.registry());
  EXPECT_THAT(prepare_problems(runtime),
              ElementsAre("gadgets.yaml:5:5: component 'arm' (actions.gadget_user) requires the service "
                          "services_test::Gadget 'tool', which no component of this config provides "
                          "(a sensor.gadget_maker named 'tool' provides it)"));
}

TEST(RuntimeServices, AProviderUnderAnotherNameIsSuggested) {
  EventLog log;
  Runtime runtime(gadget_config("  - {name: arm, type: actions.gadget_user, params: {gadget: tools}}\n"
                                "  - {name: tool, type: sensor.gadget_maker}\n"),
                  log);
  register_types(runtime.registry());
  const auto problems = prepare_problems(runtime);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("requires the service services_test::Gadget 'tools', which no component"));
  EXPECT_THAT(problems[0], HasSubstr("did you mean 'tool'?"));
}

TEST(RuntimeServices, TheProviderMayComeAfterTheComponentThatRequiresIt) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(gadget_config("  - {name: arm, type: actions.gadget_user}\n"
                                "  - {name: tool, type: sensor.gadget_maker}\n"),
                  log);
  register_types(runtime.registry());
  runtime.run();
  const auto seen = of_type(log, "gadget_seen");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].payload["value"], 42);
  EXPECT_EQ(seen[0].payload["same_in_tick"], true);
  EXPECT_EQ(seen[0].payload["widget"], false);  // the optional Widget: nobody provides it
  EXPECT_TRUE(of_type(log, "component_failed").empty());
}

TEST(RuntimeServices, AHotAddedComponentWithAMissingServiceIsRejected) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(gadget_config("  - {name: tool, type: sensor.gadget_maker}\n"), log);
  register_types(runtime.registry());
  runtime.prepare();
  ComponentConfig lost =
      parse_component("{name: lost, type: actions.gadget_user, params: {gadget: hammer}}", "control");
  try {
    runtime.hot_add(lost);
    FAIL() << "a component requiring a missing service was hot-added";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_THAT(e.problems()[0],
                HasSubstr("component 'lost' (actions.gadget_user) requires the service "
                          "services_test::Gadget 'hammer', which no component of this config provides"));
  }
  const auto rejected = of_type(log, "component_rejected");
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].payload["component"], "lost");
  EXPECT_THAT(rejected[0].payload["error"].get<std::string>(), HasSubstr("services_test::Gadget 'hammer'"));
  EXPECT_TRUE(runtime.services().requirement_errors().empty());  // the rejected one's requirement is gone

  // One whose service is there joins.
  runtime.hot_add(parse_component("{name: arm, type: actions.gadget_user, params: {gadget: tool}}", "control"));
  runtime.run();
  ASSERT_EQ(of_type(log, "gadget_seen").size(), 1u);
  EXPECT_EQ(of_type(log, "gadget_seen")[0].source, "arm");
}

TEST(RuntimeServices, AnAwaitedComponentWhosePluginArrivesWithAServiceMissingIsRejectedNotLeftWaiting) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(gadget_config("  - {name: tool, type: sensor.gadget_maker}\n"
                                "  - {name: late, type: sensor.fixture_needs_gadget, await_plugin: true, "
                                "params: {gadget: hammer}}\n",
                                true),
                  log);
  register_types(runtime.registry());
  runtime.prepare();  // the awaited component is not checked yet: its plugin is not here
  std::thread running([&] { runtime.run(); });
  runtime.hot_load("fixture_requires_service");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (runtime.scheduler().ticks() < 5 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  runtime.request_stop();
  running.join();
  const auto rejected = of_type(log, "component_rejected");
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].payload["component"], "late");
  EXPECT_THAT(rejected[0].payload["error"].get<std::string>(),
              HasSubstr("component 'late' (sensor.fixture_needs_gadget) requires the service fixture::Gadget "
                        "'hammer', which no component of this config provides"));
  for (const auto& e : of_type(log, "component_joined")) EXPECT_NE(e.payload["component"], "late");
  EXPECT_TRUE(of_type(log, "gadget_user_ticking").empty());
}
