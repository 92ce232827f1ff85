// actions.yaml: the buttons domain written in YAML behaves like the C++ actions.buttons
// (the same scenarios run against both give the same motions, messages and worlds), and
// mistakes in a YAML library are refused with their path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include <functional>

#include "../harness.hpp"

namespace selfsim::actions_test {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kButtonsYaml = std::string(SELFSIM_SOURCE_DIR) + "/actions/yaml/examples/buttons.yaml";

// Loads the buttons domain one way or the other into `h`.
using Loader = std::function<void(LibraryHarness&)>;
const Loader kCpp = [](LibraryHarness& h) { h.add("actions_buttons", "actions.buttons"); };
const Loader kYaml = [](LibraryHarness& h) {
  h.add("actions_yaml", "actions.yaml", {{"file", ParamValue{kButtonsYaml}}});
};

void table(TestWorld& world) {
  world.add_button("blue", {0.3, 0.0, 0.0});
  world.add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, true);
  world.add_button("green", {0.3, 0.3, 0.0});
}

// Every scenario, as text: activation messages, motions and the final world.
std::string transcript(const Loader& load) {
  struct Scenario {
    const char* condition;
    const char* target;
    std::function<void(TestWorld&)> setup;
  };
  const std::vector<Scenario> scenarios = {
      {"button_on", "blue", nullptr},
      {"button_on", "green", nullptr},
      {"button_unlocked", "blue", nullptr},
      {"button_on", "red_lock", nullptr},
      {"button_on", "nowhere", nullptr},
      {"button_on", "blue", [](TestWorld& w) { w.reject("push", "red_lock", "guard rejected: elbow"); }},
      {"button_on", "blue", [](TestWorld& w) { w.reject("push", "blue", "guard rejected: wrist"); }},
      {"button_on", "blue", [](TestWorld& w) { w.object("blue").properties["lit"] = Value{true}; }},
  };
  std::string out;
  for (const auto& s : scenarios) {
    LibraryHarness h;
    load(h);
    table(*h.world);
    if (s.setup) s.setup(*h.world);
    const auto& report = h.run(s.condition, {{"target", Value{ObjectRef{s.target}}}});
    out += report.message + "\n";
    for (const auto& m : h.world->motion_log()) out += "  " + m + "\n";
    out += h.world->state_text();
  }
  return out;
}

TEST(YamlLibrary, TheButtonsDomainInYamlBehavesLikeTheCppOne) {
  const std::string cpp = transcript(kCpp);
  const std::string yaml = transcript(kYaml);
  EXPECT_EQ(cpp, yaml);
  EXPECT_THAT(cpp, HasSubstr("button_on(blue) achieved\n  push red_lock\n  push blue\n"));
  EXPECT_THAT(cpp, HasSubstr("push_button: cannot finish: red_lock is a lock, not a button"));
}

TEST(YamlLibrary, JoinsTheMotionRegistryWithItsContextGenerators) {
  LibraryHarness h;
  kYaml(h);
  EXPECT_THAT(h.repertoire().library_names(), ElementsAre("buttons_yaml"));
  std::vector<std::string> pushers;
  for (const auto& s : h.repertoire().segments_performing("push")) pushers.push_back(s->name());
  EXPECT_THAT(pushers, ElementsAre("push_button", "unlock_button"));
  table(*h.world);
  h.world->set_agent(sa::Agent::Human, sa::AgentState{{0.8, 0, 0}, {0.3, 0.11, 0.03}, std::nullopt, 0.8});
  EXPECT_EQ(h.repertoire()
                .segment("unlock_button")
                ->context_generator()
                ->generate(*h.world, sa::Agent::Human)
                ->parameters.at(0)
                .second,
            Value{ObjectRef{"red_lock"}});
}

