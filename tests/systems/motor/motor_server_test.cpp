// MotorServer, in process on a loopback port: applies only newer commands (stale and
// duplicate ones dropped, gaps counted), answers with its positions, refuses malformed
// packets by reason without answering, refuses commands outside the robot's limits, holds
// when commands stop, and says clearly when it cannot bind.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "selfsim/motor_system/motor_server.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/robot/robot_model.hpp"

using namespace selfsim;
using namespace selfsim::motor_system;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {

// A driver's end of the link, by hand: a UDP socket connected to the server.
class Client {
 public:
  explicit Client(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in server{};
    server.sin_family = AF_INET;
    server.sin_port = htons(port);
    server.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd_, reinterpret_cast<sockaddr*>(&server), sizeof server), 0);
  }
  ~Client() { ::close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  void send_bytes(const std::vector<std::uint8_t>& bytes) const {
    EXPECT_EQ(::send(fd_, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  }
  void send(const udp::Packet& p) const { send_bytes(udp::encode(p)); }
  void command(std::uint64_t sequence, std::vector<double> positions, double time = 0.0) const {
    udp::Packet p;
    p.kind = udp::PacketKind::Command;
    p.sequence = sequence;
    p.sender_time = time;
    p.positions = std::move(positions);
    p.guard_sequence = 100 + sequence;
    send(p);
  }
  void simple(udp::PacketKind kind) const {
    udp::Packet p;
    p.kind = kind;
    p.sequence = 1;
    p.joints = 2;
    send(p);
  }
  // The next state packet, or nothing within `timeout_s`.
  std::optional<udp::Packet> state(double timeout_s = 5.0) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) != 1) return std::nullopt;
    std::uint8_t buffer[65536];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n < 0) return std::nullopt;
    const udp::DecodeResult d = udp::decode(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
    EXPECT_TRUE(d.ok()) << d.detail;
    if (!d.ok()) return std::nullopt;
    return d.packet;
  }

 private:
  int fd_ = -1;
};

// Waits (generously) until the server has received `n` datagrams.
MotorServerStats wait_received(const MotorServer& server, std::uint64_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (server.stats().received < n && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return server.stats();
}

MotorServerOptions two_joints() {
  MotorServerOptions o;
  o.port = 0;
  o.joints = 2;
  return o;
}

const char* kArmUrdf = R"(<robot name="arm">
  <link name="base"/><link name="upper"/><link name="lower"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="2" velocity="2" effort="1"/></joint>
</robot>)";

}  // namespace

TEST(MotorServer, AnswersHelloWithWhereItIs) {
  MotorServerOptions o = two_joints();
  o.initial_positions = {0.25, -0.5};
  MotorServer server(o);
  ASSERT_NE(server.port(), 0);
  server.start();
  Client client(server.port());
  client.simple(udp::PacketKind::Hello);
  const auto s = client.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->kind, udp::PacketKind::State);
  EXPECT_EQ(s->positions, (std::vector<double>{0.25, -0.5}));
  EXPECT_EQ(s->velocities, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(s->status.holding());  // nothing applied yet
  EXPECT_EQ(s->status.applied_sequence, 0u);
  EXPECT_EQ(server.stats().hellos, 1u);
}

TEST(MotorServer, AppliesOnlyNewerCommandsAndCountsGaps) {
  std::vector<std::uint64_t> applied;
  std::mutex mutex;
  MotorServerOptions o = two_joints();
  o.on_applied = [&](std::uint64_t sequence, const std::vector<double>&) {
    std::lock_guard lock(mutex);
    applied.push_back(sequence);
  };
  MotorServer server(o);
  server.start();
  Client client(server.port());
  // 1, 2, 2 (duplicate), 1 (stale), 5 (skips 3 and 4), 4 (stale now), 6.
  const std::vector<std::uint64_t> sent = {1, 2, 2, 1, 5, 4, 6};
  std::optional<udp::Packet> last;
  for (std::uint64_t seq : sent) {
    client.command(seq, {0.01 * static_cast<double>(seq), 0.0}, 0.01 * static_cast<double>(seq));
    last = client.state();  // every command is answered
    ASSERT_TRUE(last.has_value()) << seq;
  }
  const MotorServerStats stats = wait_received(server, sent.size());
  EXPECT_EQ(stats.applied, 4u);
  EXPECT_EQ(stats.duplicates, 1u);
  EXPECT_EQ(stats.stale, 2u);
  EXPECT_EQ(stats.gaps, 2u);
  EXPECT_EQ(stats.last_applied_sequence, 6u);
  {
    std::lock_guard lock(mutex);
    EXPECT_THAT(applied, ElementsAre(1u, 2u, 5u, 6u));
  }
  // The answer to the last command carries its positions, the rate they came at, and the counters.
  EXPECT_DOUBLE_EQ(last->positions[0], 0.06);
  EXPECT_NEAR(last->velocities[0], 1.0, 1e-9);  // (0.06 - 0.05) / (0.06 - 0.05)
  EXPECT_EQ(last->status.applied_sequence, 6u);
  EXPECT_EQ(last->status.applied_guard_sequence, 106u);
  EXPECT_FALSE(last->status.holding());
  EXPECT_EQ(last->status.stale, 2u);
  EXPECT_EQ(last->status.gaps, 2u);
}

