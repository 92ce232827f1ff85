#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>

#include "bvh_sensors.hpp"
#include "selfsim/log.hpp"

namespace selfsim::sensors {

namespace {

// Frames read but not yet published; beyond this the oldest are dropped and counted.
constexpr std::size_t kMaxWaitingFrames = 1000;
// A header (HIERARCHY ... "Frame Time:") longer than this (1 MiB) is not one: the connection is dropped.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

// Connects with a timeout; returns the socket or -1.
int connect_to(const std::string& host, int port, int timeout_ms) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) return -1;
  int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 && errno != EINPROGRESS) {
    ::close(fd);
    return -1;
  }
  pollfd p{fd, POLLOUT, 0};
  int error = 0;
  socklen_t length = sizeof error;
  if (::poll(&p, 1, timeout_ms) != 1 || ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) != 0 || error != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::vector<ParamSpec> BvhStreamSensor::params() {
  return {
      ParamSpec::String("host", "127.0.0.1", "IPv4 address of the motion-capture server"),
      ParamSpec::Int("port", 7001, "Its TCP port").range(1, 65535),
      ParamSpec::Json("joint_map", nlohmann::json::object(),
                      "Streamed joint -> suit segment; joints left out are dropped ({}: keep every joint's name)"),
      ParamSpec::String("units", "cm", "Length unit of the stream's offsets and positions")
          .one_of({"m", "cm", "mm", "inch"}),
      ParamSpec::String("channel", "mocap", "Bus channel for the suit readings"),
      ParamSpec::Double("stale_after_s", 0.5, "Seconds without a frame before a sensor_stale event").range(0.01, 60.0),
      ParamSpec::Double("reconnect_s", 0.5, "Seconds between connection attempts").range(0.01, 60.0)};
}

BvhStreamSensor::BvhStreamSensor(const ComponentArgs& args)
    : name_(args.name),
      host_(args.params.get_string("host")),
      port_(static_cast<int>(args.params.get_int("port"))),
      joint_map_(joint_map_from(args.params.get_json("joint_map"))),
      metres_per_unit_(mocap::units_to_metres(args.params.get_string("units"))),
      channel_(args.params.get_string("channel")),
      stale_after_s_(args.params.get_double("stale_after_s")),
      reconnect_s_(args.params.get_double("reconnect_s")) {
  in_addr probe{};
  if (::inet_pton(AF_INET, host_.c_str(), &probe) != 1) {
    throw Error("'host' must be an IPv4 address such as 127.0.0.1, not '" + host_ + "'");
  }
}

BvhStreamSensor::~BvhStreamSensor() { stop(); }

void BvhStreamSensor::configure(Setup& setup) { out_ = setup.produce<mocap::MocapFrame>(channel_); }

void BvhStreamSensor::start() {
  running_.store(true);
  reader_ = std::thread([this] { reader_loop(); });
}

void BvhStreamSensor::stop() {
  running_.store(false);
  if (reader_.joinable()) reader_.join();
}

