// bench_udp: the UDP motor path on loopback at 4x upsampling, against a MotorServer in this
// process (its own thread) that knows the robot model (limits checked), with a fresh link
// key in a temporary folder (docs/motor_protocol.md).
//   UdpRoundTrip/DOF: after one hello/welcome handshake, what the driver's link thread does
//     per packet, back to back: take the next upsampled point (SegmentUpsampler over guarded
//     commands), encode and seal a command packet with the session key, send it, wait for
//     the server's state packet, decode it and check its tag. Time per iteration is one
//     round trip; p50/p99/max are per round trip.
//   DriverLink/DOF: actuator.udp_motor itself (the plugin, given the key file), ticked at
//     100 Hz on the real clock for 2 s with a guarded command each tick: the round trips
//     its link thread measured (command sent -> the state that applied it received), and
//     its late sends.
//   Encode/Decode: the protocol alone.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <thread>

#include "selfsim/events/event_log.hpp"
#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/motor_system/motor_server.hpp"
#include "selfsim/motor_system/segment_upsampler.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/robot/joint_state.hpp"

namespace {

using namespace selfsim;
namespace udp = motor_system::udp;
using Clock = std::chrono::steady_clock;
constexpr double kDt = 0.01;

// A serial chain of `dof` revolute joints without geometry: the guard checks limits only,
// which keeps command generation out of the way.
std::string chain_urdf(int dof) {
  std::string xml = "<robot name=\"chain\"><link name=\"l0\"/>";
  for (int i = 1; i <= dof; ++i) {
    xml += "<link name=\"l" + std::to_string(i) + "\"/><joint name=\"j" + std::to_string(i) +
           "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" + std::to_string(i) +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" velocity=\"10\" " + "effort=\"1\"/></joint>";
  }
  return xml + "</robot>";
}

// The guard's options for an upsampling driver: velocities checked for its time law's peak
// (actuator.udp_motor refuses commands checked for less).
guard::GuardOptions upsampling_guard() {
  guard::GuardOptions options;
  options.velocity_peak_factor = guard::kTimeLawPeakFactor;
  return options;
}

// One period of a sine on every joint, as guarded commands: it ends where it starts, so
// the list can be played again and again.
std::vector<guard::GuardedCommand> sine_commands(const robot::RobotModel& model, int ticks) {
  guard::CollisionGuard guard(model, guard::adjacent_pairs(model), upsampling_guard());
  const auto n = static_cast<Eigen::Index>(model.dof());
  if (!guard.start(Eigen::VectorXd::Zero(n)).ok()) throw Error("bench: the guard refused the start pose");
  std::vector<guard::GuardedCommand> out;
  for (int k = 1; k <= ticks; ++k) {
    Eigen::VectorXd q(n);
    for (Eigen::Index j = 0; j < n; ++j) q[j] = 0.5 * std::sin(2.0 * M_PI * k / ticks + 0.1 * static_cast<double>(j));
    q -= Eigen::VectorXd::NullaryExpr(n, [](Eigen::Index j) { return 0.5 * std::sin(0.1 * static_cast<double>(j)); });
    if (k == ticks) q.setZero();
    out.push_back(guard.submit(q, kDt).command);
  }
  return out;
}

// A folder of this process's own (mkdtemp: mode 0700) holding a fresh link key file (mode
// 0600, udp::write_new_key_file), removed with everything in it when it goes.
class ScratchDir {
 public:
  ScratchDir() {
    std::string path = (std::filesystem::temp_directory_path() / "selfsim_bench_udp_XXXXXX").string();
    if (::mkdtemp(path.data()) == nullptr) throw Error("bench: cannot make a temporary folder like " + path);
    path_ = path;
    try {
      udp::write_new_key_file(key_file());
    } catch (...) {
      std::error_code ignored;
      std::filesystem::remove_all(path_, ignored);
      throw;
    }
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::string key_file() const { return (path_ / "link.key").string(); }

 private:
  std::filesystem::path path_;
};

int connect_to(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  return fd;
}

void report_percentiles(benchmark::State& state, std::vector<double>& samples_us) {
  if (samples_us.empty()) return;
  std::sort(samples_us.begin(), samples_us.end());
  auto at = [&](double q) {
    return samples_us[static_cast<std::size_t>(q * static_cast<double>(samples_us.size() - 1))];
  };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = samples_us.back();
}

// The driver's end of the handshake on a connected socket: hellos every 0.1 s until a
// welcome to one of them verifies (at most 1 s). The session, or nothing.
std::optional<udp::Session> open_session(int fd, const udp::Key& key, std::uint32_t joints) {
  const udp::Handshake handshake(key);
  std::vector<std::uint8_t> in(65536);
  const auto epoch = Clock::now();
  const auto deadline = epoch + std::chrono::seconds(1);
  std::uint64_t hello_sequence = 0;
  while (Clock::now() < deadline) {
    const std::vector<std::uint8_t> hello =
        handshake.hello(joints, ++hello_sequence, std::chrono::duration<double>(Clock::now() - epoch).count());
    (void)::send(fd, hello.data(), hello.size(), 0);
    const auto resend_at = std::min(Clock::now() + std::chrono::milliseconds(100), deadline);
    while (Clock::now() < resend_at) {
      pollfd p{fd, POLLIN, 0};
      const auto wait = std::chrono::ceil<std::chrono::milliseconds>(resend_at - Clock::now()).count();
      if (::poll(&p, 1, static_cast<int>(wait)) != 1) break;
      const ssize_t n = ::recv(fd, in.data(), in.size(), 0);
      if (n <= 0) continue;
      const std::span<const std::uint8_t> datagram(in.data(), static_cast<std::size_t>(n));
      const udp::DecodeResult decoded = udp::decode(datagram);
      if (!decoded.ok()) continue;
      udp::Handshake::Result result = handshake.accept(datagram, decoded.packet);
      if (result.outcome == udp::Handshake::Outcome::Accepted) return std::move(result.session);
    }
  }
  return std::nullopt;
}

void UdpRoundTrip(benchmark::State& state) {
  const int dof = static_cast<int>(state.range(0));
  const auto model =
      std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(chain_urdf(dof), "chain.urdf", {}));
  const std::vector<guard::GuardedCommand> commands = sine_commands(*model, 400);
  const ScratchDir scratch;
  const udp::Key key = udp::Key::load(scratch.key_file());
  motor_system::MotorServerOptions options;
  options.port = 0;
  options.model = model;
  options.joints = model->dof();
  options.key = key;
  options.initial_positions.assign(model->dof(), 0.0);  // where the upsampler starts
  options.hold_after_s = 60.0;
  motor_system::MotorServer server(options);
  server.start();
  const int fd = connect_to(server.port());
  const std::optional<udp::Session> session = open_session(fd, key, static_cast<std::uint32_t>(model->dof()));
  if (!session) {
    ::close(fd);
    state.SkipWithError("no welcome from the server within 1 s");
    return;
  }

