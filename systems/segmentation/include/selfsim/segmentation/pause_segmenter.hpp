// PauseSegmenter (thesis 3.2.4): cuts an end-effector stream into movement chunks at
// pauses. Its measure of motion is each effector's tick-to-tick displacement averaged over
// the last window_s (the displacement across the window divided by its duration, m/s), so
// that sensor noise does not add up tick by tick; it keeps a running model (exponentially
// weighted mean and variance) of that measure while the effectors are still; the first
// warmup_s of a stream (and after a gap) are taken as still, to learn the sensor's noise
// before anything is judged. A motion
// starts when the fastest effector stays above the threshold the model gives (mean +
// noise_sigmas standard deviations, never below min_speed) for start_s and has moved at
// least min_extent meanwhile (a run above the threshold that goes nowhere for 0.25 s, or
// five times start_s if longer, is noise the model has not learned yet, and teaches it);
// it pauses when the measure stays below the threshold for pause_s. A chunk holds the raw
// samples from the last still one before the motion (half a window back, where the motion
// began) to the first still one of the pause; while the person moves, the ongoing chunk is
// offered every sample.
//
// A sample with a non-finite time or position, or a time not after the previous sample's,
// is rejected and counted (problem() says why); a gap longer than max_gap_s in the stream
// ends a motion there; a motion longer than max_chunk_s is cut into chunks of that length.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/component/services.hpp"
#include "selfsim/segmentation/effector_sample.hpp"

namespace selfsim::segmentation {

struct PauseOptions {
  double noise_sigmas = 4.0;  // threshold = still model's mean + this many standard deviations
  double min_speed = 0.02;    // m/s: the threshold never drops below this
  double start_s = 0.05;      // above the threshold this long: a motion started
  double min_extent = 0.01;   // m: ... if the effector has moved this far meanwhile
  double window_s = 0.1;      // the displacement is averaged over this long (0: one tick)
  double warmup_s = 0.5;      // the stream's first stretch, taken as still to learn the noise
  double pause_s = 0.15;      // below the threshold this long: a pause (a press's hold is longer)
  double noise_time_s = 2.0;  // time constant of the running model of still displacement
  double max_gap_s = 0.5;     // a longer gap between samples ends a motion
  double max_chunk_s = 15.0;  // a motion longer than this is cut

  // "" or the sentence naming the first option out of range.
  [[nodiscard]] std::string check() const;
};

// One chunk of motion. `samples` is shared with the segmenter, which may append to it while
// the chunk is ongoing; its first `count` samples are the chunk.
struct MotionChunk {
  std::uint64_t id = 0;   // 1 for the stream's first chunk
  double start = 0.0;     // time of the first sample (s)
  double end = 0.0;       // time of the last sample (s)
  bool complete = false;  // a pause (or the stream's end) closed it
  std::shared_ptr<const std::vector<EffectorSample>> samples;
  std::size_t count = 0;

  [[nodiscard]] std::span<const EffectorSample> view() const {
    return samples ? std::span<const EffectorSample>(samples->data(), count) : std::span<const EffectorSample>();
  }
  [[nodiscard]] double duration() const { return end - start; }
};

// What one sample did.
enum class SegmentStep {
  Rejected,  // not used (problem() says why)
  Still,     // no motion (or one not yet confirmed)
  Started,   // a motion began: chunk() is its first samples
  Moving,    // the ongoing chunk grew
  Paused,    // the motion ended: chunk() is complete
};
[[nodiscard]] const char* to_string(SegmentStep step) noexcept;

class PauseSegmenter {
 public:
  // Throws selfsim::Error with PauseOptions::check()'s sentence.
  explicit PauseSegmenter(PauseOptions options = {});

  SegmentStep add(const EffectorSample& sample);
  // Ends the stream: an ongoing motion is closed at its last sample (Paused), else Still.
  SegmentStep flush();
  void reset();

  [[nodiscard]] bool moving() const noexcept { return moving_; }
  // The ongoing chunk while moving; after a pause, the chunk it completed.
  [[nodiscard]] const MotionChunk& chunk() const noexcept { return chunk_; }
  [[nodiscard]] double threshold() const noexcept;  // m/s
  [[nodiscard]] double noise_mean() const noexcept { return noise_mean_; }
  [[nodiscard]] double noise_deviation() const noexcept;
  [[nodiscard]] std::size_t rejected() const noexcept { return rejected_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }
  [[nodiscard]] const PauseOptions& options() const noexcept { return options_; }

 private:
  SegmentStep reject(std::string problem);
  void learn_still(double speed, double dt);
  [[nodiscard]] double windowed_speed(const EffectorSample& sample);
  void begin_chunk();
  SegmentStep close_chunk(std::size_t count);

  PauseOptions options_;
  bool have_previous_ = false;
  EffectorSample previous_;
  std::vector<EffectorSample> window_;                     // the samples of the last window_s, oldest first
  std::vector<std::pair<double, double>> pending_speeds_;  // (speed, dt) of the run's samples
  bool moving_ = false;
  bool noise_known_ = false;
  double noise_mean_ = 0.0, noise_square_ = 0.0;
  double above_s_ = 0.0, below_s_ = 0.0;
  double warm_until_ = 0.0;              // stream time until which samples only teach the noise model
  std::vector<EffectorSample> pending_;  // samples of a motion not yet confirmed (the still one first)
  std::shared_ptr<std::vector<EffectorSample>> samples_;
  std::size_t first_still_ = 0;  // chunk size up to the first still sample of a pause under way
  MotionChunk chunk_;
  std::uint64_t next_id_ = 1;
  std::size_t rejected_ = 0;
  std::string problem_;
};

}  // namespace selfsim::segmentation

// A segmenter shares its options as a declared service named after its output channel, so
// that whatever follows its chunks can cut other streams the same way.
namespace selfsim {
template <>
struct ServiceProvidedBy<segmentation::PauseOptions> {
  static constexpr const char* text = "segmenter.pause with output: {instance} provides it";
};
}  // namespace selfsim
