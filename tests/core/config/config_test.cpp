// The config loader and `validate`: every bad input gets a sentence with file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "selfsim/config/config.hpp"
#include "selfsim/runtime/runtime.hpp"

using ::testing::HasSubstr;
using namespace selfsim;

namespace {

// Writes `text` to a fresh file in the test's temp folder and returns its path.
std::string write_config(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "selfsim_config_tests";
  std::filesystem::create_directories(dir);
  auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The problems `validate` would print for a config, as one string.
std::string validate(const std::string& path) {
  try {
    EventLog log;
    RuntimeOptions options;
    options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
    Runtime runtime(load_config(path), log, options);
    runtime.prepare();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(seed: 3
plugins:
  load: [example]
scheduler: {rate_hz: 50, clock: sim, duration_s: 1}
components:
  - name: sine
    type: sensor.example_sine
    params: {hz: 2.0}
  - name: threshold
    type: percept.example_threshold
)";

}  // namespace

TEST(Config, ReadsAllSections) {
  Config c = parse_config(R"(seed: 11
description: a test
plugins:
  search_paths: [plugins, /abs/dir]
  load: [example, ./local/selfsim_x.so]
  watch: hot
scheduler: {rate_hz: 250, clock: real, duration_s: 2.5}
robot:
  model: robots/leo/leo.urdf
  package_paths: {leo: robots/leo}
components:
  - {name: a, type: sensor.example_sine, stage: perceive, params: {hz: 3}}
  - {type: percept.example_threshold, await_plugin: true}
)",
                          "/cfg/dir/run.yaml");
  EXPECT_EQ(c.seed, 11u);
  EXPECT_EQ(c.dir, "/cfg/dir");
  EXPECT_EQ(c.plugins.search_paths, (std::vector<std::string>{"/cfg/dir/plugins", "/abs/dir"}));
  ASSERT_EQ(c.plugins.load.size(), 2u);
  EXPECT_EQ(c.plugins.load[1].name, "/cfg/dir/local/selfsim_x.so");
  EXPECT_EQ(c.plugins.load[1].where.str(), "/cfg/dir/run.yaml:5:19");
  EXPECT_EQ(c.plugins.watch, "/cfg/dir/hot");
  EXPECT_DOUBLE_EQ(c.scheduler.rate_hz, 250.0);
  EXPECT_EQ(c.scheduler.clock, ClockKind::Real);
  EXPECT_DOUBLE_EQ(c.scheduler.duration_s, 2.5);
  EXPECT_EQ(c.robot.model_path, "/cfg/dir/robots/leo/leo.urdf");
  EXPECT_EQ(c.robot.package_paths.at("leo"), "/cfg/dir/robots/leo");
  ASSERT_EQ(c.components.size(), 2u);
  EXPECT_EQ(c.components[0].stage, Stage::Perceive);
  EXPECT_EQ(c.components[1].name, "percept.example_threshold");  // defaults to the type
  EXPECT_TRUE(c.components[1].await_plugin);
}

TEST(Config, NotYamlIsRefusedWithLocation) {
  auto path = write_config("broken.yaml", "components:\n  - name: [unclosed\n");
  try {
    (void)load_config(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":"));
    EXPECT_THAT(e.what(), HasSubstr("is not valid YAML"));
  }
}

TEST(Config, ScalarOrBinaryFileIsNotAConfig) {
  auto text = write_config("scalar.yaml", "just some words\n");
  EXPECT_THAT(validate(text), HasSubstr("is not a selfsim config"));
  auto binary = write_config("binary.yaml", std::string("\x7f"
                                                        "ELF\0\0\x01",
                                                        7));
  EXPECT_THAT(validate(binary), HasSubstr("is not a selfsim config: it is a binary file"));
  EXPECT_THAT(validate("/nonexistent/run.yaml"), HasSubstr("/nonexistent/run.yaml: config file does not exist"));
}

TEST(Config, UnknownTopLevelKeySuggestsNearest) {
  auto path = write_config("typo.yaml", "sheduler: {rate_hz: 10}\n");
  EXPECT_THAT(validate(path),
              HasSubstr(path + ":1:1: unknown key 'sheduler' in the config (did you mean 'scheduler'?)"));
}

TEST(Config, EveryMistakeOfTheFileIsReportedWithItsLocation) {
  // Two independent mistakes, in different sections: both come back, each where it is.
  try {
    (void)parse_config(
        "scheduler: {rate_hz: 10, clok: sim}\n"
        "components:\n"
        "  - {type: sensor.example_sine, stage: sens}\n",
        "two.yaml");
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_EQ(e.problems()[0], "two.yaml:1:26: unknown key 'clok' in 'scheduler' (did you mean 'clock'?)");
    EXPECT_EQ(e.problems()[1], "two.yaml:3:40: unknown stage 'sens' (did you mean 'sense'?)");
    EXPECT_EQ(std::string(e.what()), e.problems()[0] + "\n" + e.problems()[1]);
  }
}

TEST(Config, ADuplicateKeyIsAnErrorNamingWhereItFirstAppeared) {
  // yaml-cpp keeps both and a lookup finds the first: the second seed would be ignored.
  try {
    (void)parse_config(
        "seed: 1\n"
        "scheduler: {rate_hz: 10}\n"
        "seed: 2\n"
        "components:\n"
        "  - {type: sensor.example_sine, params: {hz: 1, hz: 2}}\n",
        "dup.yaml");
    FAIL() << "duplicate keys were accepted";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_EQ(e.problems()[0],
              "dup.yaml:3:1: duplicate key 'seed': it first appeared at dup.yaml:1:1; a mapping names each key once");
    EXPECT_EQ(e.problems()[1],
              "dup.yaml:5:49: duplicate key 'hz': it first appeared at dup.yaml:5:42; a mapping names each key once");
  }
  // A component added over the control interface too.
  try {
    (void)parse_component("{name: a, type: sensor.example_sine, name: b}", "control");
    FAIL() << "a duplicate key was accepted";
  } catch (const ValidationError& e) {
    EXPECT_THAT(e.problems(), ::testing::ElementsAre("control:1:38: duplicate key 'name': it first appeared at "
                                                     "control:1:2; a mapping names each key once"));
  }
}

TEST(Config, APackagePathThatIsNotAFolderIsAnError) {
  try {
    (void)parse_config(
        "robot:\n"
        "  package_paths:\n"
        "    leo: [robots, leo]\n"
        "    arm: {dir: robots}\n"
        "    none:\n"
        "    good: robots/good\n",
        "packages.yaml");
    FAIL() << "package paths that are not folders were accepted";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 3u) << e.what();
    EXPECT_EQ(e.problems()[0],
              "packages.yaml:3:10: package 'leo' in 'robot.package_paths' must be a folder (a string), not a list");
    EXPECT_EQ(e.problems()[1],
              "packages.yaml:4:10: package 'arm' in 'robot.package_paths' must be a folder (a string), not a "
              "mapping");
    EXPECT_EQ(e.problems()[2],
              "packages.yaml:5:5: package 'none' in 'robot.package_paths' must be a folder (a string), not empty");
  }
}

