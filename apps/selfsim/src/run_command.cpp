#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "selfsim/control/control_server.hpp"
#include "selfsim/log.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::cli {

namespace {

std::atomic<Runtime*> g_running{nullptr};  // the one runtime a signal stops

extern "C" void on_stop_signal(int) {
  if (Runtime* r = g_running.load()) r->request_stop();
}

// Installs the SIGINT/SIGTERM handlers for the lifetime of a run.
class StopSignals {
 public:
  explicit StopSignals(Runtime& runtime) {
    g_running.store(&runtime);
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_running.store(nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Points `param` of every infer.help component at `path` (made absolute: the config's
// folder is not where the user typed it). A config without one is told so.
void draw_inference(Config& config, const std::string& param, const std::string& path, const std::string& option) {
  if (path.empty()) return;
  bool found = false;
  for (auto& c : config.components) {
    if (c.type != "infer.help") continue;
    override_param(c, param, std::filesystem::absolute(path).string());
    found = true;
  }
  if (!found)
    throw Error(option + ": the config has no infer.help component to draw (configs/button_demo.yaml has one)");
}

}  // namespace

int print_problems(const std::exception& e) {
  if (const auto* v = dynamic_cast<const ValidationError*>(&e)) {
    for (const auto& p : v->problems()) std::cerr << p << "\n";
    std::cerr << v->problems().size() << (v->problems().size() == 1 ? " problem" : " problems") << " found\n";
  } else {
    std::cerr << e.what() << "\n";
  }
  return 1;
}

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run a configuration: load its plugins and tick its components");
  struct Options {
    std::string config;
    std::string events;
    bool stats = false;
    bool quiet = false;
    std::optional<std::uint64_t> seed;
    std::optional<double> duration;
    std::string clock;
    std::vector<std::string> plugin_paths;
    std::string control;
    std::string pictures, video;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("CONFIG", options->config, "The YAML configuration")->required();
  cmd->add_option("--events", options->events, "Write every event as one JSON object per line to FILE");
  cmd->add_flag("--stats", options->stats, "Print per-component tick timing at the end");
  cmd->add_flag("-q,--quiet", options->quiet, "Do not print the event transcript");
  cmd->add_option("--seed", options->seed, "Override the config's seed");
  cmd->add_option("--duration", options->duration, "Override the run's duration in seconds (0: until stopped)");
  cmd->add_option("--clock", options->clock, "Override the clock: sim or real")->check(CLI::IsMember({"sim", "real"}));
  cmd->add_option("--plugin-path", options->plugin_paths, "Also search DIR for plugins (repeatable)");
  cmd->add_option("--control", options->control,
                  "Accept control commands (load, add, status, stop) on a Unix socket PATH, or '-' for stdin");
  cmd->add_option("--pictures", options->pictures,
                  "Draw each trial of the config's infer.help into DIR (its `pictures` parameter)");
  cmd->add_option("--video", options->video, "Write a video of the config's infer.help over the run to FILE (.avi)");
  cmd->callback([options] {
    try {
      EventLog events;
      if (!options->events.empty()) events.write_jsonl(options->events);
      if (!options->quiet) events.write_transcript(std::cout);
      RuntimeOptions runtime_options;
      runtime_options.extra_plugin_paths = options->plugin_paths;
      runtime_options.seed = options->seed;
      runtime_options.duration_s = options->duration;
      if (!options->clock.empty()) runtime_options.clock = options->clock == "real" ? ClockKind::Real : ClockKind::Sim;
      Config config = load_config(options->config);
      draw_inference(config, "pictures", options->pictures, "--pictures");
      draw_inference(config, "video", options->video, "--video");
      Runtime runtime(std::move(config), events, runtime_options);
      runtime.prepare();
      StopSignals signals(runtime);
      std::unique_ptr<ControlServer> control;
      if (!options->control.empty()) {
        control = std::make_unique<ControlServer>(runtime);
        if (options->control == "-") {
          control->read_stdin();
        } else {
          control->listen(options->control);
        }
      }
      const std::uint64_t ticks = runtime.run();
      events.flush();
      if (options->stats) std::cout << runtime.scheduler().stats_table() << std::flush;
      log().info("ran {} ticks ({:.3f} s of {} time)", ticks, static_cast<double>(ticks) * runtime.scheduler().dt(),
                 runtime.config().scheduler.clock == ClockKind::Real ? "real" : "simulated");
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
