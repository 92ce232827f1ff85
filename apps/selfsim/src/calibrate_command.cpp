// `selfsim calibrate CONFIG --zone ZONE`: runs a config's motor babbling for one zone on
// the simulated clock (the person imitating, the robot babbling through the guard), with
// a progress bar, and prints how well the learned map predicts the zone's held-out poses
// against the linear baseline.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::cli {

namespace {

constexpr const char* kBabblingType = "actions.motor_babbling";

std::string number(double v, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

// One line, redrawn in place on a terminal; a line per step otherwise.
class ProgressBar {
 public:
  ProgressBar() : terminal_(isatty(STDERR_FILENO) != 0) {}
  void show(std::size_t step, std::size_t of, const std::string& what, double t) {
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = of == 0 ? 0 : kWidth * (step - 1) / of;
    std::string bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
    std::string line =
        bar + std::to_string(step) + "/" + std::to_string(of) + "  " + what + "  (t = " + number(t, 1) + " s)";
    if (terminal_) {
      std::cerr << "\r\033[K" << line << std::flush;
      open_ = true;
    } else {
      std::cerr << line << "\n";
    }
  }
  void note(const std::string& line) {
    close();
    std::cerr << line << "\n";
  }
  void close() {
    if (open_) std::cerr << "\n";
    open_ = false;
  }

 private:
  bool terminal_;
  bool open_ = false;
};

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate", "Babble one zone while the person imitates, learn its body map and score it on held-out poses");
  struct Options {
    std::string config, zone, out, mapper;
    std::optional<std::int64_t> poses;
    std::optional<std::uint64_t> seed;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("CONFIG", o->config, "A config with an actions.motor_babbling component (configs/calibration.yaml)")
      ->required();
  cmd->add_option("--zone", o->zone, "The zone to babble (right_arm, left_arm, torso...)")->required();
  cmd->add_option("--poses", o->poses, "Babble this many basis poses, drawn at random (default: the whole set)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--out", o->out, "Save the learned map to FILE (default: the component's 'out')");
  cmd->add_option("--mapper", o->mapper, "The mapper to fit: linear, rbf or rbf_residual (default: the config's)")
      ->check(CLI::IsMember({"linear", "rbf", "rbf_residual"}));
  cmd->add_option("--seed", o->seed, "Override the config's seed (another person, suit and pose order)");
  cmd->add_flag("--json", o->json, "Print one JSON object instead of text");
  cmd->callback([o] {
    try {
      Config config = load_config(o->config);
      ComponentConfig* babbling = nullptr;
      for (auto& c : config.components) {
        if (c.type == kBabblingType) babbling = &c;
      }
      if (babbling == nullptr) {
        throw Error(o->config + " has no " + kBabblingType +
                    " component: calibrate runs one (configs/calibration.yaml is an example)");
      }
      override_param(*babbling, "zones", nlohmann::json::array({o->zone}));
      override_param(*babbling, "held_out", true);
      override_param(*babbling, "stop_at_end", true);
      if (o->poses) override_param(*babbling, "poses", *o->poses);
      if (!o->mapper.empty()) override_param(*babbling, "mapper", o->mapper);
      if (!o->out.empty()) {
        override_param(*babbling, "out", std::filesystem::absolute(o->out).string());
      }

      EventLog events;
      ProgressBar progress;
      std::optional<nlohmann::json> result;
      std::string failure;
      double last_t = 0.0;
      events.add_listener([&](const Event& e) {
        last_t = e.t;
        if (e.type == "babbling_pose") {
          progress.show(e.payload.value("step", std::size_t{0}), e.payload.value("of", std::size_t{0}),
                        e.payload.value("zone", "") + ": " + e.payload.value("motion", ""), e.t);
        } else if (e.type == "babbling_sample_dropped") {
          progress.note("dropped a sample of " + e.payload.value("motion", "") + ": " + e.payload.value("reason", "") +
                        (e.payload.value("retry", false) ? " (trying it again later)" : ""));
        } else if (e.type == "babbling_motion_failed") {
          progress.note(e.payload.value("motion", "") + " failed: " + e.payload.value("reason", ""));
        } else if (e.type == "calibration_result") {
          result = e.payload;
        } else if (e.type == "calibration_failed") {
          failure = e.payload.value("problem", "");
        }
      });
      RuntimeOptions options;
      options.seed = o->seed;
      options.clock = ClockKind::Sim;
      Runtime runtime(std::move(config), events, options);
      runtime.prepare();
      runtime.run();
      events.flush();
      progress.close();
      if (!result) {
        throw Error(failure.empty() ? "the babbling of zone '" + o->zone + "' did not finish within the run (" +
                                          number(last_t, 1) + " s of simulated time): raise the config's duration_s"
                                    : "zone '" + o->zone + "' could not be mapped: " + failure);
      }
      const nlohmann::json& r = *result;
      if (o->json) {
        nlohmann::json out{{"zone", r["zone"]},
                           {"mapper", r["mapper"]},
                           {"poses", r["poses"]},
                           {"held_out", r["held_out"]},
                           {"rms_deg", r.value("rms_deg", 0.0)},
                           {"ee_cm", r.value("ee_cm", 0.0)},
                           {"linear_rms_deg", r.value("linear_rms_deg", 0.0)},
                           {"linear_ee_cm", r.value("linear_ee_cm", 0.0)},
                           {"dropped", r["dropped"]},
                           {"failed", r["failed"]},
                           {"simulated_s", last_t}};
        if (r.contains("file")) out["file"] = r["file"];
        std::cout << out.dump() << "\n";
        return;
      }
      std::cout << "zone " << r["zone"].get<std::string>() << ": " << r["poses"] << " babbled poses, " << r["held_out"]
                << " held out, " << number(last_t / 60.0, 1) << " simulated minutes";
      if (r["dropped"].get<int>() > 0 || r["failed"].get<int>() > 0) {
        std::cout << " (" << r["dropped"] << " samples dropped, " << r["failed"] << " motions failed)";
      }
      std::cout << "\n";
      std::cout << "  " << r["mapper"].get<std::string>() << ": " << number(r.value("rms_deg", 0.0), 2) << " deg RMS, "
                << number(r.value("ee_cm", 0.0), 2) << " cm at the effector\n";
      std::cout << "  linear: " << number(r.value("linear_rms_deg", 0.0), 2) << " deg RMS, "
                << number(r.value("linear_ee_cm", 0.0), 2) << " cm at the effector\n";
      if (r.contains("file")) std::cout << "  saved " << r["file"].get<std::string>() << "\n";
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