TEST(MotorServer, CountsMalformedPacketsByReasonAndDoesNotAnswerThem) {
  MotorServer server(two_joints());
  server.start();
  Client client(server.port());
  udp::Packet good;
  good.kind = udp::PacketKind::Command;
  good.sequence = 1;
  good.positions = {0.1, 0.2};
  const std::vector<std::uint8_t> bytes = udp::encode(good);

  client.send_bytes({});                                                            // empty datagram
  client.send_bytes(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 10));  // too short
  client.send_bytes(std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 3));     // truncated
  std::vector<std::uint8_t> corrupted = bytes;
  corrupted[30] ^= 0x40;
  client.send_bytes(corrupted);
  std::vector<std::uint8_t> foreign = bytes;
  foreign[0] = 'H';
  client.send_bytes(foreign);
  udp::Packet nan = good;
  nan.positions[1] = std::numeric_limits<double>::quiet_NaN();
  client.send(nan);
  EXPECT_FALSE(client.state(0.2).has_value());  // no answer to any of them

  const MotorServerStats stats = wait_received(server, 6);
  EXPECT_EQ(stats.malformed.at("too_short"), 2u);
  EXPECT_EQ(stats.malformed.at("length_mismatch"), 1u);
  EXPECT_EQ(stats.malformed.at("bad_checksum"), 1u);
  EXPECT_EQ(stats.malformed.at("bad_magic"), 1u);
  EXPECT_EQ(stats.malformed.at("non_finite"), 1u);
  EXPECT_EQ(stats.malformed_total(), 6u);
  EXPECT_EQ(stats.applied, 0u);
  // Still alive and serving.
  client.send(good);
  const auto s = client.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, good.positions);
  EXPECT_EQ(s->status.malformed, 6u);
  const nlohmann::json json = server.stats().to_json();
  EXPECT_EQ(json["malformed"]["bad_checksum"], 1);
  EXPECT_EQ(json["malformed_total"], 6);
}

TEST(MotorServer, RefusesCommandsOfTheWrongSizeOrOutsideTheLimits) {
  MotorServerOptions o;
  o.port = 0;
  o.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(kArmUrdf, "arm.urdf", {}));
  MotorServer server(o);
  EXPECT_EQ(server.joints(), 2u);
  server.start();
  Client client(server.port());
  client.command(1, {0.1, 0.2, 0.3});
  ASSERT_TRUE(client.state().has_value());
  client.command(2, {0.1, 2.5});  // elbow above 2
  const auto refused = client.state();
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->positions, (std::vector<double>{0.0, 0.0}));  // the neutral pose, unchanged
  client.command(3, {-0.5, 1.5});
  const auto applied = client.state();
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->positions, (std::vector<double>{-0.5, 1.5}));
  const MotorServerStats stats = server.stats();
  EXPECT_EQ(stats.rejected.at("wrong_joint_count"), 1u);
  EXPECT_EQ(stats.rejected.at("out_of_limits"), 1u);
  EXPECT_EQ(stats.applied, 1u);
  EXPECT_EQ(stats.gaps, 2u);  // 1 and 2 never applied
}

TEST(MotorServer, HoldsWhenCommandsStop) {
  MotorServerOptions o = two_joints();
  o.hold_after_s = 0.05;
  MotorServer server(o);
  server.start();
  Client client(server.port());
  client.command(1, {0.1, 0.1}, 1.00);
  ASSERT_TRUE(client.state().has_value());
  client.command(2, {0.2, 0.1}, 1.01);
  const auto moving = client.state();
  ASSERT_TRUE(moving.has_value());
  EXPECT_FALSE(moving->status.holding());
  EXPECT_NEAR(moving->velocities[0], 10.0, 1e-6);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  client.simple(udp::PacketKind::Heartbeat);
  const auto held = client.state();
  ASSERT_TRUE(held.has_value());
  EXPECT_TRUE(held->status.holding());
  EXPECT_EQ(held->positions, (std::vector<double>{0.2, 0.1}));
  EXPECT_EQ(held->velocities, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(server.stats().holds, 1u);
  // A new command ends the hold.
  client.command(3, {0.3, 0.1}, 2.0);
  const auto resumed = client.state();
  ASSERT_TRUE(resumed.has_value());
  EXPECT_FALSE(resumed->status.holding());
}

TEST(MotorServer, StatePacketsSentToItAreRefusedNotApplied) {
  MotorServer server(two_joints());
  server.start();
  Client client(server.port());
  udp::Packet s;
  s.kind = udp::PacketKind::State;
  s.positions = {1.0, 1.0};
  s.velocities = {0.0, 0.0};
  client.send(s);
  EXPECT_FALSE(client.state(0.2).has_value());
  const MotorServerStats stats = wait_received(server, 1);
  EXPECT_EQ(stats.rejected.at("unexpected_kind"), 1u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.0, 0.0}));
}

TEST(MotorServer, SaysClearlyWhenItCannotStart) {
  MotorServer first(two_joints());
  MotorServerOptions same = two_joints();
  same.port = first.port();
  try {
    MotorServer second(same);
    FAIL() << "bound the same port twice";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot bind UDP 127.0.0.1:" + std::to_string(first.port())));
  }
  MotorServerOptions none;
  none.port = 0;
  EXPECT_THROW(MotorServer{none}, Error);
  MotorServerOptions bad_address = two_joints();
  bad_address.bind_address = "localhost";
  try {
    MotorServer server(bad_address);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'localhost' is not an IPv4 address"));
  }
  MotorServerOptions mismatch;
  mismatch.port = 0;
  mismatch.joints = 5;
  mismatch.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(kArmUrdf, "arm.urdf", {}));
  try {
    MotorServer server(mismatch);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("given 5 joints, but robot model 'arm' has 2 degrees of freedom"));
  }
}