TEST(YamlLibrary, AnInlineLibraryWithPreconditionBindingsAndPredicates) {
  LibraryHarness h;
  h.add("actions_yaml", "actions.yaml", {{"library", ParamValue{nlohmann::json::parse(R"({
          "library": "doors_inline",
          "conditions": {
            "door_open": {"parameters": ["target"], "met": {"object": "target", "property": "open"}},
            "holding_key": {"parameters": ["target"], "met": {"all": [{"object": "target", "class": "key"},
                                                                    {"object": "target", "property": "held"}]}}
          },
          "segments": {
            "open_door": {"goal": "door_open", "motion": "open", "target_class": "door",
                          "requires": {"not": {"object": "target", "lacks": "key_of"}},
                          "preconditions": [{"condition": "holding_key",
                                             "with": {"target": {"from": "target", "relation": "key_of"}}}]},
            "pick_up_key": {"goal": "holding_key", "motion": "pick_up", "target_class": "key"}
          }})")}}});
  h.world->add_door("door_1", "key_1", {1, 0, 0}, false);
  h.world->add_key("key_1", {0.4, 0, 0});
  const auto& report = h.run("door_open", {{"target", Value{ObjectRef{"door_1"}}}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("pick_up key_1", "open door_1"));
}

TEST(YamlLibrary, MistakesAreRefusedWithTheirPath) {
  auto error_of = [](nlohmann::json library) {
    LibraryHarness h;
    try {
      h.add("actions_yaml", "actions.yaml", {{"library", ParamValue{std::move(library)}}});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of(nlohmann::json::parse(R"({"segments": {"push_button": {"motoin": "push"}}})")),
              HasSubstr("library.segments.push_button.motoin: unknown key 'motoin'"));
  EXPECT_THAT(error_of(nlohmann::json::parse(R"({"conditions": {"lit": {"parameters": ["target"]}}})")),
              HasSubstr("library.conditions.lit: a condition needs 'met'"));
  EXPECT_THAT(error_of(nlohmann::json::parse(R"({"conditions": {"lit": {"met": {"any": [{"property": "lit"}]}}}})")),
              HasSubstr("library.conditions.lit.met.any[0]: a predicate needs 'object'"));
  EXPECT_THAT(error_of(nlohmann::json::parse(R"({"library": "a", "segments": {"s": {"motion": "m", "goal": "g",
      "preconditions": [{"condition": "c", "with": {"k": {"value": {"x": 1}}}}]}}})")),
              HasSubstr("library.segments.s.preconditions[0].with.k.value"));
}

TEST(YamlLibrary, MistakesInAFileNameItsLineAndColumn) {
  const auto dir = std::filesystem::temp_directory_path() / ("selfsim_actions_yaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto error_of = [&](const std::string& text) {
    const auto file = dir / "library.yaml";
    std::ofstream(file) << text;
    LibraryHarness h;
    try {
      h.add("actions_yaml", "actions.yaml", {{"file", ParamValue{file.string()}}});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string file = (dir / "library.yaml").string();
  EXPECT_THAT(error_of("conditions:\n  lit:\n    parameters: [target]\n    met: {object: target, property: lit}\n"
                       "segments:\n  push:\n    goal: lit\n    motoin: push\n"),
              HasSubstr(file + ":8:5: unknown key 'motoin' in segment 'push' (did you mean 'motion'?)"));
  EXPECT_THAT(
      error_of("conditions:\n  lit:\n    met:\n      any:\n        - {object: target}\n        - {property: lit}\n"),
      AllOf(HasSubstr(file + ":6:11: a predicate needs 'object'"), HasSubstr("(at conditions.lit.met.any[1])")));
  EXPECT_THAT(error_of("conditions: {lit: [\n"), HasSubstr(file + ":2:1: malformed YAML"));
  // Two independent mistakes, in a condition and in a segment: both, one a line.
  EXPECT_THAT(error_of("conditions:\n  lit:\n    met: {object: target, property: lit, equals: [1, 2]}\n"
                       "segments:\n  push:\n    goal: lit\n    motion: push\n    timeout_ticks: soon\n"),
              HasSubstr(file +
                        ":3:50: [1,2] is not a context value (a bool, number, string, \"@object\" or [x, y, z]) "
                        "(at conditions.lit.met.equals)\n" +
                        file + ":8:20: expected a number, found \"soon\" (at segments.push.timeout_ticks)"));
  std::filesystem::remove_all(dir);
}

TEST(YamlLibrary, AnInlineLibraryReportsEveryMistakeWithItsPath) {
  LibraryHarness h;
  try {
    const auto library = nlohmann::json::parse(
        R"({"conditions": {"lit": {"parameters": ["target"]}}, "segments": {"s": {"motoin": "m"}}})");
    h.add("actions_yaml", "actions.yaml", {{"library", ParamValue{library}}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("library.conditions.lit: a condition needs 'met' (its evaluator)\ncomponent '"));
    EXPECT_THAT(what,
                HasSubstr("library.segments.s.motoin: unknown key 'motoin' in segment 's' (did you mean 'motion'?)"));
  }
}

}  // namespace
}  // namespace selfsim::actions_test