void BvhStreamSensor::reader_loop() {
  bool was_connected = false;
  while (running_.load()) {
    int fd = connect_to(host_, port_, 200);
    if (fd < 0) {
      if (was_connected) {
        std::lock_guard lock(mutex_);
        notices_.push_back("disconnected");
      }
      was_connected = false;
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(reconnect_s_);
      while (running_.load() && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      counts_.connects++;
      notices_.push_back("connected");
    }
    was_connected = true;
    serve_connection(fd);
    ::close(fd);
    {
      std::lock_guard lock(mutex_);
      notices_.push_back("disconnected");
    }
    was_connected = false;
  }
}

void BvhStreamSensor::serve_connection(int fd) {
  std::string buffer;
  std::string header;
  bool in_header = true;
  mocap::BvhClip clip;
  std::optional<mocap::SuitMapping> mapping;
  char chunk[8192];
  while (running_.load()) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready < 0) return;
    if (ready == 0) continue;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n <= 0) {
      if (!buffer.empty() && !in_header) {
        std::lock_guard lock(mutex_);
        counts_.partial_lines++;  // the connection dropped in the middle of a line
      }
      return;
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t newline;
    while ((newline = buffer.find('\n')) != std::string::npos) {
      std::string line = buffer.substr(0, newline);
      buffer.erase(0, newline + 1);
      if (in_header) {
        header += line + "\n";
        if (line.find("Frame Time:") != std::string::npos) {
          try {
            clip = mocap::BvhClip::parse_header(header, host_ + ":" + std::to_string(port_));
            mapping.emplace(clip, joint_map_, metres_per_unit_);
            in_header = false;
          } catch (const std::exception& e) {
            log().error("{}: the stream's BVH header is unusable: {}", name_, e.what());
            std::lock_guard lock(mutex_);
            counts_.bad_headers++;
            return;  // reconnect and hope for a better header
          }
        }
        if (in_header && header.size() > kMaxHeaderBytes) break;
        continue;
      }
      handle_line(line, clip, mapping);
    }
    // Until "Frame Time:" everything is header, with or without newlines: bounded, or a
    // server that never finishes its header would grow it until memory runs out.
    if (in_header && header.size() + buffer.size() > kMaxHeaderBytes) {
      log().error(
          "{}: the BVH header from {}:{} passed 1 MiB without a 'Frame Time:' line, so it is not a BVH header; "
          "dropping the connection and reconnecting",
          name_, host_, port_);
      std::lock_guard lock(mutex_);
      counts_.header_too_long++;
      return;
    }
    if (buffer.size() > (1u << 20)) {
      std::lock_guard lock(mutex_);
      counts_.partial_lines++;  // no newline in a megabyte: not a frame
      buffer.clear();
    }
  }
}

void BvhStreamSensor::handle_line(std::string_view line, mocap::BvhClip& clip,
                                  std::optional<mocap::SuitMapping>& mapping) {
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) return;  // blank
  std::vector<double> values;
  const mocap::FrameCheck check = clip.read_frame(line, values);
  std::lock_guard lock(mutex_);
  if (check == mocap::FrameCheck::NonNumber) {
    counts_.non_numbers++;
    return;
  }
  if (check == mocap::FrameCheck::WrongCount) {
    counts_.wrong_value_counts++;
    return;
  }
  mocap::MocapFrame frame;
  frame.source = name_;
  frame.channels = mapping->channels();
  mapping->apply(values, frame.values);
  counts_.frames++;
  arrived_.push_back(std::move(frame));
  if (arrived_.size() > kMaxWaitingFrames) {  // the tick thread fell behind: keep the newest, say so
    arrived_.pop_front();
    counts_.overflowed++;
  }
}

void BvhStreamSensor::tick(TickContext& tick) {
  std::deque<mocap::MocapFrame> frames;
  std::vector<std::string> notices;
  Counts counts;
  {
    std::lock_guard lock(mutex_);
    frames.swap(arrived_);
    notices.swap(notices_);
    counts = counts_;
  }
  for (const auto& notice : notices) {
    tick.emit(notice == "connected" ? "mocap_stream_connected" : "mocap_stream_disconnected",
              {{"host", host_}, {"port", port_}});
  }
  if (counts.partial_lines != reported_.partial_lines || counts.wrong_value_counts != reported_.wrong_value_counts ||
      counts.non_numbers != reported_.non_numbers || counts.bad_headers != reported_.bad_headers ||
      counts.overflowed != reported_.overflowed || counts.header_too_long != reported_.header_too_long) {
    tick.emit("mocap_stream_dropped", {{"partial_lines", counts.partial_lines},
                                       {"wrong_value_counts", counts.wrong_value_counts},
                                       {"non_numbers", counts.non_numbers},
                                       {"bad_headers", counts.bad_headers},
                                       {"header_too_long", counts.header_too_long},
                                       {"overflowed", counts.overflowed}});
  }
  reported_ = counts;
  if (!frames.empty()) {
    for (auto& frame : frames) {
      frame.t = tick.t();
      out_.post(frame);
    }
    out_.publish(std::move(frames.back()));
    last_frame_t_ = tick.t();
    if (stale_) {
      stale_ = false;
      tick.emit("sensor_resumed", {{"sensor", name_}});
    }
    return;
  }
  const double since = last_frame_t_ ? tick.t() - *last_frame_t_ : tick.t();
  if (!stale_ && since >= stale_after_s_) {
    stale_ = true;
    tick.emit("sensor_stale", {{"sensor", name_}, {"seconds_without_data", since}});
  }
}

}  // namespace selfsim::sensors