  motor_system::UpsamplerOptions up;
  up.upsample = 4;
  motor_system::SegmentUpsampler upsampler(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model->dof())), up);
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> in(65536);
  std::vector<double> round_trips_us;
  round_trips_us.reserve(1 << 20);
  std::size_t next_command = 0;
  std::uint64_t sequence = 0;
  // The upsampler's clock: one sample period per round trip, a new command every fourth
  // (the tick rate), arriving as the driver's tick hands it over.
  double t = 0.0;
  std::uint64_t periods = 0;
  auto advance = [&] {
    if (periods % 4 == 0) {
      (void)upsampler.push(commands[next_command], t, kDt);
      next_command = (next_command + 1) % commands.size();
    }
    ++periods;
    t += kDt / 4;
  };
  for (auto _ : state) {
    const auto begin = Clock::now();
    std::optional<motor_system::UpsampledPoint> point = upsampler.next(t);
    while (!point) {
      advance();
      point = upsampler.next(t);
    }
    udp::Packet command;
    command.kind = udp::PacketKind::Command;
    command.session = session->id;
    command.sequence = ++sequence;
    command.sender_time = point->time;
    command.positions.assign(point->positions.data(), point->positions.data() + point->positions.size());
    command.guard_sequence = point->guard_sequence;
    udp::encode_sealed(command, session->key, out);
    if (::send(fd, out.data(), out.size(), 0) != static_cast<ssize_t>(out.size())) {
      state.SkipWithError("send failed");
      break;
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) {
      state.SkipWithError("no state from the server within 1 s");
      break;
    }
    const ssize_t n = ::recv(fd, in.data(), in.size(), 0);
    if (n <= 0) {
      state.SkipWithError("recv failed");
      break;
    }
    const std::span<const std::uint8_t> datagram(in.data(), static_cast<std::size_t>(n));
    const udp::DecodeResult reply = udp::decode(datagram);
    if (!reply.ok() || reply.packet.session != session->id || !udp::authentic(datagram, session->key)) {
      state.SkipWithError("the server's reply is not an authentic state of the session");
      break;
    }
    if (reply.packet.status.applied_sequence != sequence) {
      state.SkipWithError("the server's state does not answer the command");
      break;
    }
    benchmark::DoNotOptimize(reply.packet.positions.data());
    round_trips_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - begin).count());
  }
  ::close(fd);
  report_percentiles(state, round_trips_us);
  state.counters["command_bytes"] = static_cast<double>(udp::packet_size(udp::PacketKind::Command, dof));
  state.counters["state_bytes"] = static_cast<double>(udp::packet_size(udp::PacketKind::State, dof));
}
BENCHMARK(UdpRoundTrip)->Arg(6)->Arg(63)->UseRealTime()->Unit(benchmark::kMicrosecond);

