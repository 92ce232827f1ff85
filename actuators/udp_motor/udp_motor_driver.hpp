// actuator.udp_motor: drives a motor controller over the UDP joint-command protocol
// (selfsim/motor_system/udp_protocol.hpp; `selfsim motor-server` is the reference
// controller).
//
// The link is authenticated (selfsim/motor_system/udp_auth.hpp): the constructor reads the
// link key file (`key`); start() opens a session with a handshake (a hello with a fresh
// nonce, answered by the controller's welcome with its own) and waits for the welcome,
// which carries the controller's state (a clear error if none comes), then publishes that
// measured JointState, so the guard's stream starts where the robot is. Each tick hands
// the newest GuardedCommand to a link thread, which upsamples it within the segment the
// guard checked (motor_system::SegmentUpsampler: `upsample` points per tick, spaced on the
// steady clock, one tick of latency), sends them as command packets sealed with the
// session's key, sends heartbeats while idle and receives the controller's states (only
// authentic ones of the session count); tick() publishes the newest one. The link thread
// opens a new session when the controller has been silent for `state_timeout_s` (it
// restarted?) and before the session's command numbers reach `session_commands`, so they
// never wrap. Events are emitted from tick() only: motor_link_lost / motor_link_restored,
// udp_motor_refused_command, and udp_motor_stats every `stats_every_s`.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/guard/guarded_command.hpp"
#include "selfsim/motor_system/segment_upsampler.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/params/param_spec.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "udp_socket.hpp"

namespace selfsim::actuators {

class UdpMotorDriver final : public Component {
 public:
  explicit UdpMotorDriver(const ComponentArgs& args);
  ~UdpMotorDriver() override;
  [[nodiscard]] static std::vector<ParamSpec> params();

  void configure(Setup& setup) override;
  void start() override;
  void tick(TickContext& tick) override;
  void stop() override;
  void hold_last_safe_pose() override;

 private:
  // What the link thread counts; read by tick() under the mutex.
  struct Counters {
    std::uint64_t commands_sent = 0;
    std::uint64_t heartbeats_sent = 0;
    std::uint64_t hellos_sent = 0;
    std::uint64_t sessions = 0;        // sessions opened (the first by start())
    std::uint64_t stale_welcomes = 0;  // authentic welcomes to an older hello, or again
    std::uint64_t send_failures = 0;
    std::uint64_t refused_by_host = 0;  // ICMP: nothing listens on the server's port
    std::uint64_t states_received = 0;
    std::uint64_t stale_states = 0;  // older than the newest state (reordered, duplicated)
    std::uint64_t wrong_joint_states = 0;
    std::uint64_t unexpected_kind = 0;
    std::map<std::string, std::uint64_t> malformed;  // by udp::to_string(PacketError)
    // States and welcomes refused for their authentication: "bad_tag", "unknown_session".
    std::map<std::string, std::uint64_t> unauthenticated;
    std::uint64_t late_sends = 0;  // points sent more than one sample period after due
    std::uint64_t rtt_count = 0;   // command -> state round trips measured
    double rtt_sum_s = 0.0;
    double rtt_max_s = 0.0;
  };
  struct LinkState {
    motor_system::udp::Packet packet;
    double received_at = 0.0;  // steady seconds since the driver was made
  };

  [[nodiscard]] double now() const;
  [[nodiscard]] std::string where() const;  // "actuator.udp_motor 'NAME'"
  void link_loop();
  // Drains the socket; with the mutex held.
  void receive_all(double now);
  // One datagram from the controller; with the mutex held.
  void receive(std::span<const std::uint8_t> datagram, double now);
  // Accepts an authentic state (or welcome) of the session; with the mutex held. False if refused.
  bool accept_state(const motor_system::udp::Packet& state, double now);
  // Begins a handshake (`why`: "start", "silence", "rekey"); the link thread sends its hellos.
  void begin_handshake(const char* why, double now);
  void send_hello(double now);
  void send_command(const motor_system::UpsampledPoint& point, double now);
  void send_heartbeat(double now);
  [[nodiscard]] nlohmann::json stats_json() const;  // with the mutex held

  // Parameters.
  std::string name_;
  RobotModelRef robot_;
  std::string host_;
  std::uint16_t port_;
  std::string commands_channel_;
  std::string state_channel_;
  int upsample_;
  double connect_timeout_s_;
  double state_timeout_s_;
  double heartbeat_hz_;
  double stats_every_s_;
  std::string key_path_;
  motor_system::udp::Key link_key_;
  std::uint64_t session_commands_;

  std::shared_ptr<const robot::RobotModel> model_;
  Subscriber<guard::GuardedCommand> commands_;
  Publisher<robot::JointState> state_out_;
  std::chrono::steady_clock::time_point epoch_;

  // Tick-thread state.
  std::uint64_t command_version_ = 0;
  std::uint64_t published_state_version_ = 0;
  bool link_lost_ = false;
  double lost_since_ = 0.0;
  bool refusing_ = false;
  double next_stats_t_ = 0.0;
  std::optional<std::pair<double, double>> first_tick_;  // run time and steady time of the first tick
  bool warned_clock_ = false;

  // Shared with the link thread.
  mutable std::mutex mutex_;
  UdpSocket socket_;
  std::optional<motor_system::SegmentUpsampler> upsampler_;
  double tick_dt_ = 0.0;  // 0 until the first tick
  bool holding_ = false;  // hold_last_safe_pose(): keep sending the last point when idle
  std::optional<LinkState> latest_state_;
  std::uint64_t state_version_ = 0;
  double last_state_at_ = 0.0;
  std::uint64_t refused_commands_ = 0;
  Counters counters_;
  std::optional<motor_system::udp::Session> session_;      // none before start()'s handshake succeeds
  std::optional<motor_system::udp::Handshake> handshake_;  // one under way
  std::uint64_t previous_session_ = 0;                     // the session before (its late states are stale)
  std::string handshake_reason_;
  double next_hello_at_ = 0.0;
  std::optional<std::size_t> server_joints_;  // a welcome for another joint count (start() fails)
  std::string last_malformed_;                // what was wrong with the last malformed datagram

  // Link-thread state (per session: the sequence numbers).
  std::uint64_t next_command_sequence_ = 1;
  std::uint64_t next_heartbeat_sequence_ = 1;
  std::uint64_t next_hello_sequence_ = 1;
  std::uint64_t last_sent_guard_sequence_ = 0;
  std::vector<std::uint8_t> send_buffer_;
  std::vector<std::uint8_t> receive_buffer_;
  struct SentCommand {
    std::uint64_t sequence = 0;
    double at = 0.0;
  };
  std::vector<SentCommand> sent_ring_;  // for round-trip times

  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace selfsim::actuators
