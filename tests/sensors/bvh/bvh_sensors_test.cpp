// The BVH drivers: file playback on the run's clock, and the same frames streamed over
// loopback TCP, with garbage lines and a dropped connection in between, giving the same
// readings; stalls reported as sensor_stale.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../../support/component_rig.hpp"
#include "../../support/paced_line_server.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/plugin/loader.hpp"

using ::testing::HasSubstr;
using namespace selfsim;
using mocap::MocapFrame;

namespace {

const char* kHeader = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT RightArm
  {
    OFFSET -15 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET -25 0 0
    }
  }
}
MOTION
)";

std::string frame_line(int i) {
  return std::to_string(i) + " 100 " + std::to_string(-i) + " " + std::to_string(i * 2) + " 0 0 " +
         std::to_string(i * 3) + " 1.5 -2";
}

std::string clip_text(int frames) {
  std::string text = std::string(kHeader) + "Frames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (int i = 0; i < frames; ++i) text += frame_line(i) + "\n";
  return text;
}

std::string write_clip(int frames) {
  auto dir = std::filesystem::temp_directory_path() / ("selfsim_bvh_sensor_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto path = dir / "take.bvh";
  std::ofstream(path) << clip_text(frames);
  return path.string();
}

// A loaded bvh plugin and one component of it (tests/support/component_rig.hpp), with a
// consumer of its frames.
struct Rig {
  test_support::ComponentRig rig;
  Subscriber<MocapFrame> frames;

  Rig(const std::string& type, const nlohmann::json& params)
      : rig(std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_bvh.so", type, params, "suit"),
        frames(rig.consume<MocapFrame>("mocap")) {}
  void tick(std::uint64_t index, double dt) { rig.tick(index, dt); }
  std::vector<std::string> event_types() const {
    std::vector<std::string> types;
    for (const auto& e : rig.events()) types.push_back(e.type);
    return types;
  }
};

// A one-connection-at-a-time loopback server that sends scripted text per connection.
class ScriptedServer {
 public:
  explicit ScriptedServer(std::vector<std::string> per_connection) : scripts_(std::move(per_connection)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    socklen_t length = sizeof address;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    ::listen(fd_, 2);
    thread_ = std::thread([this] {
      for (const auto& script : scripts_) {
        int client = ::accept(fd_, nullptr, nullptr);
        if (client < 0) return;
        // Send in small pieces so lines arrive split across reads.
        for (std::size_t i = 0; i < script.size(); i += 37) {
          const std::size_t n = std::min<std::size_t>(37, script.size() - i);
          if (::write(client, script.data() + i, n) < 0) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ::close(client);
      }
    });
  }
  ~ScriptedServer() {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    thread_.join();
  }
  [[nodiscard]] int port() const { return port_; }

 private:
  std::vector<std::string> scripts_;
  int fd_ = -1;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace

TEST(BvhFileSensor, PlaysFramesOnTheRunClockInSuitChannels) {
  Rig rig("sensor.bvh_file",
          {{"file", write_clip(10)}, {"joint_map", {{"Hips", "pelvis"}, {"RightArm", "right_shoulder"}}}});
  rig.tick(0, 0.005);
  ASSERT_TRUE(rig.frames.has_value());
  const MocapFrame& first = *rig.frames.latest();
  ASSERT_EQ(first.channels->size(), 9u);
  EXPECT_EQ((*first.channels)[0], "pelvis.Xposition");
  EXPECT_EQ((*first.channels)[6], "right_shoulder.Zrotation");
  EXPECT_DOUBLE_EQ(*first.value("pelvis.Yposition"), 1.0);  // 100 cm
  rig.tick(1, 0.005);                                       // t = 0.005: still frame 0, held
  EXPECT_TRUE(rig.frames.events().empty());
  rig.tick(2, 0.005);  // t = 0.01: frame 1
  ASSERT_EQ(rig.frames.events().size(), 1u);
  EXPECT_DOUBLE_EQ(*rig.frames.latest()->value("right_shoulder.Zrotation"), 3.0);
  for (std::uint64_t i = 3; i < 40; ++i) rig.tick(i, 0.005);
  EXPECT_DOUBLE_EQ(*rig.frames.latest()->value("right_shoulder.Zrotation"), 27.0);  // held at the last frame
  EXPECT_THAT(rig.event_types(), ::testing::ElementsAre("mocap_playback_ended"));
}

TEST(BvhFileSensor, LoopsAndScalesTime) {
  Rig rig("sensor.bvh_file", {{"file", write_clip(4)}, {"loop", true}, {"time_scale", 2.0}});
  for (std::uint64_t i = 0; i < 5; ++i) rig.tick(i, 0.01);  // 2x: frames 0,2,0(loop),2,0
  EXPECT_DOUBLE_EQ(*rig.frames.latest()->value("RightArm.Zrotation"), 0.0);
  EXPECT_THAT(rig.event_types(), ::testing::Contains("mocap_looped"));
}

TEST(BvhFileSensor, JointMapNamingAMissingJointIsAnError) {
  try {
    Rig rig("sensor.bvh_file", {{"file", write_clip(2)}, {"joint_map", {{"RightArn", "right_shoulder"}}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the joint map names joint 'RightArn', which"));
    EXPECT_THAT(e.what(), HasSubstr("(did you mean 'RightArm'?)"));
  }
}

TEST(BvhStreamSensor, StreamedFramesMatchFilePlaybackDespiteGarbageAndADrop) {
  // First connection: header, 3 good frames, a wrong count, a non-number, a NaN, then a
  // partial frame as the connection drops. Second: header again and the remaining frames.
  std::string header = std::string(kHeader) + "Frames: 0\nFrame Time: 0.01\n";
  std::string first = header + frame_line(0) + "\n" + frame_line(1) + "\n" + frame_line(2) + "\n" + "1 2 3\n" +
                      "1 2 3 4 five 6 7 8 9\n" + "1 2 3 4 nan 6 7 8 9\n" + "3 100 -3";
  std::string second = header + frame_line(3) + "\n" + frame_line(4) + "\n";
  ScriptedServer server({first, second});
  Rig rig("sensor.bvh_stream", {{"port", server.port()}, {"reconnect_s", 0.05}});
  rig.rig.start();
  std::vector<MocapFrame> received;
  for (std::uint64_t i = 0; i < 400 && received.size() < 5; ++i) {
    rig.tick(i, 0.01);
    for (const auto& f : rig.frames.events()) received.push_back(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  rig.rig.stop();
  ASSERT_EQ(received.size(), 5u);

  Rig file("sensor.bvh_file", {{"file", write_clip(5)}});
  for (std::uint64_t i = 0; i < 5; ++i) {
    file.tick(i, 0.01);
    EXPECT_EQ(received[i].values, file.frames.latest()->values) << "frame " << i;
    EXPECT_EQ(*received[i].channels, *file.frames.latest()->channels);
  }
  auto events = rig.rig.events();
  const Event* dropped = nullptr;
  for (const auto& e : events) {
    if (e.type == "mocap_stream_dropped") dropped = &e;
  }
  ASSERT_NE(dropped, nullptr);
  EXPECT_EQ(dropped->payload["wrong_value_counts"], 1);
  EXPECT_EQ(dropped->payload["non_numbers"], 2);
  EXPECT_EQ(dropped->payload["partial_lines"], 1);
  EXPECT_THAT(rig.event_types(), ::testing::Contains("mocap_stream_connected"));
  EXPECT_THAT(rig.event_types(), ::testing::Contains("mocap_stream_disconnected"));
}

TEST(BvhStreamSensor, AHeaderThatNeverEndsIsDroppedAt1MiBAndTheSensorReconnects) {
  // HIERARCHY and then joint after joint, ~2.5 MB, never a "Frame Time:" line.
  std::vector<std::string> lines(
      25000, "  JOINT Endless { OFFSET 1 2 3 CHANNELS 3 Zrotation Xrotation Yrotation }" + std::string(26, ' '));
  test_support::PacedLineServer server("HIERARCHY\nROOT Hips\n{\n", lines, lines.size());
  Rig rig("sensor.bvh_stream", {{"port", server.port()}, {"reconnect_s", 0.05}});
  rig.rig.start();
  std::vector<Event> events;
  auto count = [&](const std::string& type) {
    return std::count_if(events.begin(), events.end(), [&](const Event& e) { return e.type == type; });
  };
  const Event* dropped = nullptr;
  for (std::uint64_t i = 0; i < 1000 && (dropped == nullptr || count("mocap_stream_connected") < 2); ++i) {
    rig.tick(i, 0.01);
    events = rig.rig.events();
    dropped = nullptr;
    for (const auto& e : events) {
      if (e.type == "mocap_stream_dropped") dropped = &e;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  rig.rig.stop();
  ASSERT_NE(dropped, nullptr) << "the endless header was never dropped";
  EXPECT_EQ(dropped->payload["header_too_long"], 1);
  EXPECT_EQ(dropped->payload["bad_headers"], 0);
  // It then reconnects, as after any other drop.
  EXPECT_THAT(rig.event_types(), ::testing::Contains("mocap_stream_disconnected"));
  EXPECT_GE(count("mocap_stream_connected"), 2);
  EXPECT_FALSE(rig.frames.has_value());
}

TEST(BvhStreamSensor, AServerThatIsNotThereMakesTheSensorStale) {
  // Bind and close a socket to find a port nobody listens on.
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  const int port = ntohs(address.sin_port);
  ::close(fd);
  Rig rig("sensor.bvh_stream", {{"port", port}, {"stale_after_s", 0.1}, {"reconnect_s", 0.05}});
  rig.rig.start();
  for (std::uint64_t i = 0; i < 20; ++i) rig.tick(i, 0.01);
  rig.rig.stop();
  EXPECT_THAT(rig.event_types(), ::testing::ElementsAre("sensor_stale"));
  EXPECT_FALSE(rig.frames.has_value());
}

TEST(BvhStreamSensor, RefusesAHostThatIsNotAnAddress) {
  EXPECT_THAT(
      [] {
        Rig rig("sensor.bvh_stream", {{"host", "mocap.local"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("'host' must be an IPv4 address such as 127.0.0.1")));
}