void DriverLink(benchmark::State& state) {
  const int dof = static_cast<int>(state.range(0));
  const std::string urdf = chain_urdf(dof);
  const ScratchDir scratch;
  const auto urdf_file = scratch.path() / "chain.urdf";
  std::ofstream(urdf_file) << urdf;
  const auto model_ptr = std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(urdf, "chain.urdf", {}));
  const robot::RobotModel& model = *model_ptr;

  motor_system::MotorServerOptions options;
  options.port = 0;
  options.model = model_ptr;
  options.joints = model.dof();
  options.key = udp::Key::load(scratch.key_file());
  motor_system::MotorServer server(options);
  server.start();

  Registry registry;
  try {
    PluginLoader(registry).load(std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_udp_motor.so");
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  nlohmann::json last_stats;
  for (auto _ : state) {
    Bus bus;
    Services services;
    EventLog log;
    log.keep_in_memory();
    const std::string name = "motors";
    ComponentArgs args;
    args.name = name;
    args.type = "actuator.udp_motor";
    args.robot.model_path = urdf_file.string();
    for (const auto& spec : registry.find(args.type)->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    args.params.set("port", static_cast<std::int64_t>(server.port()));
    args.params.set("key", scratch.key_file());
    args.params.set("upsample", std::int64_t{4});
    args.params.set("stats_every_s", kDt);
    auto component = registry.create(args);
    auto commands = bus.produce<guard::GuardedCommand>("motor_system", "motor.commands");
    Setup setup(bus, services, name);
    component->configure(setup);
    auto joint_state = bus.consume<robot::JointState>("bench", "robot.joint_state");
    component->start();
    guard::CollisionGuard guard(model, guard::adjacent_pairs(model), upsampling_guard());
    (void)guard.start(joint_state.latest()->positions);
    const Eigen::VectorXd q0 = joint_state.latest()->positions;
    const auto epoch = Clock::now();
    for (std::uint64_t k = 0; k < 200; ++k) {
      Eigen::VectorXd q = q0;
      q.array() += 0.3 * std::sin(2.0 * M_PI * static_cast<double>(k) / 100.0);
      commands.publish(guard.submit(q, kDt).command);
      bus.begin_tick(k);
      TickContext tick(static_cast<double>(k) * kDt, kDt, k, log, name);
      component->tick(tick);
      std::this_thread::sleep_until(epoch + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(static_cast<double>(k + 1) * kDt)));
    }
    for (const auto& e : log.events()) {
      if (e.type == "udp_motor_stats") last_stats = e.payload;
    }
    component->stop();
  }
  if (last_stats.is_null()) {
    state.SkipWithError("the driver emitted no udp_motor_stats");
    return;
  }
  if (last_stats["refused_commands"].get<std::uint64_t>() > 0 ||
      last_stats["commands_sent"].get<std::uint64_t>() == 0) {
    state.SkipWithError("the driver refused the guarded commands or sent none");
    return;
  }
  state.counters["rtt_mean_us"] = last_stats["rtt_mean_us"].get<double>();
  state.counters["rtt_max_us"] = last_stats["rtt_max_us"].get<double>();
  state.counters["commands_sent"] = last_stats["commands_sent"].get<double>();
  state.counters["late_sends"] = last_stats["late_sends"].get<double>();
  state.counters["skipped_samples"] = last_stats["skipped_samples"].get<double>();
}
BENCHMARK(DriverLink)->Arg(63)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

void Encode(benchmark::State& state) {
  udp::Packet p;
  p.kind = udp::PacketKind::Command;
  p.positions.assign(static_cast<std::size_t>(state.range(0)), 0.25);
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    p.sequence++;
    udp::encode(p, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(Encode)->Arg(63);

void Decode(benchmark::State& state) {
  udp::Packet p;
  p.kind = udp::PacketKind::State;
  p.positions.assign(static_cast<std::size_t>(state.range(0)), 0.25);
  p.velocities.assign(static_cast<std::size_t>(state.range(0)), 0.0);
  const std::vector<std::uint8_t> bytes = udp::encode(p);
  for (auto _ : state) {
    udp::DecodeResult d = udp::decode(bytes);
    benchmark::DoNotOptimize(d.packet.positions.data());
  }
}
BENCHMARK(Decode)->Arg(63);

}  // namespace

BENCHMARK_MAIN();
