// bench_mocap: how fast BVH text is read and written, in MB/s of text (and frames/s), on
// a large take generated in memory: a 25-joint humanoid (Hips with 6 channels, every
// other joint 3 rotation channels, 78 values a frame), 20,000 frames at 120 Hz, values
// from a seeded walk-like motion printed with 6 decimals as exporters write them
// (about 16 MB).
//   ParseClip          BvhClip::parse of the whole text (sensor.bvh_file's path)
//   StreamFrames/...   sensor.bvh_stream's path: BvhClip::parse_header on the header,
//                      then BvhClip::read_frame on each frame line. fresh_vector:1 makes
//                      a new value vector per line as the sensor does; 0 reuses one.
//                      Splitting the text into lines is included, the socket is not.
//   ToText             BvhClip::to_text of the parsed clip (a recorder's output); MB/s of
//                      the text it writes
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/mocap/bvh.hpp"

namespace {

using selfsim::mocap::BvhClip;
using selfsim::mocap::FrameCheck;

constexpr int kFrames = 20000;
constexpr double kFrameTime = 1.0 / 120.0;

struct JointSpec {
  const char* name;
  int parent;  // index into kSkeleton, -1 for the root
  double offset[3];
  bool end_site;
};

// A mocap suit's usual skeleton, in centimetres.
constexpr JointSpec kSkeleton[] = {
    {"Hips", -1, {0.0, 95.0, 0.0}, false},
    {"Spine", 0, {0.0, 10.2, -1.1}, false},
    {"Spine1", 1, {0.0, 12.4, 0.3}, false},
    {"Neck", 2, {0.0, 24.6, 1.2}, false},
    {"Head", 3, {0.0, 9.8, 2.1}, true},
    {"LeftShoulder", 2, {3.4, 20.1, 0.4}, false},
    {"LeftArm", 5, {13.2, 0.0, 0.0}, false},
    {"LeftForeArm", 6, {27.6, 0.0, 0.0}, false},
    {"LeftHand", 7, {25.1, 0.0, 0.0}, false},
    {"LeftHandThumb1", 8, {2.5, -0.8, 3.0}, true},
    {"LeftHandIndex1", 8, {9.4, 0.2, 2.4}, true},
    {"RightShoulder", 2, {-3.4, 20.1, 0.4}, false},
    {"RightArm", 11, {-13.2, 0.0, 0.0}, false},
    {"RightForeArm", 12, {-27.6, 0.0, 0.0}, false},
    {"RightHand", 13, {-25.1, 0.0, 0.0}, false},
    {"RightHandThumb1", 14, {-2.5, -0.8, 3.0}, true},
    {"RightHandIndex1", 14, {-9.4, 0.2, 2.4}, true},
    {"LeftUpLeg", 0, {9.1, -6.6, 0.2}, false},
    {"LeftLeg", 17, {0.0, -42.3, 0.4}, false},
    {"LeftFoot", 18, {0.0, -40.9, -2.6}, false},
    {"LeftToeBase", 19, {0.0, -6.1, 13.7}, true},
    {"RightUpLeg", 0, {-9.1, -6.6, 0.2}, false},
    {"RightLeg", 21, {0.0, -42.3, 0.4}, false},
    {"RightFoot", 22, {0.0, -40.9, -2.6}, false},
    {"RightToeBase", 23, {0.0, -6.1, 13.7}, true},
};
constexpr int kJoints = static_cast<int>(sizeof kSkeleton / sizeof kSkeleton[0]);
constexpr int kChannels = 6 + 3 * (kJoints - 1);

void append_fixed(std::string& out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.6f", value);
  out.append(buffer, static_cast<std::size_t>(n));
}

void append_offset(std::string& out, const std::string& indent, const double (&offset)[3]) {
  out += indent + "OFFSET";
  for (double v : offset) {
    out += ' ';
    append_fixed(out, v);
  }
  out += '\n';
}

// The joint `index` and its children, depth first, as exporters indent them (tabs).
void append_joint(std::string& out, int index, int depth) {
  const JointSpec& joint = kSkeleton[index];
  const std::string indent(static_cast<std::size_t>(depth), '\t');
  out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + indent + "{\n";
  append_offset(out, indent + '\t', joint.offset);
  out += indent + '\t' +
         (joint.parent < 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                           : "CHANNELS 3 Zrotation Xrotation Yrotation\n");
  if (joint.end_site) {
    out += indent + "\tEnd Site\n" + indent + "\t{\n";
    append_offset(out, indent + "\t\t", {0.0, 3.0, 0.0});
    out += indent + "\t}\n";
  }
  for (int child = index + 1; child < kJoints; ++child) {
    if (kSkeleton[child].parent == index) append_joint(out, child, depth + 1);
  }
  out += indent + "}\n";
}

struct Take {
  std::string text;
  std::size_t header_size = 0;  // HIERARCHY up to and including the "Frame Time:" line
};

// The take: the root walks forward along z while swaying; every joint swings about a
// seeded rest angle at its own rate, with a little seeded jitter as a real suit has.
Take generate_take() {
  Take take;
  std::string& out = take.text;
  out = "HIERARCHY\n";
  append_joint(out, 0, 0);
  out += "MOTION\nFrames: " + std::to_string(kFrames) + "\nFrame Time: ";
  append_fixed(out, kFrameTime);
  out += '\n';
  take.header_size = out.size();

  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> rest(-40.0, 40.0);
  std::uniform_real_distribution<double> amplitude(2.0, 35.0);
  std::uniform_real_distribution<double> rate(0.2, 2.5);  // Hz
  std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
  std::normal_distribution<double> jitter(0.0, 0.05);
  std::vector<double> rest_angle(kChannels), swing(kChannels), hz(kChannels), start(kChannels);
  for (int c = 0; c < kChannels; ++c) {
    rest_angle[c] = rest(rng);
    swing[c] = amplitude(rng);
    hz[c] = rate(rng);
    start[c] = phase(rng);
  }
  out.reserve(out.size() + static_cast<std::size_t>(kFrames) * kChannels * 11);
  for (int f = 0; f < kFrames; ++f) {
    const double t = f * kFrameTime;
    const double position[3] = {3.0 * std::sin(0.7 * t), 95.0 + 2.0 * std::sin(11.0 * t), 120.0 * t};
    for (int c = 0; c < kChannels; ++c) {
      const double value =
          c < 3 ? position[c] + jitter(rng)
                : rest_angle[c] + swing[c] * std::sin(6.283185307179586 * hz[c] * t + start[c]) + jitter(rng);
      if (c > 0) out += ' ';
      append_fixed(out, value);
    }
    out += '\n';
  }
  return take;
}

const Take& take() {
  static const Take generated = generate_take();
  return generated;
}

void ParseClip(benchmark::State& state) {
  const std::string& text = take().text;
  std::size_t frames = 0;
  for (auto _ : state) {
    const BvhClip clip = BvhClip::parse(text, "generated.bvh");
    frames = clip.frame_count();
    benchmark::DoNotOptimize(clip.frame(frames - 1).data());
  }
  if (frames != static_cast<std::size_t>(kFrames)) state.SkipWithError("the parsed clip lost frames");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kFrames);
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
}

