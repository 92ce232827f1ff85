// Recognizer: drives a Matcher from the segmenter's chunks, the way the matcher plugins,
// `selfsim recognize` and the recognition benchmark all do. follow() takes the segmenter's
// chunk after each step: a new chunk begins the matcher, the chunk's new samples are added,
// one observation is made while it grows, and its completion gives the chunk's verdict.
// recognize() runs a whole stream through a PauseSegmenter and a Recognizer.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "selfsim/matching/matcher.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace selfsim::matching {

// What a chunk turned out to be.
struct ChunkVerdict {
  std::uint64_t chunk = 0;
  double start = 0.0, end = 0.0;     // s
  std::optional<std::size_t> model;  // the part recognised (index into parts()); none: not one of mine
  std::string movement;              // its movement ("" when none)
  motor_system::PoseParameters parameters;
  std::size_t part = 0, last_part = 0, parts = 0;  // the run of the movement's parts it matched
  std::size_t votes = 0, observations = 0;
  double margin = 0.0, score = 0.0;
  double decided_at = 0.0;     // s
  double fraction_seen = 1.0;  // of the chunk's duration, when the decision came
  // The matcher's verdict on the whole chunk, once it ended (it may differ from an early
  // decision).
  std::optional<std::size_t> final_model;
  std::string final_movement;
  std::vector<std::pair<std::string, double>> scores;  // the matcher's scores() at the chunk's end
};

struct RecognitionStep {
  bool began = false;                   // a chunk began with this step
  bool observed = false;                // an observation was made
  MatchState state;                     // after it
  std::optional<ChunkVerdict> decided;  // a match declared early by this observation
  std::optional<ChunkVerdict> verdict;  // the chunk ended with this step
};

class Recognizer {
 public:
  explicit Recognizer(std::unique_ptr<Matcher> matcher);

  RecognitionStep follow(const segmentation::MotionChunk& chunk, double time);
  [[nodiscard]] Matcher& matcher() noexcept { return *matcher_; }
  // The verdict a state gives for a chunk (its span and what the matcher says).
  [[nodiscard]] ChunkVerdict verdict(const segmentation::MotionChunk& chunk, const MatchState& state) const;

 private:
  std::unique_ptr<Matcher> matcher_;
  std::uint64_t chunk_ = 0;
  std::size_t added_ = 0;
  bool finished_ = true;
};

// Every chunk of a stream and its verdict; samples the segmenter rejects are skipped.
[[nodiscard]] std::vector<ChunkVerdict> recognize(std::span<const segmentation::EffectorSample> samples,
                                                  const segmentation::PauseOptions& segmenter, Matcher& matcher);

}  // namespace selfsim::matching
