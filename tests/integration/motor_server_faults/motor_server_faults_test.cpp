// `selfsim motor-server` as a separate process on loopback, with a fault-injecting UDP proxy
// in this process between a sender and the server: loss, reordering, duplicates,
// truncation, corrupted checksums and tags, foreign headers and non-finite values, all
// seeded. The server must stay alive, apply strictly increasing sequence numbers only,
// count exactly the gaps, stale commands, duplicates, malformed packets (by reason) and
// packets with a bad tag the proxy caused, and hold when the commands stop. And the
// command's own rules: a key is required, commands without it are never applied,
// --no-limits is required without --robot, and --new-key writes an owner-only key and
// never overwrites one.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <string_view>
#include <thread>

#include "../../support/datagram.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "server_process.hpp"

extern char** environ;

namespace udp = selfsim::motor_system::udp;
namespace fs = std::filesystem;
using selfsim::test_support::ServerProcess;
using ::testing::HasSubstr;

namespace {

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_motor_faults_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// The link key file the tests' servers and senders share, made once per test process.
const fs::path& key_file() {
  static const fs::path path = [] {
    const fs::path file = temp_dir() / "link.key";
    fs::remove(file);
    udp::write_new_key_file(file.string());
    return file;
  }();
  return path;
}

const udp::Key& link_key() {
  static const udp::Key key = udp::Key::load(key_file().string());
  return key;
}

// `selfsim ARGS` run to its end: its exit status and what it printed (stdout and stderr).
std::pair<int, std::string> run_cli(const std::string& args) {
  const std::string command = std::string(SELFSIM_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string output;
  char buffer[512];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

// A UDP socket on loopback, closed with it.
class Socket {
 public:
  Socket() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const int buffer = 4 << 20;  // room for bursts (capped by net.core.rmem_max)
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
    sockaddr_in a = loopback(0);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  void send_to(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    const sockaddr_in to = loopback(port);
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  // A datagram within `timeout_s`, or nothing.
  std::optional<std::vector<std::uint8_t>> receive(double timeout_s) const {
    return selfsim::test_support::receive_datagram(fd_, timeout_s);
  }
  // Says hello to `port` and takes the welcome: the session, or nothing within `timeout_s`.
  std::optional<udp::Session> handshake(std::uint16_t port, std::uint32_t joints, udp::Packet* welcome = nullptr,
                                        double timeout_s = 10.0) const {
    const udp::Handshake handshake(link_key());
    send_to(port, handshake.hello(joints, 1, 0.0));
    const auto bytes = receive(timeout_s);
    if (!bytes) return std::nullopt;
    const udp::DecodeResult d = udp::decode(*bytes);
    if (!d.ok()) return std::nullopt;
    const udp::Handshake::Result r = handshake.accept(*bytes, d.packet);
    if (r.outcome != udp::Handshake::Outcome::Accepted) return std::nullopt;
    if (welcome) *welcome = d.packet;
    return r.session;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

// What the server should make of one datagram the proxy delivered.
struct Delivered {
  std::optional<std::uint64_t> sequence;  // a valid command
  bool hello = false;                     // the handshake
  bool bad_tag = false;                   // well-formed, but its tag was changed
  std::string malformed;                  // else the reason decode() must give
};

struct FaultCounts {
  int dropped = 0, duplicated = 0, reordered = 0, truncated = 0, corrupted = 0, corrupted_tags = 0, foreign = 0;
};

// A UDP proxy: sender -> front -> faults -> back -> server, and the server's replies back.
// The first datagram (the sender's hello) passes untouched, so the session is the back
// socket's.
class FaultProxy {
 public:
  FaultProxy(std::uint16_t server_port, std::uint64_t seed) : server_port_(server_port), rng_(seed) {
    thread_ = std::thread([this] { run(); });
  }
  ~FaultProxy() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;

  [[nodiscard]] std::uint16_t port() const { return front_.port(); }
  // Releases what it still holds back and returns everything delivered, in order.
  std::vector<Delivered> finish() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    while (!held_.empty()) {
      deliver(held_.front().bytes);
      held_.pop_front();
    }
    return delivered_;
  }
  [[nodiscard]] const FaultCounts& counts() const { return counts_; }
  // Datagrams it got from the sender (after finish()).
  [[nodiscard]] std::size_t received() const { return received_; }

 private:
  struct Held {
    std::vector<std::uint8_t> bytes;
    int release_after = 0;  // datagrams to forward first
  };

  void deliver(const std::vector<std::uint8_t>& bytes) {
    back_.send_to(server_port_, bytes);
    Delivered d;
    const std::size_t full = bytes.size() >= 36 ? udp::packet_size(udp::PacketKind::Command, read_joints(bytes)) : 0;
    if (delivered_.empty()) {
      d.hello = true;
    } else if (bytes.size() < udp::kHeaderSize + udp::kChecksumSize + udp::kTagSize) {
      d.malformed = "too_short";
    } else if (bytes[0] != 'S') {
      d.malformed = "bad_magic";
    } else if (bytes[4] != udp::kProtocolVersion) {
      d.malformed = "bad_version";
    } else if (bytes.size() != full) {
      d.malformed = "length_mismatch";
    } else if (corrupted_.count(key(bytes))) {
      d.malformed = "bad_checksum";
    } else if (non_finite_.count(key(bytes))) {
      d.malformed = "non_finite";
    } else if (bad_tags_.count(key(bytes))) {
      d.bad_tag = true;
    } else {
      std::uint64_t seq = 0;
      for (int i = 0; i < 8; ++i) seq |= static_cast<std::uint64_t>(bytes[16 + static_cast<std::size_t>(i)]) << (8 * i);
      d.sequence = seq;
    }
    delivered_.push_back(std::move(d));
  }
  // Identifies a datagram by its size and a hash of its bytes (not a CRC of them: the CRC
  // of a message followed by its own CRC is the same for every message).
  static std::pair<std::size_t, std::size_t> key(const std::vector<std::uint8_t>& bytes) {
    return {bytes.size(),
            std::hash<std::string_view>{}(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()))};
  }
  static std::uint32_t read_joints(const std::vector<std::uint8_t>& b) {
    return static_cast<std::uint32_t>(b[32]) | static_cast<std::uint32_t>(b[33]) << 8 |
           static_cast<std::uint32_t>(b[34]) << 16 | static_cast<std::uint32_t>(b[35]) << 24;
  }

  // One datagram from the sender, through the faults.
  void forward(std::vector<std::uint8_t> bytes) {
    // Release what was held back long enough (reordering).
    for (auto it = held_.begin(); it != held_.end();) {
      if (--it->release_after <= 0) {
        deliver(it->bytes);
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    if (delivered_.empty() && held_.empty()) {  // the hello
      deliver(bytes);
      return;
    }
    if (is_non_finite(bytes)) non_finite_.insert(key(bytes));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double roll = u(rng_);
    if (roll < 0.05) {
      counts_.dropped++;
      return;
    }
    if (roll < 0.10) {
      counts_.reordered++;
      held_.push_back({bytes, 1 + static_cast<int>(u(rng_) * 4)});
      return;
    }
    if (roll < 0.15) {
      counts_.duplicated++;
      deliver(bytes);
      if (u(rng_) < 0.5) {
        deliver(bytes);  // right after: a duplicate of the last applied
      } else {
        held_.push_back({bytes, 2 + static_cast<int>(u(rng_) * 5)});  // later: stale by then
      }
      return;
    }
    if (roll < 0.18) {
      counts_.truncated++;
      bytes.resize(static_cast<std::size_t>(u(rng_) * static_cast<double>(bytes.size())));
      deliver(bytes);
      return;
    }
    if (roll < 0.21) {
      // A bit in the values, trailer, checksum or tag: only the CRC can tell, or for the
      // tag only the key.
      const std::size_t at =
          std::min(36 + static_cast<std::size_t>(u(rng_) * static_cast<double>(bytes.size() - 36)), bytes.size() - 1);
      bytes[at] ^= static_cast<std::uint8_t>(1u << static_cast<int>(u(rng_) * 8));
      if (at >= bytes.size() - udp::kTagSize) {
        counts_.corrupted_tags++;
        // Still well-formed: a NaN in it is what decode() refuses first.
        (is_non_finite(bytes) ? non_finite_ : bad_tags_).insert(key(bytes));
      } else {
        counts_.corrupted++;
        corrupted_.insert(key(bytes));
      }
      deliver(bytes);
      return;
    }
    if (roll < 0.22) {
      counts_.foreign++;
      if (u(rng_) < 0.5) {
        bytes[0] = 'X';
      } else {
        bytes[4] = static_cast<std::uint8_t>(udp::kProtocolVersion + 1);
        const std::size_t at = bytes.size() - udp::kTagSize - udp::kChecksumSize;
        const std::uint32_t crc = udp::crc32_of(std::span<const std::uint8_t>(bytes.data(), at));
        for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
      }
      deliver(bytes);
      return;
    }
    deliver(bytes);
  }
  static bool is_non_finite(const std::vector<std::uint8_t>& bytes) {
    const udp::DecodeResult d = udp::decode(bytes);
    return d.error == udp::PacketError::NonFinite;
  }

  void run() {
    sockaddr_in sender{};
    bool have_sender = false;
    std::vector<std::uint8_t> buffer;
    std::vector<std::uint8_t> reply(65536);
    while (!stop_.load()) {
      pollfd p[2] = {{front_.fd(), POLLIN, 0}, {back_.fd(), POLLIN, 0}};
      if (::poll(p, 2, 10) <= 0) continue;
      if (p[0].revents & POLLIN) {
        buffer.resize(65536);
        socklen_t n = sizeof sender;
        const ssize_t got =
            ::recvfrom(front_.fd(), buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&sender), &n);
        if (got >= 0) {
          have_sender = true;
          received_++;
          buffer.resize(static_cast<std::size_t>(got));
          forward(buffer);
        }
      }
      if (p[1].revents & POLLIN) {
        const ssize_t got = ::recv(back_.fd(), reply.data(), reply.size(), 0);
        if (got >= 0 && have_sender) {
          ::sendto(front_.fd(), reply.data(), static_cast<std::size_t>(got), 0,
                   reinterpret_cast<const sockaddr*>(&sender), sizeof sender);
        }
      }
    }
  }

  Socket front_;
  Socket back_;
  std::uint16_t server_port_;
  std::mt19937_64 rng_;
  std::deque<Held> held_;
  std::vector<Delivered> delivered_;
  std::set<std::pair<std::size_t, std::size_t>> corrupted_;  // key() of what it corrupted
  std::set<std::pair<std::size_t, std::size_t>> non_finite_;
  std::set<std::pair<std::size_t, std::size_t>> bad_tags_;
  FaultCounts counts_;
  std::size_t received_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The server's rules, applied to what the proxy delivered.
struct Expected {
  std::vector<std::uint64_t> applied;
  std::uint64_t stale = 0, duplicates = 0, gaps = 0, bad_tags = 0;
  std::map<std::string, std::uint64_t> malformed;
};

Expected simulate(const std::vector<Delivered>& delivered) {
  Expected e;
  std::uint64_t last = 0;
  for (const auto& d : delivered) {
    if (d.hello) continue;
    if (d.bad_tag) {
      e.bad_tags++;
      continue;
    }
    if (!d.sequence) {
      e.malformed[d.malformed]++;
      continue;
    }
    const std::uint64_t s = *d.sequence;
    if (!e.applied.empty() && s == last) {
      e.duplicates++;
    } else if (s <= last) {
      e.stale++;
    } else {
      e.gaps += s - last - 1;
      last = s;
      e.applied.push_back(s);
    }
  }
  return e;
}

std::vector<std::uint64_t> read_applied_log(const fs::path& file) {
  std::vector<std::uint64_t> out;
  std::ifstream in(file);
  std::uint64_t s;
  while (in >> s) out.push_back(s);
  return out;
}

}  // namespace

TEST(MotorServerFaults, SurvivesLossReorderingDuplicatesAndGarbageAndCountsThemExactly) {
  const fs::path dir = temp_dir();
  const fs::path stats_file = dir / "stats.json";
  const fs::path applied_file = dir / "applied.log";
  ServerProcess server({"--dof", "4", "--no-limits", "--key", key_file().string(), "--hold-after", "0.3",
                        "--stats-json", stats_file.string(), "--applied-log", applied_file.string()});
  ASSERT_NE(server.port(), 0) << "no start line; got: '" << server.first_line() << "'";
  EXPECT_THAT(server.first_line(), HasSubstr("for 4 joints (no joint limits: --no-limits)"));

  FaultProxy proxy(server.port(), 1234);
  Socket sender;
  const std::optional<udp::Session> session = sender.handshake(proxy.port(), 4);
  ASSERT_TRUE(session.has_value()) << "no welcome through the proxy";
  constexpr int kCommands = 3000;
  std::size_t replies = 0;
  for (int k = 1; k <= kCommands; ++k) {
    udp::Packet p;
    p.kind = udp::PacketKind::Command;
    p.session = session->id;
    p.sequence = static_cast<std::uint64_t>(k);
    p.sender_time = 0.0025 * k;
    p.positions = {0.001 * k, -0.001 * k, 0.5, 0.0};
    p.guard_sequence = static_cast<std::uint64_t>((k + 3) / 4);
    if (k % 500 == 0) p.positions[2] = std::numeric_limits<double>::quiet_NaN();
    sender.send_to(proxy.port(), udp::encode_sealed(p, session->key));
    // Paced so no socket buffer overflows: every loss here is the proxy's doing.
    std::this_thread::sleep_for(std::chrono::microseconds(150));
    while (sender.receive(0.0)) ++replies;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::vector<Delivered> delivered = proxy.finish();
  while (sender.receive(0.2)) ++replies;
  EXPECT_GT(replies, kCommands / 2u);
  const FaultCounts& faults = proxy.counts();
  EXPECT_GT(faults.dropped, 50);
  EXPECT_GT(faults.reordered, 50);
  EXPECT_GT(faults.duplicated, 50);
  EXPECT_GT(faults.truncated, 30);
  EXPECT_GT(faults.corrupted, 30);
  EXPECT_GT(faults.corrupted_tags, 5);
  EXPECT_GT(faults.foreign, 5);

  // Alive, and holding once the commands have stopped for --hold-after (a welcome says).
  ASSERT_TRUE(server.alive());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Socket direct;
  udp::Packet welcome;
  ASSERT_TRUE(direct.handshake(server.port(), 4, &welcome).has_value()) << "the server did not answer a hello";
  EXPECT_TRUE(welcome.status.holding());
  EXPECT_EQ(welcome.velocities, (std::vector<double>(4, 0.0)));

  ASSERT_EQ(server.terminate(), 0);
  std::ifstream in(stats_file);
  ASSERT_TRUE(in) << "no statistics written";
  const nlohmann::json stats = nlohmann::json::parse(in);
  const Expected expected = simulate(delivered);
  std::cout << "proxy: " << proxy.received() << " received, " << delivered.size() << " delivered, " << faults.dropped
            << " dropped, " << faults.reordered << " reordered, " << faults.duplicated << " duplicated, "
            << faults.truncated << " truncated, " << faults.corrupted << " corrupted, " << faults.foreign
            << " foreign; server: " << stats.dump() << "\n";

  // Every datagram the proxy delivered arrived (the direct hello is the one more).
  ASSERT_EQ(stats["received"].get<std::size_t>(), delivered.size() + 1) << "the kernel dropped datagrams";
  const std::vector<std::uint64_t> applied = read_applied_log(applied_file);
  for (std::size_t i = 1; i < applied.size(); ++i) ASSERT_LT(applied[i - 1], applied[i]) << "at " << i;
  EXPECT_EQ(applied, expected.applied);
  EXPECT_EQ(stats["applied"], expected.applied.size());
  EXPECT_EQ(stats["stale"], expected.stale);
  EXPECT_EQ(stats["duplicates"], expected.duplicates);
  EXPECT_EQ(stats["gaps"], expected.gaps);
  EXPECT_GT(expected.stale, 0u);
  EXPECT_GT(expected.duplicates, 0u);
  EXPECT_GT(expected.gaps, 0u);
  for (const auto& reason :
       {"too_short", "length_mismatch", "bad_checksum", "bad_magic", "bad_version", "non_finite"}) {
    const std::uint64_t want = expected.malformed.count(reason) ? expected.malformed.at(reason) : 0;
    EXPECT_EQ(stats["malformed"][reason].get<std::uint64_t>(), want) << reason;
  }
  EXPECT_GT(expected.malformed.at("bad_checksum"), 0u);
  EXPECT_EQ(stats["unauthenticated"]["bad_tag"].get<std::uint64_t>(), expected.bad_tags);
  EXPECT_EQ(stats["unauthenticated"]["unknown_session"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(stats["unauthenticated"]["wrong_sender"].get<std::uint64_t>(), 0u);
  EXPECT_GT(expected.bad_tags, 0u);
  EXPECT_EQ(stats["sessions"], 1);
  EXPECT_GE(stats["holds"].get<int>(), 1);
  EXPECT_TRUE(stats["holding"].get<bool>());
  // It held the last applied command's positions.
  const std::uint64_t last = expected.applied.back();
  EXPECT_DOUBLE_EQ(stats["positions"][0].get<double>(), 0.001 * static_cast<double>(last));
}

TEST(MotorServerFaults, RefusesToStartWithoutKnowingItsJoints) {
  const auto [status, output] = run_cli("motor-server --port 0 --duration 1");
  EXPECT_EQ(status, 1);
  EXPECT_THAT(output, HasSubstr("give the robot (--robot URDF) or the number of joints (--dof N)"));
}

TEST(MotorServerFaults, ChecksTheRobotsJointLimits) {
  ServerProcess server({"--robot", std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf", "--key",
                        key_file().string(), "--duration", "30"});
  ASSERT_NE(server.port(), 0) << server.first_line();
  EXPECT_THAT(server.first_line(), HasSubstr("joint limits checked"));
  Socket client;
  udp::Packet state;
  const std::optional<udp::Session> session = client.handshake(server.port(), 63, &state);
  ASSERT_TRUE(session.has_value());
  ASSERT_FALSE(state.positions.empty());
  udp::Packet far = udp::Packet{};
  far.kind = udp::PacketKind::Command;
  far.session = session->id;
  far.sequence = 1;
  far.positions.assign(state.positions.size(), 100.0);  // beyond every limited joint of Leo
  client.send_to(server.port(), udp::encode_sealed(far, session->key));
  const auto refused = client.receive(10.0);
  ASSERT_TRUE(refused.has_value());
  const udp::DecodeResult after = udp::decode(*refused);
  ASSERT_TRUE(after.ok());
  EXPECT_TRUE(udp::authentic(*refused, session->key));
  EXPECT_EQ(after.packet.positions, state.positions);  // not applied
  EXPECT_EQ(after.packet.status.applied, 0u);
  EXPECT_EQ(after.packet.status.rejected, 1u);
  EXPECT_EQ(server.terminate(), 0);
}

TEST(MotorServerFaults, NeverAppliesACommandFromAProcessWithoutTheKey) {
  const fs::path dir = temp_dir();
  const fs::path stats_file = dir / "unauthenticated_stats.json";
  const fs::path applied_file = dir / "unauthenticated_applied.log";
  ServerProcess server({"--dof", "2", "--no-limits", "--key", key_file().string(), "--stats-json", stats_file.string(),
                        "--applied-log", applied_file.string()});
  ASSERT_NE(server.port(), 0) << server.first_line();
  // A legitimate driver opens a session, so there is one to attack.
  Socket driver;
  const std::optional<udp::Session> session = driver.handshake(server.port(), 2);
  ASSERT_TRUE(session.has_value());
  udp::Packet heartbeat;
  heartbeat.kind = udp::PacketKind::Heartbeat;
  heartbeat.session = session->id;
  driver.send_to(server.port(), udp::encode_sealed(heartbeat, session->key));
  ASSERT_TRUE(driver.receive(10.0).has_value());

  // Crafted commands with a valid CRC from a raw socket: every sequence number, with no
  // session, the driver's session id, and tags that are not the session key's.
  Socket raw;
  int sent = 0;
  for (std::uint64_t id : {std::uint64_t{0}, session->id}) {
    for (std::uint64_t sequence :
         {std::uint64_t{1}, std::uint64_t{7}, std::uint64_t{1} << 40, udp::kSequenceEnd - 1, udp::kSequenceEnd}) {
      udp::Packet p;
      p.kind = udp::PacketKind::Command;
      p.session = id;
      p.sequence = sequence;
      p.positions = {1.0, -1.0};
      raw.send_to(server.port(), udp::encode(p));
      raw.send_to(server.port(), udp::encode_sealed(p, udp::Key::generate()));
      sent += 2;
    }
  }
  EXPECT_FALSE(raw.receive(0.3).has_value());  // never answered
  ASSERT_EQ(server.terminate(), 0);
  EXPECT_TRUE(read_applied_log(applied_file).empty());
  std::ifstream in(stats_file);
  const nlohmann::json stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["applied"], 0);
  EXPECT_EQ(stats["unauthenticated_total"], sent);
  EXPECT_EQ(stats["unauthenticated"]["unknown_session"], sent / 2);
  EXPECT_EQ(stats["unauthenticated"]["bad_tag"], sent / 2);
  EXPECT_EQ(stats["positions"], nlohmann::json::array({0.0, 0.0}));
}

TEST(MotorServerFaults, WithoutARobotItNeedsNoLimitsSaidExplicitly) {
  const std::string key = key_file().string();
  const auto [status, output] = run_cli("motor-server --port 0 --dof 2 --key " + key + " --duration 1");
  EXPECT_EQ(status, 1);
  EXPECT_THAT(output, HasSubstr("without --robot URDF it knows no joint limits"));
  EXPECT_THAT(output, HasSubstr("give --robot URDF, or --no-limits"));
  ServerProcess server({"--dof", "2", "--no-limits", "--key", key, "--duration", "5"});
  EXPECT_NE(server.port(), 0) << server.first_line();
  EXPECT_THAT(server.first_line(), HasSubstr("no joint limits: --no-limits"));
  EXPECT_EQ(server.terminate(), 0);
  // --no-limits contradicts --robot.
  const auto [both, both_output] =
      run_cli("motor-server --port 0 --no-limits --key " + key + " --robot " + std::string(SELFSIM_SOURCE_DIR) +
              "/configs/robots/leo/leo.urdf --duration 1");
  EXPECT_NE(both, 0);
  EXPECT_THAT(both_output, HasSubstr("excludes"));
}

TEST(MotorServerFaults, NeedsAKeyFileOfTheRightFormatAndPermissions) {
  const fs::path dir = temp_dir();
  const auto [status, output] = run_cli("motor-server --port 0 --dof 2 --no-limits --duration 1");
  EXPECT_EQ(status, 1);
  EXPECT_THAT(output, HasSubstr("give the link key (--key FILE)"));
  EXPECT_THAT(output, HasSubstr("--new-key FILE"));

  const fs::path wide = dir / "wide.key";
  fs::remove(wide);
  fs::copy_file(key_file(), wide);
  fs::permissions(wide,
                  fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  const auto [wide_status, wide_output] =
      run_cli("motor-server --port 0 --dof 2 --no-limits --duration 1 --key " + wide.string());
  EXPECT_EQ(wide_status, 1);
  EXPECT_THAT(wide_output, HasSubstr("wide.key' has permissions 0644, wider than 0600"));

  const fs::path short_key = dir / "short.key";
  fs::remove(short_key);
  std::ofstream(short_key) << "# too short\n0011223344\n";
  fs::permissions(short_key, fs::perms::owner_read | fs::perms::owner_write);
  const auto [short_status, short_output] =
      run_cli("motor-server --port 0 --dof 2 --no-limits --duration 1 --key " + short_key.string());
  EXPECT_EQ(short_status, 1);
  EXPECT_THAT(short_output, HasSubstr("short.key' line 2: expected 64 hexadecimal digits (a 32-byte key), found 10"));
}

TEST(MotorServerFaults, NewKeyIsOwnerOnlyAndNeverOverwritten) {
  const fs::path file = temp_dir() / "new.key";
  fs::remove(file);
  const auto [status, output] = run_cli("motor-server --new-key " + file.string());
  EXPECT_EQ(status, 0) << output;
  EXPECT_THAT(output, HasSubstr("wrote a new link key to " + file.string() + " (mode 0600)"));
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NO_THROW((void)udp::Key::load(file.string()));

  const auto [again, again_output] = run_cli("motor-server --new-key " + file.string());
  EXPECT_EQ(again, 1);
  EXPECT_THAT(again_output, HasSubstr("refusing to overwrite '" + file.string() + "'"));
  std::ifstream after(file);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after)), std::istreambuf_iterator<char>()), text);

  // A server with the new key takes a driver with it.
  ServerProcess server({"--dof", "2", "--no-limits", "--key", file.string(), "--duration", "10"});
  ASSERT_NE(server.port(), 0) << server.first_line();
  Socket client;
  EXPECT_FALSE(client.handshake(server.port(), 2, nullptr, 0.3).has_value());  // link_key() is another key
  const udp::Handshake handshake(udp::Key::load(file.string()));
  client.send_to(server.port(), handshake.hello(2, 1, 0.0));
  const auto reply = client.receive(10.0);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(handshake.accept(*reply, udp::decode(*reply).packet).outcome, udp::Handshake::Outcome::Accepted);
  EXPECT_EQ(server.terminate(), 0);
}