TEST(Config, BadSchedulerValuesAreNamed) {
  auto path = write_config("sched.yaml", "scheduler:\n  rate_hz: -5\n  clock: wall\n");
  std::string message = validate(path);
  EXPECT_THAT(message, HasSubstr(path + ":2:12: 'rate_hz' must be in (0, 10000], not -5"));
  EXPECT_THAT(message, HasSubstr(path + ":3:10: 'clock' must be 'sim' or 'real', not 'wall'"));
}

TEST(Validate, GoodConfigPasses) { EXPECT_EQ(validate(write_config("good.yaml", kGood)), ""); }

TEST(Validate, UnknownComponentTypeSuggestsNearest) {
  std::string text = kGood;
  text.replace(text.find("sensor.example_sine"), 19, "sensor.example_sin");
  auto path = write_config("unknown_type.yaml", text);
  EXPECT_THAT(validate(path), HasSubstr(path + ":7:11: component 'sine' has unknown type 'sensor.example_sin' "
                                               "(did you mean 'sensor.example_sine'?)"));
}

TEST(Validate, UnknownParameterKeyIsNamedWithLocation) {
  std::string text = kGood;
  text.replace(text.find("{hz: 2.0}"), 9, "{hertz: 2.0}");
  auto path = write_config("unknown_param.yaml", text);
  EXPECT_THAT(validate(path),
              HasSubstr(path + ":8:14: component 'sine' (sensor.example_sine) has no parameter 'hertz'"));
}

