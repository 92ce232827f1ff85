// `selfsim motor-server` as a separate process on loopback, with a fault-injecting UDP proxy
// in this process between a sender and the server: loss, reordering, duplicates,
// truncation, corrupted checksums, foreign headers and non-finite values, all seeded. The
// server must stay alive, apply strictly increasing sequence numbers only, count exactly
// the gaps, stale commands, duplicates and malformed packets (by reason) the proxy caused,
// and hold when the commands stop.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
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
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) != 1) return std::nullopt;
    std::vector<std::uint8_t> buffer(65536);
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n < 0) return std::nullopt;
    buffer.resize(static_cast<std::size_t>(n));
    return buffer;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

// What the server should make of one datagram the proxy delivered.
struct Delivered {
  std::optional<std::uint64_t> sequence;  // a valid command
  std::string malformed;                  // else the reason decode() must give
};

struct FaultCounts {
  int dropped = 0, duplicated = 0, reordered = 0, truncated = 0, corrupted = 0, foreign = 0;
};

// A UDP proxy: sender -> front -> faults -> back -> server, and the server's replies back.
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
    const std::size_t full = bytes.size() >= 28 ? udp::packet_size(udp::PacketKind::Command, read_joints(bytes)) : 0;
    if (bytes.size() < udp::kHeaderSize + udp::kChecksumSize) {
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
    } else {
      std::uint64_t seq = 0;
      for (int i = 0; i < 8; ++i) seq |= static_cast<std::uint64_t>(bytes[8 + static_cast<std::size_t>(i)]) << (8 * i);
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
    return static_cast<std::uint32_t>(b[24]) | static_cast<std::uint32_t>(b[25]) << 8 |
           static_cast<std::uint32_t>(b[26]) << 16 | static_cast<std::uint32_t>(b[27]) << 24;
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
      counts_.corrupted++;
      // A bit in the values, trailer or checksum: only the CRC can tell.
      const std::size_t at = 28 + static_cast<std::size_t>(u(rng_) * static_cast<double>(bytes.size() - 28));
      bytes[std::min(at, bytes.size() - 1)] ^= static_cast<std::uint8_t>(1u << static_cast<int>(u(rng_) * 8));
      corrupted_.insert(key(bytes));
      deliver(bytes);
      return;
    }
    if (roll < 0.22) {
      counts_.foreign++;
      if (u(rng_) < 0.5) {
        bytes[0] = 'X';
      } else {
        bytes[4] = static_cast<std::uint8_t>(udp::kProtocolVersion + 1);
        const std::uint32_t crc = udp::crc32_of(std::span<const std::uint8_t>(bytes.data(), bytes.size() - 4));
        for (int i = 0; i < 4; ++i)
          bytes[bytes.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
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
  FaultCounts counts_;
  std::size_t received_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The server's rules, applied to what the proxy delivered.
struct Expected {
  std::vector<std::uint64_t> applied;
  std::uint64_t stale = 0, duplicates = 0, gaps = 0;
  std::map<std::string, std::uint64_t> malformed;
};

Expected simulate(const std::vector<Delivered>& delivered) {
  Expected e;
  std::uint64_t last = 0;
  for (const auto& d : delivered) {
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
  ServerProcess server({"--dof", "4", "--hold-after", "0.3", "--stats-json", stats_file.string(), "--applied-log",
                        applied_file.string()});
  ASSERT_NE(server.port(), 0) << "no start line; got: '" << server.first_line() << "'";
  EXPECT_THAT(server.first_line(), HasSubstr("for 4 joints"));

  FaultProxy proxy(server.port(), 1234);
  Socket sender;
  constexpr int kCommands = 3000;
  std::size_t replies = 0;
  for (int k = 1; k <= kCommands; ++k) {
    udp::Packet p;
    p.kind = udp::PacketKind::Command;
    p.sequence = static_cast<std::uint64_t>(k);
    p.sender_time = 0.0025 * k;
    p.positions = {0.001 * k, -0.001 * k, 0.5, 0.0};
    p.guard_sequence = static_cast<std::uint64_t>((k + 3) / 4);
    if (k % 500 == 0) p.positions[2] = std::numeric_limits<double>::quiet_NaN();
    sender.send_to(proxy.port(), udp::encode(p));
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
  EXPECT_GT(faults.foreign, 5);

  // Alive, and holding once the commands have stopped for --hold-after.
  ASSERT_TRUE(server.alive());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Socket direct;
  udp::Packet heartbeat;
  heartbeat.kind = udp::PacketKind::Heartbeat;
  heartbeat.sequence = 1;
  heartbeat.joints = 4;
  direct.send_to(server.port(), udp::encode(heartbeat));
  const auto reply = direct.receive(10.0);
  ASSERT_TRUE(reply.has_value()) << "the server did not answer a heartbeat";
  const udp::DecodeResult state = udp::decode(*reply);
  ASSERT_TRUE(state.ok()) << state.detail;
  EXPECT_TRUE(state.packet.status.holding());
  EXPECT_EQ(state.packet.velocities, (std::vector<double>(4, 0.0)));

  ASSERT_EQ(server.terminate(), 0);
  std::ifstream in(stats_file);
  ASSERT_TRUE(in) << "no statistics written";
  const nlohmann::json stats = nlohmann::json::parse(in);
  const Expected expected = simulate(delivered);
  std::cout << "proxy: " << proxy.received() << " received, " << delivered.size() << " delivered, " << faults.dropped
            << " dropped, " << faults.reordered << " reordered, " << faults.duplicated << " duplicated, "
            << faults.truncated << " truncated, " << faults.corrupted << " corrupted, " << faults.foreign
            << " foreign; server: " << stats.dump() << "\n";

  // Every datagram the proxy delivered arrived (the heartbeat is the one more).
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
  EXPECT_GE(stats["holds"].get<int>(), 1);
  EXPECT_TRUE(stats["holding"].get<bool>());
  // It held the last applied command's positions.
  const std::uint64_t last = expected.applied.back();
  EXPECT_DOUBLE_EQ(stats["positions"][0].get<double>(), 0.001 * static_cast<double>(last));
}

TEST(MotorServerFaults, RefusesToStartWithoutKnowingItsJoints) {
  const std::string command = std::string(SELFSIM_CLI) + " motor-server --port 0 --duration 1 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_THAT(output, HasSubstr("give the robot (--robot URDF) or the number of joints (--dof N)"));
}

TEST(MotorServerFaults, ChecksTheRobotsJointLimits) {
  ServerProcess server(
      {"--robot", std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf", "--duration", "30"});
  ASSERT_NE(server.port(), 0) << server.first_line();
  EXPECT_THAT(server.first_line(), HasSubstr("joint limits checked"));
  Socket client;
  udp::Packet hello;
  hello.kind = udp::PacketKind::Hello;
  hello.joints = 63;
  client.send_to(server.port(), udp::encode(hello));
  const auto reply = client.receive(10.0);
  ASSERT_TRUE(reply.has_value());
  const udp::DecodeResult state = udp::decode(*reply);
  ASSERT_TRUE(state.ok()) << state.detail;
  ASSERT_FALSE(state.packet.positions.empty());
  udp::Packet far = udp::Packet{};
  far.kind = udp::PacketKind::Command;
  far.sequence = 1;
  far.positions.assign(state.packet.positions.size(), 100.0);  // beyond every limited joint of Leo
  client.send_to(server.port(), udp::encode(far));
  const auto refused = client.receive(10.0);
  ASSERT_TRUE(refused.has_value());
  const udp::DecodeResult after = udp::decode(*refused);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after.packet.positions, state.packet.positions);  // not applied
  EXPECT_EQ(after.packet.status.applied, 0u);
  EXPECT_EQ(server.terminate(), 0);
}
