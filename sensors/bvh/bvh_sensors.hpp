// The BVH motion-capture drivers: playback of a BVH file, and BVH frames over TCP.
// Both publish selfsim::mocap::MocapFrame on a bus channel, in the suit's channel
// names (see selfsim/mocap/suit_mapping.hpp).
#pragma once

#include <atomic>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "selfsim/component/component.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/mocap/suit_mapping.hpp"
#include "selfsim/params/param_spec.hpp"

namespace selfsim::sensors {

// The joint map parameter as a map; throws selfsim::Error naming what is wrong.
[[nodiscard]] std::map<std::string, std::string> joint_map_from(const nlohmann::json& json);

// sensor.bvh_file: plays a BVH file on the run's clock (scaled by time_scale), holding
// each frame until the next one is due; loops or stops at the end.
class BvhFileSensor final : public Component {
 public:
  explicit BvhFileSensor(const ComponentArgs& args);
  [[nodiscard]] static std::vector<ParamSpec> params();

  void configure(Setup& setup) override;
  void tick(TickContext& tick) override;

 private:
  mocap::BvhClip clip_;
  mocap::SuitMapping mapping_;
  std::string name_;
  std::string channel_;
  bool loop_;
  double time_scale_;
  Publisher<mocap::MocapFrame> out_;
  std::optional<double> start_t_;
  std::size_t last_frame_ = static_cast<std::size_t>(-1);
  bool ended_ = false;
  std::uint64_t loops_ = 0;
};

// sensor.bvh_stream: connects to a TCP server that sends a BVH header (HIERARCHY ...
// Frame Time:) and then one frame per line, as motion-capture software streams.
// Reconnects after a drop; partial lines, wrong value counts and non-numbers are
// counted and skipped; a header that passes 1 MiB without its "Frame Time:" line is
// counted (header_too_long) and the connection dropped; a stall makes a sensor_stale event.
class BvhStreamSensor final : public Component {
 public:
  explicit BvhStreamSensor(const ComponentArgs& args);
  ~BvhStreamSensor() override;
  [[nodiscard]] static std::vector<ParamSpec> params();

  void configure(Setup& setup) override;
  void start() override;
  void tick(TickContext& tick) override;
  void stop() override;

  struct Counts {
    std::uint64_t frames = 0;
    std::uint64_t partial_lines = 0;
    std::uint64_t wrong_value_counts = 0;
    std::uint64_t non_numbers = 0;
    std::uint64_t connects = 0;
    std::uint64_t bad_headers = 0;
    std::uint64_t header_too_long = 0;  // headers that passed kMaxHeaderBytes without "Frame Time:"
    std::uint64_t overflowed = 0;       // frames dropped, oldest first, because the tick thread fell behind
  };

 private:
  void reader_loop();
  // Reads one connection until it drops or stop is asked; returns when it ends.
  void serve_connection(int fd);
  void handle_line(std::string_view line, mocap::BvhClip& clip, std::optional<mocap::SuitMapping>& mapping);

  std::string name_;
  std::string host_;
  int port_;
  std::map<std::string, std::string> joint_map_;
  double metres_per_unit_;
  std::string channel_;
  double stale_after_s_;
  double reconnect_s_;
  Publisher<mocap::MocapFrame> out_;

  std::atomic<bool> running_{false};
  std::thread reader_;
  std::mutex mutex_;  // guards the fields below, shared with the reader thread
  std::deque<mocap::MocapFrame> arrived_;
  Counts counts_;
  std::vector<std::string> notices_;  // connection changes, for events on the tick thread

  Counts reported_;
  std::optional<double> last_frame_t_;
  bool stale_ = false;
};

}  // namespace selfsim::sensors
