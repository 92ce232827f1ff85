// MotorServer, in process on a loopback port: opens a session only for a hello under its
// link key and then takes packets only from that session's sender with that session's tag
// (a packet without the key, a replay from an old session and a packet from a second port
// are never applied, and counted); applies only newer commands (stale and duplicate ones
// dropped, gaps counted), refuses jumps the velocity limits do not allow and the last
// sequence number, answers with its positions, refuses malformed packets by reason without
// answering, refuses commands outside the robot's limits, holds when commands stop, and
// says clearly when it cannot start.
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

#include "../../support/datagram.hpp"
#include "selfsim/motor_system/motor_server.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/robot/robot_model.hpp"

using namespace selfsim;
using namespace selfsim::motor_system;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {

const udp::Key& link_key() {
  static const udp::Key key = udp::Key::generate();
  return key;
}

// A driver's end of the link, by hand: a UDP socket connected to the server, the link key
// it has, and the session its last handshake opened.
class Client {
 public:
  explicit Client(std::uint16_t port, udp::Key key = link_key()) : key_(std::move(key)) {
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

  // Says hello and takes the welcome: true if a session opened within `timeout_s`.
  bool handshake(double timeout_s = 5.0) {
    const udp::Handshake handshake(key_);
    send_bytes(handshake.hello(2, 1, 0.0));
    const auto bytes = receive(timeout_s);
    if (!bytes) return false;
    const udp::DecodeResult d = udp::decode(*bytes);
    if (!d.ok()) return false;
    const udp::Handshake::Result r = handshake.accept(*bytes, d.packet);
    if (r.outcome != udp::Handshake::Outcome::Accepted) return false;
    session_ = r.session;
    welcome_ = d.packet;
    return true;
  }
  [[nodiscard]] const udp::Session& session() const { return session_; }
  [[nodiscard]] const udp::Packet& welcome() const { return welcome_; }
  // Sends and seals in another client's session (as if this socket had its key).
  void use_session(const udp::Session& session) { session_ = session; }

  void send_bytes(const std::vector<std::uint8_t>& bytes) const {
    EXPECT_EQ(::send(fd_, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  }
  // A packet of the session, sealed with its key.
  [[nodiscard]] std::vector<std::uint8_t> sealed(udp::Packet p) const {
    p.session = session_.id;
    return udp::encode_sealed(p, session_.key);
  }
  void send(const udp::Packet& p) const { send_bytes(sealed(p)); }
  [[nodiscard]] static udp::Packet command_packet(std::uint64_t sequence, std::vector<double> positions,
                                                  double time = 0.0) {
    udp::Packet p;
    p.kind = udp::PacketKind::Command;
    p.sequence = sequence;
    p.sender_time = time;
    p.positions = std::move(positions);
    p.guard_sequence = 100 + sequence;
    return p;
  }
  void command(std::uint64_t sequence, std::vector<double> positions, double time = 0.0) const {
    send(command_packet(sequence, std::move(positions), time));
  }
  void heartbeat() const {
    udp::Packet p;
    p.kind = udp::PacketKind::Heartbeat;
    p.sequence = 1;
    p.joints = 2;
    send(p);
  }
  // The next state packet of the session, or nothing within `timeout_s`.
  std::optional<udp::Packet> state(double timeout_s = 5.0) const {
    const auto bytes = receive(timeout_s);
    if (!bytes) return std::nullopt;
    const udp::DecodeResult d = udp::decode(*bytes);
    EXPECT_TRUE(d.ok()) << d.detail;
    if (!d.ok()) return std::nullopt;
    EXPECT_EQ(d.packet.kind, udp::PacketKind::State);
    EXPECT_EQ(d.packet.session, session_.id);
    EXPECT_TRUE(udp::authentic(*bytes, session_.key)) << "a state not sealed with the session's key";
    return d.packet;
  }

  // The next datagram, whatever it is, or nothing within `timeout_s`.
  std::optional<std::vector<std::uint8_t>> receive(double timeout_s) const {
    return selfsim::test_support::receive_datagram(fd_, timeout_s);
  }

 private:
  int fd_ = -1;
  udp::Key key_;
  udp::Session session_;
  udp::Packet welcome_;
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
  o.no_limits = true;
  o.key = link_key();
  return o;
}

const char* kArmUrdf = R"(<robot name="arm">
  <link name="base"/><link name="upper"/><link name="lower"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="2" velocity="2" effort="1"/></joint>
</robot>)";

MotorServerOptions arm() {
  MotorServerOptions o;
  o.port = 0;
  o.key = link_key();
  o.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(kArmUrdf, "arm.urdf", {}));
  return o;
}

}  // namespace

TEST(MotorServer, WelcomesAHelloWithWhereItIs) {
  MotorServerOptions o = two_joints();
  o.initial_positions = {0.25, -0.5};
  MotorServer server(o);
  ASSERT_NE(server.port(), 0);
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  const udp::Packet& s = client.welcome();
  EXPECT_EQ(s.kind, udp::PacketKind::Welcome);
  EXPECT_EQ(s.positions, (std::vector<double>{0.25, -0.5}));
  EXPECT_EQ(s.velocities, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(s.status.holding());  // nothing applied yet
  EXPECT_EQ(s.status.applied_sequence, 0u);
  EXPECT_EQ(server.stats().hellos, 1u);
  EXPECT_EQ(server.stats().sessions, 0u);  // until the session's first packet
  client.heartbeat();
  const auto state = client.state();
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->positions, (std::vector<double>{0.25, -0.5}));
  const MotorServerStats stats = server.stats();
  EXPECT_EQ(stats.sessions, 1u);
  EXPECT_EQ(stats.session, client.session().id);
  EXPECT_THAT(stats.session_sender, HasSubstr("127.0.0.1:"));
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
  ASSERT_TRUE(client.handshake());
  // 1, 2, 2 (duplicate), 1 (stale), 5 (skips 3 and 4), 4 (stale now), 6.
  const std::vector<std::uint64_t> sent = {1, 2, 2, 1, 5, 4, 6};
  std::optional<udp::Packet> last;
  for (std::uint64_t seq : sent) {
    client.command(seq, {0.01 * static_cast<double>(seq), 0.0}, 0.01 * static_cast<double>(seq));
    last = client.state();  // every command is answered
    ASSERT_TRUE(last.has_value()) << seq;
  }
  const MotorServerStats stats = wait_received(server, sent.size() + 1);
  EXPECT_EQ(stats.applied, 4u);
  EXPECT_EQ(stats.duplicates, 1u);
  EXPECT_EQ(stats.stale, 2u);
  EXPECT_EQ(stats.gaps, 2u);
  EXPECT_EQ(stats.last_applied_sequence, 6u);
  EXPECT_EQ(stats.unauthenticated_total(), 0u);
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
  ASSERT_TRUE(client.handshake());
  const udp::Packet good = Client::command_packet(1, {0.1, 0.2});
  const std::vector<std::uint8_t> bytes = client.sealed(good);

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

  const MotorServerStats stats = wait_received(server, 7);
  EXPECT_EQ(stats.malformed.at("too_short"), 2u);
  EXPECT_EQ(stats.malformed.at("length_mismatch"), 1u);
  EXPECT_EQ(stats.malformed.at("bad_checksum"), 1u);
  EXPECT_EQ(stats.malformed.at("bad_magic"), 1u);
  EXPECT_EQ(stats.malformed.at("non_finite"), 1u);
  EXPECT_EQ(stats.malformed_total(), 6u);
  EXPECT_EQ(stats.applied, 0u);
  // Still alive and serving.
  client.send_bytes(bytes);
  const auto s = client.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, good.positions);
  EXPECT_EQ(s->status.malformed, 6u);
  const nlohmann::json json = server.stats().to_json();
  EXPECT_EQ(json["malformed"]["bad_checksum"], 1);
  EXPECT_EQ(json["malformed_total"], 6);
}

