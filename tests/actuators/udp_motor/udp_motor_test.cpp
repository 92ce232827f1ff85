// actuator.udp_motor against a MotorServer in this process on a loopback port, ticked on
// the real clock: the measured state is published from start(), guarded commands arrive
// upsampled and on the segments the guard checked, a missing or mismatched server (or
// one with another key, or a key file that is missing or open to others) is a clear error,
// a lost link is reported and its return (a new session with a restarted server) noticed,
// the driver opens a new session before its numbers run out, states with a NaN and
// commands no guard chained are refused, and a hold keeps sending the last point.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "../../support/tiny_guarded_robot.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/motor_system/motor_server.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/robot_model.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace udp = motor_system::udp;
using Clock = std::chrono::steady_clock;
using test_support::distance_to_segment;
using test_support::kTinyUrdf;
using Guard = test_support::TinyGuard;

namespace {

const Eigen::Vector3d kStart(0.1, -0.2, 0.05);
constexpr double kDt = 0.01;

std::string urdf_file() {
  const auto path = test_support::scratch_dir("udp_motor") / "tiny.urdf";
  std::ofstream(path) << kTinyUrdf;
  return path.string();
}

// The link key file the driver and the servers share, made once per test process.
std::string key_file() {
  static const std::string path = [] {
    const auto file = test_support::scratch_dir("udp_motor") / "link.key";
    std::filesystem::remove(file);
    udp::write_new_key_file(file.string());
    return file.string();
  }();
  return path;
}

udp::Key link_key() { return udp::Key::load(key_file()); }

// A UDP port nothing listens on (bound once, then released).
std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

// What the server applied, in order.
struct AppliedLog {
  std::mutex mutex;
  std::vector<std::pair<std::uint64_t, Eigen::VectorXd>> entries;
  std::vector<std::pair<std::uint64_t, Eigen::VectorXd>> copy() {
    std::lock_guard lock(mutex);
    return entries;
  }
};

std::unique_ptr<motor_system::MotorServer> make_server(AppliedLog* log, std::uint16_t port = 0, std::size_t joints = 3,
                                                       udp::Key key = link_key()) {
  motor_system::MotorServerOptions o;
  o.port = port;
  o.joints = joints;
  o.no_limits = true;
  o.key = std::move(key);
  if (joints == 3) o.initial_positions = {kStart[0], kStart[1], kStart[2]};
  if (log) {
    o.on_applied = [log](std::uint64_t sequence, const std::vector<double>& q) {
      std::lock_guard lock(log->mutex);
      log->entries.emplace_back(sequence,
                                Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())));
    };
  }
  auto server = std::make_unique<motor_system::MotorServer>(std::move(o));
  server->start();
  return server;
}

// The udp_motor plugin, one actuator.udp_motor component and its bus, ticked on the real clock.
struct Rig {
  Registry registry;
  Bus bus;
  Services services;
  EventLog log;
  std::shared_ptr<Component> component;
  Publisher<guard::GuardedCommand> commands;
  Subscriber<robot::JointState> state;
  std::string component_name = "motors";
  std::uint64_t index = 0;
  Clock::time_point epoch;

