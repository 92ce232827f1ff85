// `selfsim motor-server`: the reference motor controller for actuator.udp_motor (the UDP
// joint-command protocol of docs/motor_protocol.md). It accepts commands only from the
// sender of an authenticated session (--key FILE, the link key the driver shares), validates
// and applies them, answers with joint state, holds position when commands stop, and on
// SIGINT, SIGTERM or --duration prints its counters and writes them as JSON.
// `--new-key FILE` writes a fresh link key (mode 0600) and exits.
#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "selfsim/motor_system/motor_server.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/robot/resource.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {

namespace {

std::atomic<bool> g_stop_server{false};

extern "C" void on_server_stop_signal(int) { g_stop_server.store(true); }

// Installs the SIGINT/SIGTERM handlers while the server runs. No SA_RESTART, so a signal
// also wakes the server's poll().
class ServerStopSignals {
 public:
  ServerStopSignals() {
    g_stop_server.store(false);
    struct sigaction action {};
    action.sa_handler = on_server_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~ServerStopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  ServerStopSignals(const ServerStopSignals&) = delete;
  ServerStopSignals& operator=(const ServerStopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

struct Options {
  int port = 9750;
  std::string bind = "127.0.0.1";
  std::string robot;
  std::vector<std::string> package_paths;
  std::size_t dof = 0;
  double hold_after = 0.5;
  std::string stats_json;
  std::string applied_log;
  double duration = 0.0;
  std::string start_pose;  // POSEGRAPH[:POSE]
  std::string key;
  std::string new_key;
  bool no_limits = false;
};

// The joints of a pose graph's pose ("FILE.yaml" for its rest pose, "FILE.yaml:NAME").
std::vector<double> start_positions(const std::string& spec, const robot::RobotModel& model) {
  std::string file = spec, pose;
  if (const auto colon = spec.rfind(':');
      colon != std::string::npos && colon + 1 < spec.size() && spec.find('/', colon) == std::string::npos) {
    file = spec.substr(0, colon);
    pose = spec.substr(colon + 1);
  }
  const motor_system::PoseGraph graph = motor_system::PoseGraph::load(file, model);
  std::size_t index = graph.rest();
  if (!pose.empty()) {
    const auto found = graph.find_pose(pose);
    if (!found || graph.poses()[*found].blended()) {
      throw Error("--start-pose: " + file + " has no fixed pose '" + pose + "'");
    }
    index = *found;
  }
  const Eigen::VectorXd& q = graph.poses()[index].configuration;
  return {q.data(), q.data() + q.size()};
}

void write_new_key(const std::string& path) {
  motor_system::udp::write_new_key_file(path);
  std::cout << "selfsim motor-server: wrote a new link key to " << path
            << " (mode 0600); give the same file to the server (--key) and to actuator.udp_motor (key)" << std::endl;
}

void run_server(const Options& options) {
  if (!options.new_key.empty()) {
    write_new_key(options.new_key);
    return;
  }
  motor_system::MotorServerOptions server_options;
  server_options.bind_address = options.bind;
  server_options.port = static_cast<std::uint16_t>(options.port);
  server_options.joints = options.dof;
  server_options.hold_after_s = options.hold_after;
  if (!options.robot.empty()) {
    robot::LoadOptions load;
    for (const auto& entry : options.package_paths) robot::add_package_path(load.package_paths, entry);
    server_options.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::load(options.robot, load));
    if (!options.start_pose.empty())
      server_options.initial_positions = start_positions(options.start_pose, *server_options.model);
  } else if (!options.start_pose.empty()) {
    std::cerr << "selfsim motor-server: --start-pose needs the robot (--robot URDF)\n";
    throw Exit{1};
  } else if (options.dof == 0) {
    std::cerr << "selfsim motor-server: give the robot (--robot URDF) or the number of joints (--dof N)\n";
    throw Exit{1};
  } else if (!options.no_limits) {
    std::cerr << "selfsim motor-server: without --robot URDF it knows no joint limits and would apply any position at "
                 "any speed; give --robot URDF, or --no-limits to run without them\n";
    throw Exit{1};
  }
  server_options.no_limits = options.no_limits;
  if (options.key.empty()) {
    std::cerr << "selfsim motor-server: give the link key (--key FILE), the file actuator.udp_motor's `key` names; "
                 "make one with --new-key FILE\n";
    throw Exit{1};
  }
  server_options.key = motor_system::udp::Key::load(options.key);

  std::ofstream applied_log;
  if (!options.applied_log.empty()) {
    applied_log.open(options.applied_log);
    if (!applied_log) {
      std::cerr << "selfsim motor-server: cannot write the applied log " << options.applied_log << "\n";
      throw Exit{1};
    }
    server_options.on_applied = [&applied_log](std::uint64_t sequence, const std::vector<double>&) {
      applied_log << sequence << '\n';
    };
  }

  motor_system::MotorServer server(std::move(server_options));
  {
    // The handlers go in before the start line: whoever reads it may stop the server at once.
    ServerStopSignals signals;
    std::cout << "selfsim motor-server: listening on udp " << server.bind_address() << ":" << server.port() << " for "
              << server.joints() << " joints"
              << (options.robot.empty() ? " (no joint limits: --no-limits)"
                                        : " (" + options.robot + ", joint limits checked)")
              << ", holding after " << server.hold_after_s() << " s without commands, link key " << options.key
              << std::endl;
    server.serve(g_stop_server, options.duration);
  }

  const motor_system::MotorServerStats stats = server.stats();
  applied_log.flush();
  std::cout << "selfsim motor-server: stopped; " << stats.summary() << std::endl;
  if (!options.stats_json.empty()) {
    nlohmann::json json = stats.to_json();
    json["port"] = server.port();
    json["joints"] = server.joints();
    json["positions"] = server.positions();
    std::ofstream out(options.stats_json);
    out << json.dump(2) << "\n";
    if (!out) {
      std::cerr << "selfsim motor-server: cannot write the statistics to " << options.stats_json << "\n";
      throw Exit{1};
    }
  }
}

}  // namespace

void add_motor_server_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "motor-server",
      "A reference motor controller for actuator.udp_motor: applies UDP joint commands and sends joint state back");
  auto options = std::make_shared<Options>();
  cmd->add_option("--port", options->port, "UDP port to listen on (0: any free port, printed at start)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", options->bind, "IPv4 address to listen on")->capture_default_str();
  auto* robot =
      cmd->add_option("--robot", options->robot, "The robot's URDF: joint count, position and velocity limits")
          ->check(CLI::ExistingFile);
  cmd->add_option("--package-path", options->package_paths,
                  "Where the URDF's package://NAME/... resolves: NAME=DIR (repeatable)")
      ->type_name("NAME=DIR");
  cmd->add_option("--dof", options->dof, "Number of joints (without --robot; with it, must match)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}));
  cmd->add_option("--hold-after", options->hold_after, "Seconds without a command before it holds position")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--stats-json", options->stats_json, "Write the counters here as JSON when it stops");
  cmd->add_option("--applied-log", options->applied_log, "Write each applied command's sequence number here");
  cmd->add_option("--start-pose", options->start_pose,
                  "Start at a pose of a pose graph instead of the neutral configuration: POSEGRAPH.yaml (its rest "
                  "pose) or POSEGRAPH.yaml:POSE")
      ->type_name("FILE[:POSE]");
  auto* key = cmd->add_option("--key", options->key,
                              "The link key file it shares with actuator.udp_motor (its `key`): only a driver that "
                              "has it can open a session")
                  ->type_name("FILE");
  cmd->add_option("--new-key", options->new_key,
                  "Write a fresh random link key to FILE (mode 0600; never overwrites) and exit")
      ->type_name("FILE")
      ->excludes(key);
  cmd->add_flag("--no-limits", options->no_limits,
                "Run without --robot, so without joint position or velocity limits (any command is applied)")
      ->excludes(robot);
  cmd->add_option("--duration", options->duration, "Stop after this many seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([options] {
    try {
      run_server(*options);
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      std::cerr << "selfsim motor-server: " << e.what() << "\n";
      throw Exit{1};
    }
  });
}

}  // namespace selfsim::cli