TEST(Validate, WrongParameterTypeIsNamedWithLocation) {
  std::string text = kGood;
  text.replace(text.find("{hz: 2.0}"), 9, "{hz: fast}");
  auto path = write_config("wrong_type.yaml", text);
  EXPECT_THAT(validate(path), HasSubstr(path + ":8:18: parameter 'hz' of component 'sine' (sensor.example_sine) "
                                               "must be a number, not the string 'fast'"));
}

TEST(Validate, OutOfRangeValueIsNamedWithItsRange) {
  std::string text = kGood;
  text.replace(text.find("{hz: 2.0}"), 9, "{hz: 5000}");
  auto path = write_config("range.yaml", text);
  EXPECT_THAT(validate(path), HasSubstr(path + ":8:18: parameter 'hz' of component 'sine' (sensor.example_sine) "
                                               "is 5000, outside its range [0, 1000]"));
}

TEST(Validate, ConsumedChannelWithoutProducerIsRefused) {
  std::string text = kGood;
  text.replace(text.find("{hz: 2.0}"), 9, "{channel: sine_wave}");
  auto path = write_config("wiring.yaml", text);
  std::string message = validate(path);
  EXPECT_THAT(message, HasSubstr("component 'threshold' consumes channel 'signal', but no component produces it"));
}

TEST(Validate, MissingPluginNamesTheFoldersSearched) {
  std::string text = kGood;
  text.replace(text.find("[example]"), 9, "[exampel]");
  auto path = write_config("missing_plugin.yaml", text);
  EXPECT_THAT(validate(path), HasSubstr(path + ":3:10: plugin 'exampel' not found: no selfsim_exampel.so in "));
}

TEST(Validate, DuplicateComponentNamesAreRefused) {
  auto path = write_config("dup.yaml", std::string(kGood) + "  - name: sine\n    type: sensor.example_sine\n");
  EXPECT_THAT(validate(path), HasSubstr("a second component is named 'sine'"));
}

TEST(Validate, ReportsEveryProblemAtOnce) {
  std::string text = kGood;
  text.replace(text.find("{hz: 2.0}"), 9, "{hz: -1, amplitude: x}");
  auto path = write_config("many.yaml", text);
  try {
    EventLog log;
    RuntimeOptions options;
    options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
    Runtime runtime(load_config(path), log, options);
    runtime.prepare();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.problems().size(), 2u) << e.what();
  }
}

TEST(Params, DefaultsFilledAndPathsResolved) {
  TypeInfo type{"sensor.t",
                "",
                std::nullopt,
                {ParamSpec::Double("a", 1.5, ""), ParamSpec::Path("file", "data/x.csv", ""),
                 ParamSpec::Vec3("p", Eigen::Vector3d(1, 2, 3), ""),
                 ParamSpec::String("mode", "fast", "").one_of({"fast", "slow"}), ParamSpec::Int("n", 0, "").required()},
                nullptr};
  ComponentConfig c = parse_component("{type: sensor.t, params: {n: 4, p: [0, 0.5, 1], mode: slow}}", "inline");
  Params params;
  auto problems = check_params(type, c, "/base", params);
  ASSERT_TRUE(problems.empty()) << problems[0];
  EXPECT_DOUBLE_EQ(params.get_double("a"), 1.5);
  EXPECT_EQ(params.get_string("file"), "/base/data/x.csv");
  EXPECT_EQ(params.get_vec3("p"), Eigen::Vector3d(0, 0.5, 1));
  EXPECT_EQ(params.get_string("mode"), "slow");
  EXPECT_EQ(params.get_int("n"), 4);

  ComponentConfig missing = parse_component("{type: sensor.t, params: {mode: medium}}", "inline");
  Params p2;
  problems = check_params(type, missing, "/base", p2);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_THAT(problems[0], HasSubstr("is 'medium', but must be one of fast|slow"));
  EXPECT_THAT(problems[1], HasSubstr("needs parameter 'n'"));
}