  Rig(std::uint16_t port, const nlohmann::json& extra = nlohmann::json::object()) {
    PluginLoader(registry).load(std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_udp_motor.so");
    log.keep_in_memory();
    auto info = registry.find("actuator.udp_motor");
    ComponentArgs args;
    args.name = component_name;
    args.type = "actuator.udp_motor";
    args.robot.model_path = urdf_file();
    for (const auto& spec : info->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    args.params.set("port", static_cast<std::int64_t>(port));
    args.params.set("key", key_file());
    args.params.set("connect_timeout_s", 2.0);
    for (const auto& [key, value] : extra.items()) {
      if (value.is_number_integer())
        args.params.set(key, value.get<std::int64_t>());
      else if (value.is_number())
        args.params.set(key, value.get<double>());
      else
        args.params.set(key, value.get<std::string>());
    }
    component = registry.create(args);
    commands = bus.produce<guard::GuardedCommand>("motor_system", "motor.commands");
    Setup setup(bus, services, component_name);
    component->configure(setup);
    state = bus.consume<robot::JointState>("test", "robot.joint_state");
  }
  ~Rig() { component->stop(); }

  void start() {
    component->start();
    epoch = Clock::now();
  }
  // One tick, then (on the real clock) sleep until the next tick is due.
  void tick(bool real_clock = true) {
    bus.begin_tick(index);
    TickContext context(static_cast<double>(index) * kDt, kDt, index, log, component_name);
    component->tick(context);
    ++index;
    if (!real_clock) return;
    std::this_thread::sleep_until(epoch + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(static_cast<double>(index) * kDt)));
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) tick();
  }
  std::vector<Event> events(const std::string& type) const { return test_support::of_type(log.events(), type); }
};

}  // namespace

TEST(UdpMotor, PublishesTheMeasuredStateFromStart) {
  auto server = make_server(nullptr);
  Rig rig(server->port());
  EXPECT_FALSE(rig.state.has_value());
  rig.start();
  ASSERT_TRUE(rig.state.has_value());  // before any tick: the guard starts from it
  EXPECT_TRUE(rig.state.latest()->positions == Eigen::VectorXd(kStart));
  EXPECT_EQ(rig.state.latest()->velocities.size(), 3);
  EXPECT_EQ(server->stats().hellos, 1u);
}

TEST(UdpMotor, GuardedCommandsArriveUpsampledOnTheCheckedSegments) {
  AppliedLog applied;
  auto server = make_server(&applied);
  Rig rig(server->port());
  rig.start();
  Guard guard(rig.state.latest()->positions);
  std::vector<guard::GuardedCommand> sent;
  for (int k = 1; k <= 60; ++k) {
    const double phase = 2.0 * M_PI * k / 60.0;
    const Eigen::Vector3d target = kStart + Eigen::Vector3d(0.3 * std::sin(phase), 0.2 * (1 - std::cos(phase)), 0.0);
    sent.push_back(guard.submit(target));
    ASSERT_FALSE(sent.back().is_hold());
    rig.commands.publish(sent.back());
    rig.tick();
  }
  rig.ticks(15);  // no new commands: the stream drains (one tick of latency) and stops

  const auto entries = applied.copy();
  ASSERT_GE(entries.size(), sent.size());
  // Every applied point lies on a checked segment, the segments in order.
  std::size_t segment = 0;
  std::uint64_t last_sequence = 0;
  std::size_t vertices = 0;
  for (const auto& [sequence, q] : entries) {
    EXPECT_GT(sequence, last_sequence);
    last_sequence = sequence;
    while (segment < sent.size() &&
           distance_to_segment(q, sent[segment].previous(), sent[segment].positions()) > 1e-12) {
      ++segment;
    }
    ASSERT_LT(segment, sent.size()) << "applied point " << sequence << " is on no checked segment";
    if (q == sent[segment].positions()) ++vertices;
  }
  EXPECT_EQ(segment, sent.size() - 1);
  EXPECT_GE(vertices, sent.size());  // every vertex, exactly
  EXPECT_TRUE(entries.back().second == sent.back().positions());
  // The published state followed: the last command's pose and guard sequence.
  ASSERT_TRUE(rig.state.has_value());
  EXPECT_TRUE(rig.state.latest()->positions == sent.back().positions());
  EXPECT_EQ(rig.state.latest()->command_sequence, sent.back().sequence());
  EXPECT_TRUE(rig.events("motor_link_lost").empty());
  EXPECT_TRUE(rig.events("udp_motor_refused_command").empty());
  const auto stats = rig.events("udp_motor_stats");
  ASSERT_FALSE(stats.empty());
}