void StreamFrames(benchmark::State& state) {
  const bool fresh_vector = state.range(0) != 0;
  const std::string_view text = take().text;
  const std::string_view header = text.substr(0, take().header_size);
  const std::string_view body = text.substr(take().header_size);
  std::size_t good = 0;
  for (auto _ : state) {
    const BvhClip clip = BvhClip::parse_header(header, "stream");
    good = 0;
    std::vector<double> reused;
    std::size_t begin = 0;
    while (begin < body.size()) {
      std::size_t end = body.find('\n', begin);
      if (end == std::string_view::npos) end = body.size();
      const std::string_view line = body.substr(begin, end - begin);
      begin = end + 1;
      if (fresh_vector) {
        std::vector<double> values;
        good += clip.read_frame(line, values) == FrameCheck::Ok;
        benchmark::DoNotOptimize(values.data());
      } else {
        good += clip.read_frame(line, reused) == FrameCheck::Ok;
        benchmark::DoNotOptimize(reused.data());
      }
    }
  }
  if (good != static_cast<std::size_t>(kFrames)) state.SkipWithError("a generated frame line was refused");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kFrames);
}

void ToText(benchmark::State& state) {
  const BvhClip clip = BvhClip::parse(take().text, "generated.bvh");
  std::size_t written = 0;
  for (auto _ : state) {
    const std::string text = clip.to_text();
    written = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(written));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kFrames);
  state.counters["MB"] = static_cast<double>(written) / 1e6;
}

}  // namespace

BENCHMARK(ParseClip)->Unit(benchmark::kMillisecond);
BENCHMARK(StreamFrames)->Arg(1)->Arg(0)->ArgName("fresh_vector")->Unit(benchmark::kMillisecond);
BENCHMARK(ToText)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