TEST(Params, AnOverriddenParameterIsCheckedAsIfTheConfigHadWrittenIt) {
  TypeInfo type{
      "sensor.t",
      "",
      std::nullopt,
      {ParamSpec::Path("file", "data/x.csv", ""), ParamSpec::String("mode", "fast", "").one_of({"fast", "slow"}),
       ParamSpec::Int("n", 0, "").required(), ParamSpec::StringList("zones", {}, "")},
      nullptr};
  ComponentConfig c = parse_component("{type: sensor.t, params: {n: 4, mode: slow}}", "inline");
  override_param(c, "n", 7);
  override_param(c, "file", "other.csv");
  override_param(c, "zones", nlohmann::json::array({"torso"}));
  Params params;
  auto problems = check_params(type, c, "/base", params);
  ASSERT_TRUE(problems.empty()) << problems[0];
  EXPECT_EQ(params.get_int("n"), 7) << "replaced, not added";
  EXPECT_EQ(params.get_string("mode"), "slow") << "the others as written";
  EXPECT_EQ(params.get_string("file"), "/base/other.csv");
  EXPECT_EQ(params.get_string_list("zones"), std::vector<std::string>{"torso"});
  override_param(c, "mode", "medium");
  Params wrong;
  problems = check_params(type, c, "/base", wrong);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("is 'medium', but must be one of fast|slow"));
}

TEST(Config, ATimelineIsReadInOrderOfItsTimes) {
  Config c = parse_config(std::string(kGood) +
                              "timeline:\n"
                              "  - {at_s: 0.8, add: [{name: late, type: sensor.example_sine}]}\n"
                              "  - {at_s: 0.2, load: [example, ./x/selfsim_y.so]}\n",
                          "/cfg/timeline.yaml");
  ASSERT_EQ(c.timeline.size(), 2u);
  EXPECT_DOUBLE_EQ(c.timeline[0].at_s, 0.2);
  ASSERT_EQ(c.timeline[0].load.size(), 2u);
  EXPECT_EQ(c.timeline[0].load[0].name, "example");
  EXPECT_EQ(c.timeline[0].load[1].name, "/cfg/x/selfsim_y.so");
  EXPECT_DOUBLE_EQ(c.timeline[1].at_s, 0.8);
  ASSERT_EQ(c.timeline[1].add.size(), 1u);
  EXPECT_EQ(c.timeline[1].add[0].name, "late");
}

TEST(Config, TimelineMistakesAreReportedWhereTheyAre) {
  try {
    (void)parse_config(std::string(kGood) +
                           "timeline:\n"
                           "  - {at_s: 5, load: [example]}\n"
                           "  - {load: [example]}\n"
                           "  - {at_s: 0.5}\n"
                           "  - {at_s: 0.5, add: [{name: sine, type: sensor.example_sine}]}\n"
                           "  - {at: 0.5, load: [example]}\n",
                       "t.yaml");
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 6u) << e.what();
    EXPECT_THAT(e.problems()[0], HasSubstr("t.yaml:12:12: 'at_s' (5 s) is not before the end of the run"));
    EXPECT_THAT(e.problems()[1], HasSubstr("t.yaml:13:5: a timeline entry needs 'at_s'"));
    EXPECT_THAT(e.problems()[2], HasSubstr("t.yaml:14:5: a timeline entry must 'load' a plugin or 'add' a component"));
    EXPECT_THAT(e.problems()[3], HasSubstr("t.yaml:15:23: a second component is named 'sine'"));
    EXPECT_THAT(e.problems()[4], HasSubstr("t.yaml:16:6: unknown key 'at' in a timeline entry (did you mean 'at_s'?)"));
    EXPECT_THAT(e.problems()[5], HasSubstr("t.yaml:16:5: a timeline entry needs 'at_s'"));
  }
}