TEST(UdpMotor, NoServerIsAClearError) {
  const std::uint16_t port = free_port();
  Rig rig(port, {{"connect_timeout_s", 0.2}});
  try {
    rig.component->start();
    FAIL() << "started without a server";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("actuator.udp_motor 'motors': no reply from a motor server at 127.0.0.1:" +
                                    std::to_string(port) +
                                    " within 0.2 s (is `selfsim motor-server` running, with the same key?)"));
  }
  EXPECT_FALSE(rig.state.has_value());
}

TEST(UdpMotor, AServerWithAnotherJointCountIsAClearError) {
  auto server = make_server(nullptr, 0, 2);
  Rig rig(server->port());
  try {
    rig.component->start();
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("drives 2 joints, but robot model 'tiny' has 3"));
  }
}

TEST(UdpMotor, ReportsALostLinkAndItsReturn) {
  auto server = make_server(nullptr);
  const std::uint16_t port = server->port();
  Rig rig(port, {{"state_timeout_s", 0.2}});
  rig.start();
  rig.ticks(10);
  EXPECT_TRUE(rig.events("motor_link_lost").empty());
  server.reset();  // the controller goes away
  rig.ticks(50);
  ASSERT_EQ(rig.events("motor_link_lost").size(), 1u);
  EXPECT_EQ(rig.events("motor_link_lost")[0].payload["port"], port);
  server = make_server(nullptr, port);  // and comes back, counters from zero, without a session
  rig.ticks(30);
  ASSERT_EQ(rig.events("motor_link_restored").size(), 1u);
  EXPECT_GT(rig.events("motor_link_restored")[0].payload["lost_for_s"].get<double>(), 0.2);
  // The driver opened a new session with it.
  EXPECT_EQ(server->stats().sessions, 1u);
  EXPECT_GT(server->stats().heartbeats, 0u);
}

TEST(UdpMotor, RefusesACommandNoGuardChainedToWhereTheRobotIs) {
  AppliedLog applied;
  auto server = make_server(&applied);
  Rig rig(server->port());
  rig.start();
  Guard elsewhere(Eigen::Vector3d(0.5, 0.5, 0.0));  // a stream that did not start at the measured pose
  rig.commands.publish(elsewhere.submit(Eigen::Vector3d(0.52, 0.5, 0.0)));
  rig.ticks(10);
  const auto refused = rig.events("udp_motor_refused_command");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].payload["reason"], "discontinuous");
  EXPECT_TRUE(applied.copy().empty());
  EXPECT_TRUE(server->positions() == (std::vector<double>{kStart[0], kStart[1], kStart[2]}));
}

TEST(UdpMotor, RefusesACommandWhoseVelocityWasCheckedForAConstantSpeed) {
  // A guard configured for a driver without upsampling (velocity_peak_factor 1) approves a
  // mean speed the upsampler's time law would exceed the limit with at its peak.
  AppliedLog applied;
  auto server = make_server(&applied);
  Rig rig(server->port());
  rig.start();
  const auto model = robot::RobotModel::parse(test_support::kTinyUrdf, "test.urdf", {});
  guard::CollisionGuard constant_speed(model, guard::adjacent_pairs(model));  // the default: 1
  ASSERT_TRUE(constant_speed.start(rig.state.latest()->positions).ok());
  const Eigen::VectorXd target = rig.state.latest()->positions + Eigen::Vector3d(0.02, 0.0, 0.0);
  rig.commands.publish(constant_speed.submit(target, 0.01).command);
  rig.ticks(10);
  const auto refused = rig.events("udp_motor_refused_command");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].payload["reason"], "velocity checked for a lower peak");
  EXPECT_EQ(refused[0].payload["needs"], guard::kTimeLawPeakFactor);
  EXPECT_TRUE(applied.copy().empty());
}