TEST(MotorServer, NeverAppliesAPacketWithoutTheKey) {
  MotorServer server(two_joints());
  server.start();
  Client driver(server.port());
  ASSERT_TRUE(driver.handshake());
  driver.heartbeat();  // the session is established
  ASSERT_TRUE(driver.state().has_value());

  // A process without the key: well-formed packets with a valid CRC, any sequence number,
  // no session, a guessed session, the driver's session id (seen on the wire), zero and
  // random tags.
  Client intruder(server.port());
  std::size_t sent = 0;
  for (std::uint64_t session : {std::uint64_t{0}, std::uint64_t{12345}, driver.session().id}) {
    for (std::uint64_t sequence :
         {std::uint64_t{1}, std::uint64_t{2}, std::uint64_t{1000}, udp::kSequenceEnd - 1, udp::kSequenceEnd}) {
      udp::Packet p = Client::command_packet(sequence, {0.5, -0.5}, 1.0);
      p.session = session;
      std::vector<std::uint8_t> bytes = udp::encode(p);  // a zero tag
      ASSERT_TRUE(udp::decode(bytes).ok());
      intruder.send_bytes(bytes);
      for (std::size_t i = bytes.size() - udp::kTagSize; i < bytes.size(); ++i) {
        bytes[i] = static_cast<std::uint8_t>(sequence * 31 + i);  // some other tag
      }
      intruder.send_bytes(bytes);
      udp::encode_sealed(p, udp::Key::generate(), bytes);  // a tag under some other key
      intruder.send_bytes(bytes);
      sent += 3;
    }
  }
  // And its own hello, unsealed: no session for it.
  udp::Packet hello;
  hello.kind = udp::PacketKind::Hello;
  hello.joints = 2;
  hello.driver_nonce = udp::random_nonce();
  intruder.send_bytes(udp::encode(hello));
  ++sent;
  EXPECT_FALSE(intruder.state(0.3).has_value());  // no answer to any of it

  const MotorServerStats stats = wait_received(server, 2 + sent);
  EXPECT_EQ(stats.applied, 0u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(stats.unauthenticated_total(), sent);
  EXPECT_EQ(stats.unauthenticated.at("unknown_session"), 2u * 15u);  // sessions 0 and 12345
  EXPECT_EQ(stats.unauthenticated.at("bad_tag"), 15u + 1u);          // the driver's session, and the hello
  EXPECT_EQ(stats.hellos, 1u);
  EXPECT_EQ(stats.sessions, 1u);
  // The driver's session is untouched and reports the refusals.
  driver.command(1, {0.1, 0.1}, 1.0);
  const auto s = driver.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, (std::vector<double>{0.1, 0.1}));
  EXPECT_EQ(s->status.unauthenticated, sent);
  EXPECT_EQ(server.stats().to_json()["unauthenticated_total"], sent);
}

