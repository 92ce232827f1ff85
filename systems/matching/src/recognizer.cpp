#include "selfsim/matching/recognizer.hpp"

#include <algorithm>

#include "selfsim/util/error.hpp"

namespace selfsim::matching {

namespace {

// Holds a Matcher without owning it (recognize() borrows the caller's).
class Borrowed final : public Matcher {
 public:
  explicit Borrowed(Matcher& m) : m_(m) {}
  [[nodiscard]] std::string name() const override { return m_.name(); }
  [[nodiscard]] const OwnMovements& repertoire() const override { return m_.repertoire(); }
  [[nodiscard]] std::vector<std::pair<std::string, double>> scores() const override { return m_.scores(); }
  void begin(double time) override { m_.begin(time); }
  void add(const EffectorSample& sample) override { m_.add(sample); }
  MatchState observe(double time) override { return m_.observe(time); }
  MatchState finish(double time) override { return m_.finish(time); }

 private:
  Matcher& m_;
};

}  // namespace

Recognizer::Recognizer(std::unique_ptr<Matcher> matcher) : matcher_(std::move(matcher)) {
  if (!matcher_) throw Error("a Recognizer needs a matcher");
}

ChunkVerdict Recognizer::verdict(const segmentation::MotionChunk& chunk, const MatchState& state) const {
  ChunkVerdict v;
  v.chunk = chunk.id;
  v.start = chunk.start;
  v.end = chunk.end;
  v.model = state.decided ? state.decision : state.candidate;
  v.votes = state.votes;
  v.observations = state.observations;
  v.margin = state.margin;
  v.score = state.score;
  v.decided_at = state.decided_at.value_or(chunk.end);
  const double span = chunk.end - chunk.start;
  v.fraction_seen = span > 0.0 ? std::clamp((v.decided_at - chunk.start) / span, 0.0, 1.0) : 1.0;
  if (v.model) {
    const auto& part = matcher_->repertoire().parts().at(*v.model);
    v.movement = part.movement;
    v.parameters = part.parameters;
    v.part = part.part;
    v.last_part = part.last_part;
    v.parts = part.parts;
  }
  if (chunk.complete) v.scores = matcher_->scores();
  if (chunk.complete && state.candidate) {
    v.final_model = state.candidate;
    v.final_movement = matcher_->repertoire().parts().at(*state.candidate).movement;
  }
  return v;
}

RecognitionStep Recognizer::follow(const segmentation::MotionChunk& chunk, double time) {
  RecognitionStep step;
  if (chunk.id == 0) return step;
  if (chunk.id != chunk_) {
    chunk_ = chunk.id;
    added_ = 0;
    finished_ = false;
    matcher_->begin(chunk.start);
    step.began = true;
  }
  if (finished_) return step;
  const auto samples = chunk.view();
  for (; added_ < samples.size(); ++added_) matcher_->add(samples[added_]);
  if (!chunk.complete) {
    step.state = matcher_->observe(time);
    step.observed = true;
    if (step.state.decided_now) step.decided = verdict(chunk, step.state);
    return step;
  }
  step.state = matcher_->finish(time);
  step.verdict = verdict(chunk, step.state);
  finished_ = true;
  return step;
}

std::vector<ChunkVerdict> recognize(std::span<const segmentation::EffectorSample> samples,
                                    const segmentation::PauseOptions& options, Matcher& matcher) {
  segmentation::PauseSegmenter segmenter(options);
  Recognizer recognizer(std::make_unique<Borrowed>(matcher));
  std::vector<ChunkVerdict> out;
  const auto take = [&](segmentation::SegmentStep step, double time) {
    if (step == segmentation::SegmentStep::Rejected || step == segmentation::SegmentStep::Still) return;
    auto r = recognizer.follow(segmenter.chunk(), time);
    if (r.verdict) out.push_back(*r.verdict);
  };
  for (const auto& s : samples) take(segmenter.add(s), s.time);
  take(segmenter.flush(), samples.empty() ? 0.0 : samples.back().time);
  return out;
}

}  // namespace selfsim::matching