TEST(UdpMotor, HoldKeepsSendingTheLastPoint) {
  AppliedLog applied;
  auto server = make_server(&applied);
  Rig rig(server->port());
  rig.start();
  Guard guard(rig.state.latest()->positions);
  Eigen::Vector3d q = kStart;
  for (int k = 0; k < 10; ++k) {
    q += Eigen::Vector3d(0.02, 0.0, 0.0);
    rig.commands.publish(guard.submit(q));
    rig.tick();
  }
  rig.component->hold_last_safe_pose();
  rig.ticks(3);
  const std::size_t before = applied.copy().size();
  const std::vector<double> held = server->positions();
  rig.ticks(10);
  const auto after = applied.copy();
  EXPECT_GT(after.size(), before + 10);  // still commanded at the upsampled rate
  for (std::size_t i = before; i < after.size(); ++i) {
    EXPECT_EQ(std::vector<double>(after[i].second.data(), after[i].second.data() + 3), held);
  }
  EXPECT_FALSE(server->stats().holding);
}

namespace {

// A controller that welcomes the first hello (sealing the welcome with `key`) and answers
// every later packet (hellos too) with a state or welcome with a NaN velocity.
class NanServer {
 public:
  explicit NanServer(udp::Key key = link_key()) : key_(std::move(key)) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~NanServer() {
    stop_.store(true);
    thread_.join();
    ::close(fd_);
  }
  NanServer(const NanServer&) = delete;
  NanServer& operator=(const NanServer&) = delete;
  [[nodiscard]] std::uint16_t port() const { return port_; }