TEST(MotorServer, RefusesAHandshakeUnderAnotherKey) {
  MotorServer server(two_joints());
  server.start();
  Client stranger(server.port(), udp::Key::generate());
  EXPECT_FALSE(stranger.handshake(0.3));  // no welcome
  // Whatever session it claims, its commands are refused.
  stranger.use_session(udp::derive_session(udp::Key::generate(), udp::random_nonce(), udp::random_nonce()));
  stranger.command(1, {0.3, 0.3});
  EXPECT_FALSE(stranger.state(0.2).has_value());
  const MotorServerStats stats = wait_received(server, 2);
  EXPECT_EQ(stats.hellos, 0u);
  EXPECT_EQ(stats.sessions, 0u);
  EXPECT_EQ(stats.unauthenticated.at("bad_tag"), 1u);
  EXPECT_EQ(stats.unauthenticated.at("unknown_session"), 1u);
  EXPECT_EQ(stats.applied, 0u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.0, 0.0}));
}

TEST(MotorServer, RefusesReplaysFromAnOldSession) {
  MotorServer server(two_joints());
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  std::vector<std::vector<std::uint8_t>> recorded;
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    recorded.push_back(client.sealed(Client::command_packet(seq, {0.01 * static_cast<double>(seq), 0.0})));
    client.send_bytes(recorded.back());
    ASSERT_TRUE(client.state().has_value());
  }
  ASSERT_EQ(server.stats().applied, 5u);
  const std::uint64_t old_session = client.session().id;

  // The driver restarts its session: its numbering starts again at 1.
  ASSERT_TRUE(client.handshake());
  EXPECT_NE(client.session().id, old_session);
  client.command(1, {0.2, 0.2});
  const auto s = client.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, (std::vector<double>{0.2, 0.2}));

  // Replays of the old session, from the same socket and from another: never applied.
  Client other(server.port());
  for (const auto& bytes : recorded) {
    client.send_bytes(bytes);
    other.send_bytes(bytes);
  }
  EXPECT_FALSE(client.state(0.2).has_value());
  const MotorServerStats stats = wait_received(server, 5 + 1 + 1 + 1 + 10);
  EXPECT_EQ(stats.applied, 6u);
  EXPECT_EQ(stats.unauthenticated.at("unknown_session"), 10u);
  EXPECT_EQ(stats.sessions, 2u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.2, 0.2}));
}

TEST(MotorServer, RefusesPacketsFromASecondSourcePortAfterTheHandshake) {
  MotorServer server(two_joints());
  server.start();
  Client driver(server.port());
  ASSERT_TRUE(driver.handshake());
  driver.command(1, {0.1, 0.1});
  ASSERT_TRUE(driver.state().has_value());

  // The same session's packets, correctly sealed, from another port.
  Client elsewhere(server.port());
  elsewhere.use_session(driver.session());
  elsewhere.command(2, {0.4, 0.4});
  elsewhere.heartbeat();
  EXPECT_FALSE(elsewhere.state(0.2).has_value());
  MotorServerStats stats = wait_received(server, 4);
  EXPECT_EQ(stats.unauthenticated.at("wrong_sender"), 2u);
  EXPECT_EQ(stats.applied, 1u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.1, 0.1}));
  // From the session's own port the same command is applied.
  driver.command(2, {0.2, 0.2});
  const auto s = driver.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, (std::vector<double>{0.2, 0.2}));
}

