// `selfsim bvh info FILE [--json]` and `selfsim bvh export SCENARIO OUT.bvh`.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::cli {

namespace {

namespace fs = std::filesystem;

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

// `bvh export SCENARIO OUT.bvh`: runs the scenario's person (sensor.virtual_human) in its
// world on the simulated clock until the scenario is over and writes the suit's readings.
static void add_export_command(CLI::App& bvh) {
  auto* cmd = bvh.add_subcommand("export", "Record the virtual human's suit playing a scenario into a BVH file");
  struct Options {
    std::string scenario;
    std::string out;
    double rate_hz = 100.0;
    std::uint64_t seed = 1;
    double max_s = 600.0;
    std::vector<std::string> plugin_paths;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("SCENARIO", options->scenario, "A scenario YAML (configs/scenarios/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("OUT", options->out, "The BVH file to write (centimetres, one frame per tick)")->required();
  cmd->add_option("--rate", options->rate_hz, "Frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--seed", options->seed, "The run's seed (the suit's noise, the person's variation)")
      ->capture_default_str();
  cmd->add_option("--max-seconds", options->max_s, "Stop after this long even if the scenario goes on")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--plugin-path", options->plugin_paths, "Also search DIR for plugins (repeatable)");
  cmd->callback([options] {
    try {
      const fs::path scenario = fs::absolute(options->scenario).lexically_normal();
      // Only what the export needs from the scenario's root: the virtual human reads
      // the whole of it (and reports its mistakes) when the run starts.
      std::string world;
      bool imitates = false;
      try {
        const YAML::Node root = YAML::LoadFile(scenario.string());
        if (root.IsMap() && root["world"] && root["world"].IsScalar()) {
          world = (scenario.parent_path() / root["world"].Scalar()).lexically_normal().string();
        }
        if (root.IsMap() && root["steps"] && root["steps"].IsSequence()) {
          for (const auto& step : root["steps"]) imitates = imitates || (step.IsMap() && step["imitate"]);
        }
      } catch (const YAML::Exception& e) {
        throw InputError(YamlReader(scenario.string()).at(e.mark), "malformed YAML: " + e.msg);
      }
      if (imitates) {
        throw Error(scenario.string() +
                    " imitates the robot, which `bvh export` does not run: record it in a config "
                    "with a robot instead (sensor.virtual_human's record_bvh parameter)");
      }
      const auto quoted = [](const std::string& text) { return nlohmann::json(text).dump(); };
      std::string text = "description: bvh export of " + quoted(scenario.filename().string()) + "\n";
      text += "seed: " + std::to_string(options->seed) + "\n";
      text +=
          world.empty() ? "plugins: {load: [virtual_human]}\n" : "plugins: {load: [virtual_world, virtual_human]}\n";
      text += "scheduler: {rate_hz: " + nlohmann::json(options->rate_hz).dump() +
              ", clock: sim, duration_s: " + nlohmann::json(options->max_s).dump() + "}\n";
      text += "components:\n";
      if (!world.empty()) {
        text += "  - {name: world, type: world.virtual, params: {file: " + quoted(world) + ", robot: false}}\n";
      }
      text += "  - {name: human, type: sensor.virtual_human, params: {scenario: " + quoted(scenario.string()) +
              ", world: " + quoted(world.empty() ? "" : "world") +
              ", stop_at_end: true, record_bvh: " + quoted(fs::absolute(options->out).string()) + "}}\n";
      EventLog events;
      events.keep_in_memory();
      RuntimeOptions runtime_options;
      runtime_options.extra_plugin_paths = options->plugin_paths;
      runtime_options.clock = ClockKind::Sim;
      Runtime runtime(parse_config(text, (scenario.parent_path() / "bvh-export.yaml").string()), events,
                      runtime_options);
      const std::uint64_t ticks = runtime.run();
      for (const auto& e : events.events()) {
        if (e.type == "component_failed") throw Error(e.payload.value("error", std::string("a component failed")));
      }
      const mocap::BvhClip clip = mocap::BvhClip::load(options->out);
      std::cout << "wrote " << options->out << ": " << clip.joints().size() << " joints, " << clip.frame_count()
                << " frames at " << clip.frame_rate() << " Hz (" << clip.duration() << " s, " << ticks << " ticks)\n";
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

void add_bvh_command(CLI::App& app) {
  auto* bvh = app.add_subcommand("bvh", "Inspect, and record, BVH motion-capture files");
  bvh->require_subcommand(1);
  auto* info = bvh->add_subcommand("info", "Joints, channels, frames, frame rate, duration and the root's path");
  struct Options {
    std::string file;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  info->add_option("FILE", options->file, "A .bvh file")->required();
  info->add_flag("--json", options->json, "Print JSON instead of text");
  info->callback([options] {
    mocap::BvhClip clip;
    try {
      clip = mocap::BvhClip::load(options->file);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      throw Exit{1};
    }
    const auto [lo, hi] = clip.root_path_bounds();
    if (options->json) {
      nlohmann::json joints = nlohmann::json::array();
      for (const auto& j : clip.joints()) {
        nlohmann::json channels = nlohmann::json::array();
        for (auto c : j.channels) channels.push_back(mocap::to_string(c));
        nlohmann::json joint{{"name", j.name},
                             {"parent", j.parent ? nlohmann::json(clip.joints()[*j.parent].name) : nlohmann::json()},
                             {"offset", vec(j.offset)},
                             {"channels", channels},
                             {"rotation_order", j.rotation_order()}};
        if (j.end_site) joint["end_site"] = vec(*j.end_site);
        joints.push_back(joint);
      }
      std::cout << nlohmann::json{{"file", options->file},
                                  {"joints", joints},
                                  {"channels", clip.channel_count()},
                                  {"frames", clip.frame_count()},
                                  {"frame_time_s", clip.frame_time()},
                                  {"frame_rate_hz", clip.frame_rate()},
                                  {"duration_s", clip.duration()},
                                  {"root_path_min", vec(lo)},
                                  {"root_path_max", vec(hi)}}
                       .dump(2)
                << "\n";
      return;
    }
    std::cout << options->file << ": " << clip.joints().size() << " joints, " << clip.channel_count() << " channels, "
              << clip.frame_count() << " frames at " << clip.frame_rate() << " Hz (" << clip.duration() << " s)\n";
    std::cout << "root path bounds: [" << lo.x() << ", " << lo.y() << ", " << lo.z() << "] .. [" << hi.x() << ", "
              << hi.y() << ", " << hi.z() << "] (file units)\n";
    for (const auto& j : clip.joints()) {
      int depth = 0;
      for (auto p = j.parent; p; p = clip.joints()[*p].parent) ++depth;
      std::cout << std::string(static_cast<std::size_t>(depth) * 2, ' ') << j.name << "  [";
      for (std::size_t k = 0; k < j.channels.size(); ++k)
        std::cout << (k ? " " : "") << mocap::to_string(j.channels[k]);
      std::cout << "]" << (j.end_site ? "  (end site)" : "") << "\n";
    }
  });
  add_export_command(*bvh);
}

}  // namespace selfsim::cli
