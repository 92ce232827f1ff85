// MotorServer: the reference motor controller of the UDP joint-command protocol
// (udp_protocol.hpp). `selfsim motor-server` runs one; tests and benchmarks run it in
// process.
//
// For each datagram it receives: decode it (a refused one is counted by reason and gets
// no answer); answer a hello or a heartbeat with a state packet; check a command (joint
// count, and the model's position limits when it has a model), apply it only if its
// sequence is newer than the last applied one (an older one is counted as stale, an equal
// one as a duplicate, and dropped; a jump counts the skipped numbers as gaps), and answer
// it with a state packet carrying the current positions. When no command has been applied
// for `hold_after_s` it holds position (velocities zero, the holding flag in its states).
//
// Threading: poll()/serve() run on one thread (or start() runs them on its own);
// stats() and positions() may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "selfsim/robot/robot_model.hpp"

struct sockaddr_in;

namespace selfsim::motor_system {

struct MotorServerOptions {
  std::string bind_address = "127.0.0.1";          // IPv4
  std::uint16_t port = 9750;                       // 0: any free port (port() says which)
  std::size_t joints = 0;                          // the joint count when there is no model
  std::shared_ptr<const robot::RobotModel> model;  // joint count and position limits, if given
  std::vector<double> initial_positions;           // empty: the model's neutral configuration, or zeros
  double hold_after_s = 0.5;
  // Called on the serving thread with each applied command's sequence and positions.
  std::function<void(std::uint64_t sequence, const std::vector<double>& positions)> on_applied;
};

// What the server counted since it started.
struct MotorServerStats {
  std::uint64_t received = 0;    // datagrams
  std::uint64_t applied = 0;     // commands applied
  std::uint64_t stale = 0;       // commands older than the last applied one (dropped)
  std::uint64_t duplicates = 0;  // commands equal to the last applied one (dropped)
  std::uint64_t gaps = 0;        // sequence numbers the applied commands skipped
  std::uint64_t hellos = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t states_sent = 0;
  std::uint64_t holds = 0;  // times it began holding
  std::uint64_t last_applied_sequence = 0;
  bool holding = true;
  // Refused by decode(), by reason (udp::to_string(PacketError)); every reason is present.
  std::map<std::string, std::uint64_t> malformed;
  // Well-formed but refused: "wrong_joint_count", "out_of_limits", "unexpected_kind".
  std::map<std::string, std::uint64_t> rejected;

  [[nodiscard]] std::uint64_t malformed_total() const;
  [[nodiscard]] std::uint64_t rejected_total() const;
  [[nodiscard]] nlohmann::json to_json() const;
  // "received 10, applied 8, stale 1, duplicates 1, gaps 0, malformed 0 (...)".
  [[nodiscard]] std::string summary() const;
};

class MotorServer {
 public:
  // Binds the UDP socket. Throws selfsim::Error naming the address and port if it cannot,
  // or when the options are inconsistent (no joints, a joint count that differs from the
  // model's, initial positions of the wrong size or outside the limits).
  explicit MotorServer(MotorServerOptions options);
  ~MotorServer();
  MotorServer(const MotorServer&) = delete;
  MotorServer& operator=(const MotorServer&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] const std::string& bind_address() const { return options_.bind_address; }
  [[nodiscard]] std::size_t joints() const { return joints_; }
  [[nodiscard]] double hold_after_s() const { return options_.hold_after_s; }

  // Handles every datagram that arrives within `timeout_s`, then the hold timer.
  void poll(double timeout_s);
  // Serves until `stop` becomes true or `duration_s` passes (0: no limit).
  void serve(const std::atomic<bool>& stop, double duration_s = 0.0);
  // Serves on a thread of its own until stop() (or destruction).
  void start();
  void stop();

  [[nodiscard]] MotorServerStats stats() const;
  [[nodiscard]] std::vector<double> positions() const;

 private:
  void handle(const std::uint8_t* data, std::size_t size, const sockaddr_in& from, double now);
  void send_state(const sockaddr_in& to, double now);
  void check_hold(double now);
  [[nodiscard]] std::string refuse_command(const std::vector<double>& positions) const;

  MotorServerOptions options_;
  std::size_t joints_ = 0;
  int fd_ = -1;
  std::uint16_t port_ = 0;

  mutable std::mutex mutex_;  // guards everything below
  std::vector<double> positions_;
  std::vector<double> velocities_;
  double last_command_time_ = 0.0;  // sender time of the last applied command
  double last_applied_at_ = 0.0;    // our steady clock when it was applied
  std::uint64_t last_guard_sequence_ = 0;
  std::uint64_t state_sequence_ = 0;
  MotorServerStats stats_;
  std::map<std::string, bool> warned_;  // reasons already logged once
  std::vector<std::uint8_t> out_;

  std::atomic<bool> stop_thread_{false};
  std::thread thread_;
};

}  // namespace selfsim::motor_system