TEST(MotorServer, ANewHandshakeReplacesTheSession) {
  MotorServer server(two_joints());
  server.start();
  Client first(server.port());
  ASSERT_TRUE(first.handshake());
  first.command(1, {0.1, 0.1});
  ASSERT_TRUE(first.state().has_value());
  // The controller process restarts: a new socket, a new handshake.
  Client second(server.port());
  ASSERT_TRUE(second.handshake());
  // Until its first packet the old session still serves.
  first.command(2, {0.15, 0.15});
  ASSERT_TRUE(first.state().has_value());
  second.command(1, {0.2, 0.2});
  const auto s = second.state();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->positions, (std::vector<double>{0.2, 0.2}));
  // The old one's packets are refused from then on.
  first.command(3, {0.3, 0.3});
  EXPECT_FALSE(first.state(0.2).has_value());
  const MotorServerStats stats = wait_received(server, 6);
  EXPECT_EQ(stats.sessions, 2u);
  EXPECT_EQ(stats.session, second.session().id);
  EXPECT_EQ(stats.unauthenticated.at("unknown_session"), 1u);
  EXPECT_EQ(server.positions(), (std::vector<double>{0.2, 0.2}));
}

TEST(MotorServer, ARepeatedHelloGetsTheSameWelcome) {
  MotorServer server(two_joints());
  server.start();
  Client client(server.port());
  const udp::Handshake handshake(link_key());
  const std::vector<std::uint8_t> hello = handshake.hello(2, 1, 0.0);
  client.send_bytes(hello);
  client.send_bytes(hello);
  const auto first = client.receive(5.0);
  const auto second = client.receive(5.0);
  ASSERT_TRUE(first && second);
  const udp::DecodeResult a = udp::decode(*first);
  const udp::DecodeResult b = udp::decode(*second);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.packet.session, b.packet.session);  // whichever the driver takes, one session
  EXPECT_EQ(a.packet.server_nonce, b.packet.server_nonce);
  EXPECT_EQ(handshake.accept(*second, b.packet).outcome, udp::Handshake::Outcome::Accepted);
  // The same hello from elsewhere (a replay) opens a session of its own, which its sender
  // cannot use without the key.
  Client replayer(server.port());
  replayer.send_bytes(hello);
  const auto replayed = replayer.receive(5.0);
  ASSERT_TRUE(replayed.has_value());
  EXPECT_NE(udp::decode(*replayed).packet.session, a.packet.session);
  const MotorServerStats stats = wait_received(server, 3);
  EXPECT_EQ(stats.hellos, 3u);
  EXPECT_EQ(stats.sessions, 0u);
}

TEST(MotorServer, RefusesAJumpTheVelocityLimitsDoNotAllow) {
  MotorServer server(arm());  // velocity limits 2 rad/s
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  auto send = [&](std::uint64_t seq, std::vector<double> q, double t) {
    client.command(seq, std::move(q), t);
    const auto s = client.state();
    EXPECT_TRUE(s.has_value()) << seq;
    return s ? s->positions : std::vector<double>{};
  };
  EXPECT_EQ(send(1, {0.01, 0.01}, 1.00), (std::vector<double>{0.01, 0.01}));
  EXPECT_EQ(send(2, {0.30, 0.01}, 1.01), (std::vector<double>{0.01, 0.01}));  // 0.29 in 10 ms: refused
  EXPECT_EQ(send(3, {0.04, 0.01}, 1.02), (std::vector<double>{0.04, 0.01}));  // 0.03 in 20 ms: 1.5 rad/s
  // A sender cannot claim more time than passed: 99 s on its clock, milliseconds here.
  EXPECT_EQ(send(4, {0.50, 0.01}, 100.0), (std::vector<double>{0.04, 0.01}));
  EXPECT_EQ(send(5, {0.05, 0.01}, 100.01), (std::vector<double>{0.05, 0.01}));
  // Time that did pass allows a larger move: 0.3 s here, 0.3 s on its clock, 0.45 rad.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(send(6, {0.50, 0.01}, 100.31), (std::vector<double>{0.50, 0.01}));
  const MotorServerStats stats = server.stats();
  EXPECT_EQ(stats.rejected.at("too_fast"), 2u);
  EXPECT_EQ(stats.applied, 4u);
  EXPECT_EQ(stats.gaps, 2u);  // 2 and 4 never applied
}

