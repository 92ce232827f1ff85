// bench_mapping: the Body Mapping per mocap frame. Budget: at most 20 microseconds a frame
// for a 63-joint robot.
//   MapFrame63Joints   a whole frame: 10 zones (3 of 7 joints, 7 of 6) covering 63 joints,
//                      each an rbf_residual map of 15 babbled poses (Gaussian), each
//                      reading taken by its ReadingAssembler from a MocapFrame of 70
//                      channels in shuffled order (the frames share one channel table)
//   MapZone/KIND       one 6-joint zone with 15 babbled poses, map() alone
//   FitZone/KIND       fitting that zone to its 15 babbled poses
// The suit is synthetic: per channel an offset, a gain, a quadratic bend and cross-talk
// from the neighbouring joint, as the tests' suit.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "selfsim/mapping/reading_assembler.hpp"
#include "selfsim/mapping/zone_mapper.hpp"

namespace {

using namespace selfsim::mapping;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr int kJoints = 63;
constexpr int kExtraChannels = 7;  // hips position and rotation, read by no zone
constexpr int kZoneSizes[] = {7, 7, 7, 6, 6, 6, 6, 6, 6, 6};
constexpr int kPoses = 15;
constexpr int kFrames = 64;

struct Channel {
  double offset, gain, bend;
};

// The suit's reading of channel k of a zone's joints (degrees).
Eigen::VectorXd read(const std::vector<Channel>& suit, int first, const Eigen::VectorXd& joints_rad) {
  const auto n = joints_rad.size();
  Eigen::VectorXd reading(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Channel& c = suit[static_cast<std::size_t>(first + k)];
    const double d = joints_rad[k] * kDegPerRad;
    reading[k] = c.offset + c.gain * d + c.bend * d * std::abs(d) / 90.0 + 0.1 * joints_rad[(k + 1) % n] * kDegPerRad;
  }
  return reading;
}

std::vector<Channel> make_suit(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Channel> suit;
  for (int k = 0; k < kJoints; ++k) suit.push_back({12.0 * unit(rng), 1.0 + 0.15 * unit(rng), 0.12 * unit(rng)});
  return suit;
}

ZoneLayout make_layout(int zone, int first, int size) {
  ZoneLayout layout;
  layout.robot = "leo";
  layout.zone = "zone_" + std::to_string(zone);
  for (int k = first; k < first + size; ++k) {
    layout.joints.push_back("joint_" + std::to_string(k));
    layout.channels.push_back("joint_" + std::to_string(k) + ".Zrotation");
    layout.defaults.push_back({layout.joints.back(), layout.channels.back(), 1.0 / kDegPerRad, 0.0});
  }
  return layout;
}

std::vector<TrainingSample> babble(const std::vector<Channel>& suit, int first, int size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  std::vector<TrainingSample> samples;
  for (int i = 0; i < kPoses; ++i) {
    Eigen::VectorXd pose(size);
    for (int k = 0; k < size; ++k) pose[k] = angle(rng);
    samples.push_back({read(suit, first, pose), pose});
  }
  return samples;
}

struct Zone {
  int first;
  std::unique_ptr<ZoneMapper> mapper;
  ReadingAssembler assembler;
  Eigen::VectorXd reading;
};

void MapFrame63Joints(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const auto suit = make_suit(rng);
  std::vector<Zone> zones;
  int first = 0;
  for (int z = 0; z < static_cast<int>(std::size(kZoneSizes)); ++z) {
    const int size = kZoneSizes[z];
    const ZoneLayout layout = make_layout(z, first, size);
    auto mapper = make_mapper("rbf_residual");
    mapper->fit(layout, babble(suit, first, size, rng));
    zones.push_back({first, std::move(mapper), ReadingAssembler(layout.channels), Eigen::VectorXd(size)});
    first += size;
  }

  // The frames: every joint's channel and the extra ones, in a shuffled order.
  std::vector<std::string> names;
  for (int k = 0; k < kJoints; ++k) names.push_back("joint_" + std::to_string(k) + ".Zrotation");
  for (int k = 0; k < kExtraChannels; ++k) names.push_back("hips.extra_" + std::to_string(k));
  std::vector<std::size_t> order(names.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  auto table = std::make_shared<std::vector<std::string>>();
  for (std::size_t i : order) table->push_back(names[i]);
  std::vector<selfsim::mocap::MocapFrame> frames(kFrames);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  for (auto& frame : frames) {
    Eigen::VectorXd pose(kJoints);
    for (int k = 0; k < kJoints; ++k) pose[k] = angle(rng);
    std::vector<double> by_name(names.size(), 0.0);
    first = 0;
    for (int size : kZoneSizes) {
      const Eigen::VectorXd reading = read(suit, first, pose.segment(first, size));
      for (int k = 0; k < size; ++k) by_name[static_cast<std::size_t>(first + k)] = reading[k];
      first += size;
    }
    frame.channels = table;
    for (std::size_t i : order) frame.values.push_back(by_name[i]);
  }

  Eigen::VectorXd joints(kJoints);
  std::size_t next = 0;
  for (auto _ : state) {
    const auto& frame = frames[next++ % kFrames];
    for (auto& zone : zones) {
      if (zone.assembler.assemble(frame, zone.reading)) {
        zone.mapper->map(zone.reading, joints.segment(zone.first, zone.reading.size()));
      }
    }
    benchmark::DoNotOptimize(joints.data());
    benchmark::ClobberMemory();
  }
  state.counters["budget_us"] = 20.0;
}
BENCHMARK(MapFrame63Joints)->Unit(benchmark::kMicrosecond);

void MapZone(benchmark::State& state, const char* kind) {
  std::mt19937_64 rng(2);
  const auto suit = make_suit(rng);
  auto mapper = make_mapper(kind);
  mapper->fit(make_layout(0, 0, 6), babble(suit, 0, 6, rng));
  std::vector<Eigen::VectorXd> readings;
  for (const auto& s : babble(suit, 0, 6, rng)) readings.push_back(s.reading);
  Eigen::VectorXd joints(6);
  std::size_t next = 0;
  for (auto _ : state) {
    mapper->map(readings[next++ % readings.size()], joints);
    benchmark::DoNotOptimize(joints.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(MapZone, linear, "linear")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(MapZone, rbf, "rbf")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(MapZone, rbf_residual, "rbf_residual")->Unit(benchmark::kMicrosecond);

void FitZone(benchmark::State& state, const char* kind) {
  std::mt19937_64 rng(3);
  const auto suit = make_suit(rng);
  const ZoneLayout layout = make_layout(0, 0, 6);
  const auto samples = babble(suit, 0, 6, rng);
  auto mapper = make_mapper(kind);
  for (auto _ : state) benchmark::DoNotOptimize(mapper->fit(layout, samples));
}
BENCHMARK_CAPTURE(FitZone, linear, "linear")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(FitZone, rbf, "rbf")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(FitZone, rbf_residual, "rbf_residual")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