 private:
  void serve() {
    std::uint64_t sequence = 0;
    udp::Session session;
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      std::uint8_t buffer[2048];
      sockaddr_in from{};
      socklen_t n = sizeof from;
      const ssize_t got = ::recvfrom(fd_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &n);
      if (got < 0) continue;
      const udp::DecodeResult in = udp::decode(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(got)));
      if (!in.ok()) continue;
      udp::Packet s;
      s.kind = udp::PacketKind::State;
      s.sequence = ++sequence;
      s.positions = {kStart[0], kStart[1], kStart[2]};
      s.velocities = {0.0, 0.0, 0.0};
      s.status.received = sequence;
      std::vector<std::uint8_t> bytes;
      if (sequence > 1) s.velocities[1] = std::numeric_limits<double>::quiet_NaN();
      if (in.packet.kind == udp::PacketKind::Hello) {
        s.kind = udp::PacketKind::Welcome;
        s.driver_nonce = in.packet.driver_nonce;
        s.server_nonce = udp::random_nonce();
        session = udp::derive_session(link_key(), s.driver_nonce, s.server_nonce);
        s.session = session.id;
        bytes = udp::encode_sealed(s, key_);
      } else {
        s.session = session.id;
        bytes = udp::encode_sealed(s, session.key);
      }
      ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&from), n);
    }
  }
  udp::Key key_;
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST(UdpMotor, StatesWithANaNAreRefusedAndCounted) {
  NanServer server;
  Rig rig(server.port(), {{"state_timeout_s", 0.2}, {"stats_every_s", 0.05}});
  rig.start();
  const std::uint64_t first_version = rig.state.version();
  rig.ticks(50);
  EXPECT_EQ(rig.state.version(), first_version);  // nothing published after the good reply
  EXPECT_TRUE(rig.state.latest()->velocities.allFinite());
  const auto stats = rig.events("udp_motor_stats");
  ASSERT_FALSE(stats.empty());
  EXPECT_GT(stats.back().payload["malformed"]["non_finite"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(rig.events("motor_link_lost").size(), 1u);  // only refused states came
}

TEST(UdpMotor, SaysSoWhenTheRunIsNotOnTheRealClock) {
  auto server = make_server(nullptr);
  Rig rig(server->port());
  rig.start();
  for (int k = 0; k < 100; ++k) rig.tick(false);  // a simulated clock: 1 s of run time at once
  const auto warned = rig.events("udp_motor_not_real_time");
  ASSERT_EQ(warned.size(), 1u);
  EXPECT_GE(warned[0].payload["run_s"].get<double>(), 0.5);
}

TEST(UdpMotor, AServerWithAnotherKeyIsAClearError) {
  auto server = make_server(nullptr, 0, 3, udp::Key::generate());
  Rig rig(server->port(), {{"connect_timeout_s", 0.3}});
  try {
    rig.component->start();
    FAIL() << "started with a server that has another key";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no reply from a motor server"));
    EXPECT_THAT(e.what(), HasSubstr("with the same key?"));
  }
  EXPECT_GT(server->stats().unauthenticated.at("bad_tag"), 0u);  // its hellos
  EXPECT_EQ(server->stats().hellos, 0u);
  EXPECT_FALSE(rig.state.has_value());
}

TEST(UdpMotor, AWelcomeUnderAnotherKeyIsNotBelieved) {
  NanServer impostor(udp::Key::generate());  // it knows the protocol, not the key
  Rig rig(impostor.port(), {{"connect_timeout_s", 0.3}});
  try {
    rig.component->start();
    FAIL() << "took a welcome sealed with another key";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("its welcome does not verify under the key in " + key_file() +
                                    " (the server has another key)"));
  }
  EXPECT_FALSE(rig.state.has_value());
}

TEST(UdpMotor, AMissingOrOpenKeyFileIsAClearError) {
  const auto dir = test_support::scratch_dir("udp_motor");
  auto rig_error = [](const std::string& key) -> std::string {
    try {
      Rig rig(1, {{"key", key}});
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string missing = (dir / "missing.key").string();
  EXPECT_THAT(rig_error(missing), HasSubstr("actuator.udp_motor 'motors': cannot read the motor link key file '" +
                                            missing + "': No such file or directory"));
  const auto open = dir / "open.key";
  std::filesystem::remove(open);
  std::filesystem::copy_file(key_file(), open);
  std::filesystem::permissions(open, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                         std::filesystem::perms::others_read);
  EXPECT_THAT(rig_error(open.string()), HasSubstr("has permissions 0604, wider than 0600"));
}

TEST(UdpMotor, OpensANewSessionBeforeItsNumbersRunOut) {
  AppliedLog applied;
  auto server = make_server(&applied);
  Rig rig(server->port(), {{"session_commands", 40}, {"stats_every_s", 0.1}});
  rig.start();
  Guard guard(rig.state.latest()->positions);
  Eigen::Vector3d q = kStart;
  for (int k = 1; k <= 60; ++k) {
    q += Eigen::Vector3d(0.002, 0.001, 0.0);
    rig.commands.publish(guard.submit(q));
    rig.tick();
  }
  rig.ticks(15);
  // 240 points at 40 a session: several sessions, and no number near the end of one.
  const motor_system::MotorServerStats stats = server->stats();
  EXPECT_GE(stats.sessions, 4u);
  EXPECT_EQ(stats.unauthenticated_total(), 0u);
  EXPECT_EQ(stats.rejected_total(), 0u);
  const auto entries = applied.copy();
  ASSERT_FALSE(entries.empty());
  std::uint64_t highest = 0;
  for (const auto& [sequence, positions] : entries) highest = std::max(highest, sequence);
  EXPECT_LT(highest, 40u + 20u);
  EXPECT_TRUE(entries.back().second == q);  // every segment played to its end
  EXPECT_TRUE(rig.events("udp_motor_refused_command").empty());
  EXPECT_TRUE(rig.events("motor_link_lost").empty());
  const auto reported = rig.events("udp_motor_stats");
  ASSERT_FALSE(reported.empty());
  EXPECT_GE(reported.back().payload["sessions"].get<int>(), 3);
  EXPECT_EQ(reported.back().payload["unauthenticated"]["bad_tag"], 0);
}