TEST(MotorServer, TheLastSequenceNumberNeitherFreezesNorWrapsTheLink) {
  MotorServer server(two_joints());
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  auto send = [&](std::uint64_t seq, double q) {
    client.command(seq, {q, q});
    const auto s = client.state();
    EXPECT_TRUE(s.has_value()) << seq;
    return s ? s->positions[0] : -1.0;
  };
  // 2^64 - 1 is never applied, so it cannot make every later number stale.
  EXPECT_EQ(send(udp::kSequenceEnd, 0.9), 0.0);
  EXPECT_EQ(server.stats().rejected.at("sequence_exhausted"), 1u);
  EXPECT_EQ(send(1, 0.1), 0.1);
  // The last usable number is applied; after it the session has no numbers left ...
  EXPECT_EQ(send(udp::kSequenceEnd - 1, 0.2), 0.2);
  EXPECT_EQ(send(udp::kSequenceEnd, 0.3), 0.2);
  EXPECT_EQ(send(1, 0.3), 0.2);  // stale
  EXPECT_EQ(server.stats().rejected.at("sequence_exhausted"), 2u);
  // ... and a new handshake starts the numbering again.
  ASSERT_TRUE(client.handshake());
  EXPECT_EQ(send(1, 0.3), 0.3);
  const MotorServerStats stats = server.stats();
  EXPECT_EQ(stats.applied, 3u);
  EXPECT_EQ(stats.last_applied_sequence, 1u);
  EXPECT_EQ(stats.sessions, 2u);
}

TEST(MotorServer, RefusesCommandsOfTheWrongSizeOrOutsideTheLimits) {
  MotorServer server(arm());
  EXPECT_EQ(server.joints(), 2u);
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  client.command(1, {0.1, 0.2, 0.3});
  ASSERT_TRUE(client.state().has_value());
  client.command(2, {0.01, 2.5});  // elbow above 2
  const auto refused = client.state();
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->positions, (std::vector<double>{0.0, 0.0}));  // the neutral pose, unchanged
  client.command(3, {-0.05, 0.05});
  const auto applied = client.state();
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->positions, (std::vector<double>{-0.05, 0.05}));
  const MotorServerStats stats = server.stats();
  EXPECT_EQ(stats.rejected.at("wrong_joint_count"), 1u);
  EXPECT_EQ(stats.rejected.at("out_of_limits"), 1u);
  EXPECT_EQ(stats.applied, 1u);
  EXPECT_EQ(stats.gaps, 2u);  // 1 and 2 never applied
  EXPECT_EQ(applied->status.rejected, 2u);
}

TEST(MotorServer, HoldsWhenCommandsStop) {
  MotorServerOptions o = two_joints();
  o.hold_after_s = 0.05;
  MotorServer server(o);
  server.start();
  Client client(server.port());
  ASSERT_TRUE(client.handshake());
  client.command(1, {0.1, 0.1}, 1.00);
  ASSERT_TRUE(client.state().has_value());
  client.command(2, {0.2, 0.1}, 1.01);
  const auto moving = client.state();
  ASSERT_TRUE(moving.has_value());
  EXPECT_FALSE(moving->status.holding());
  EXPECT_NEAR(moving->velocities[0], 10.0, 1e-6);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  client.heartbeat();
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
  MotorServerOptions none = two_joints();
  none.joints = 0;
  EXPECT_THROW(MotorServer{none}, Error);
  MotorServerOptions bad_address = two_joints();
  bad_address.bind_address = "localhost";
  try {
    MotorServer server(bad_address);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'localhost' is not an IPv4 address"));
  }
  MotorServerOptions mismatch = arm();
  mismatch.joints = 5;
  try {
    MotorServer server(mismatch);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("given 5 joints, but robot model 'arm' has 2 degrees of freedom"));
  }
  MotorServerOptions keyless = two_joints();
  keyless.key.reset();
  try {
    MotorServer server(keyless);
    FAIL() << "started without a key";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs the link key"));
  }
  MotorServerOptions limitless = two_joints();
  limitless.no_limits = false;
  try {
    MotorServer server(limitless);
    FAIL() << "started without limits and without being told to";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("knows no joint limits without a robot model"));
    EXPECT_THAT(e.what(), HasSubstr("--robot URDF"));
    EXPECT_THAT(e.what(), HasSubstr("--no-limits"));
  }
}
