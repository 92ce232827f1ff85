// PauseSegmenter: chunks between pauses, the ongoing chunk every sample, the threshold from
// the still model, and a defined result for every kind of bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "selfsim/segmentation/pause_segmenter.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::segmentation {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 0.01;

EffectorSample at(double t, const Eigen::Vector3d& right_hand) {
  EffectorSample s;
  s.time = t;
  s[Effector::RightHand] = right_hand;
  s[Effector::LeftHand] = Eigen::Vector3d(0.0, 0.3, 0.0);
  s[Effector::Head] = Eigen::Vector3d(0.0, 0.0, 0.5);
  return s;
}

// Still for `still` s, a 0.3 m reach of `move` s along x (minimum jerk), still again, and
// so on: `reaches` times. Gaussian noise of `noise` m per axis on every sample.
std::vector<EffectorSample> reaches(int reaches, double still, double move, double noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<EffectorSample> out;
  double t = 0.0, x = 0.0;
  const auto push = [&](double xx) {
    out.push_back(at(t, Eigen::Vector3d(xx + n(rng), n(rng), n(rng))));
    t += kDt;
  };
  for (int r = 0; r < reaches; ++r) {
    for (double s = 0.0; s < still; s += kDt) push(x);
    const double from = x, to = (r % 2 == 0) ? x + 0.3 : x - 0.3;
    for (double s = 0.0; s < move; s += kDt) {
      const double tau = s / move;
      push(from + (to - from) * (10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5)));
    }
    x = to;
  }
  for (double s = 0.0; s < still; s += kDt) push(x);
  return out;
}

struct Span {
  double start, end;
};

std::vector<Span> chunks(PauseSegmenter& segmenter, const std::vector<EffectorSample>& samples) {
  std::vector<Span> spans;
  for (const auto& s : samples) {
    if (segmenter.add(s) == SegmentStep::Paused) spans.push_back({segmenter.chunk().start, segmenter.chunk().end});
  }
  if (segmenter.flush() == SegmentStep::Paused) spans.push_back({segmenter.chunk().start, segmenter.chunk().end});
  return spans;
}

TEST(PauseSegmenter, CutsEachReachBetweenPausesNearItsBoundaries) {
  PauseSegmenter segmenter;
  const auto spans = chunks(segmenter, reaches(3, 1.0, 1.2, 0.0005));
  ASSERT_EQ(spans.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    const double start = 1.0 + r * 2.2, end = start + 1.2;
    // Minimum jerk barely moves at its ends, below the noise's threshold for about 0.15 s.
    EXPECT_NEAR(spans[r].start, start, 0.25) << "reach " << r;
    EXPECT_NEAR(spans[r].end, end, 0.25) << "reach " << r;
  }
}

TEST(PauseSegmenter, OffersTheOngoingChunkEverySampleWhileMoving) {
  PauseSegmenter segmenter;
  std::size_t last = 0, grew = 0;
  for (const auto& s : reaches(1, 1.0, 1.2, 0.0)) {
    const auto step = segmenter.add(s);
    if (step == SegmentStep::Started || step == SegmentStep::Moving) {
      EXPECT_TRUE(segmenter.moving());
      EXPECT_FALSE(segmenter.chunk().complete);
      EXPECT_EQ(segmenter.chunk().count, last + (step == SegmentStep::Started ? segmenter.chunk().count : 1));
      EXPECT_DOUBLE_EQ(segmenter.chunk().end, s.time);
      last = segmenter.chunk().count;
      ++grew;
    }
    if (step == SegmentStep::Paused) {
      EXPECT_TRUE(segmenter.chunk().complete);
      EXPECT_LE(segmenter.chunk().count, last);  // the pause's still samples are not the chunk's
      last = 0;
    }
  }
  EXPECT_GT(grew, 80u);
}

TEST(PauseSegmenter, LearnsTheSensorsNoiseSoNoiseIsNeverAMotion) {
  PauseSegmenter segmenter;
  // Noise of 3 mm per axis at 100 Hz is, even smoothed, well above
  // min_speed: only the model of still displacement keeps it from starting motions.
  const auto spans = chunks(segmenter, reaches(0, 20.0, 1.0, 0.003, 7));
  EXPECT_TRUE(spans.size() <= 1u) << spans.size() << " chunks in noise";
  EXPECT_GT(segmenter.threshold(), segmenter.options().min_speed);
}

TEST(PauseSegmenter, AFastWaveIsOneChunk) {
  // A hand that turns at the end of each stroke slows for a few ticks only.
  PauseSegmenter segmenter;
  std::vector<EffectorSample> samples;
  double t = 0.0;
  for (; t < 1.0; t += kDt) samples.push_back(at(t, Eigen::Vector3d::Zero()));
  for (double s = 0.0; s < 2.4; s += kDt, t += kDt) {
    samples.push_back(at(t, Eigen::Vector3d(0.0, 0.08 * std::sin(2 * M_PI * s / 0.8), 0.0)));
  }
  for (double s = 0.0; s < 1.0; s += kDt, t += kDt) samples.push_back(at(t, Eigen::Vector3d::Zero()));
  const auto spans = chunks(segmenter, samples);
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_NEAR(spans[0].start, 1.0, 0.05);
  EXPECT_NEAR(spans[0].end, 3.4, 0.15);  // the smoothing's lag after an abrupt stop
}

TEST(PauseSegmenter, RejectsNonFiniteSamplesAndTimesThatGoBackAndCountsThem) {
  PauseSegmenter segmenter;
  EXPECT_EQ(segmenter.add(at(0.0, Eigen::Vector3d::Zero())), SegmentStep::Still);
  auto bad = at(0.01, Eigen::Vector3d::Zero());
  bad[Effector::Head].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(segmenter.add(bad), SegmentStep::Rejected);
  EXPECT_THAT(segmenter.problem(), HasSubstr("t = 0.01 s holds a non-finite"));
  EXPECT_EQ(segmenter.add(at(0.0, Eigen::Vector3d::Zero())), SegmentStep::Rejected);
  EXPECT_THAT(segmenter.problem(), HasSubstr("does not come after the previous one"));
  EXPECT_EQ(segmenter.add(at(std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero())), SegmentStep::Rejected);
  EXPECT_EQ(segmenter.rejected(), 3u);
  EXPECT_EQ(segmenter.add(at(0.02, Eigen::Vector3d::Zero())), SegmentStep::Still);
}

TEST(PauseSegmenter, RepeatedIdenticalSamplesAreStillness) {
  PauseSegmenter segmenter;
  for (int i = 0; i < 500; ++i)
    EXPECT_EQ(segmenter.add(at(i * kDt, Eigen::Vector3d(0.1, 0.2, 0.3))), SegmentStep::Still);
  EXPECT_DOUBLE_EQ(segmenter.threshold(), segmenter.options().min_speed);
  EXPECT_EQ(segmenter.flush(), SegmentStep::Still);
}

TEST(PauseSegmenter, AGapInTheStreamEndsTheMotionAtItsLastSample) {
  PauseSegmenter segmenter;
  auto samples = reaches(1, 1.0, 1.2, 0.0);
  samples.resize(160);  // stops half-way through the reach
  for (const auto& s : samples) segmenter.add(s);
  ASSERT_TRUE(segmenter.moving());
  EXPECT_EQ(segmenter.add(at(samples.back().time + 2.0, Eigen::Vector3d::Zero())), SegmentStep::Paused);
  EXPECT_DOUBLE_EQ(segmenter.chunk().end, samples.back().time);
}

TEST(PauseSegmenter, ATooLongMotionIsCutIntoChunksOfMaxChunkS) {
  PauseOptions options;
  options.max_chunk_s = 2.0;
  PauseSegmenter segmenter(options);
  std::vector<EffectorSample> samples;
  double t = 0.0;
  for (; t < 0.5; t += kDt) samples.push_back(at(t, Eigen::Vector3d::Zero()));
  for (double s = 0.0; s < 7.0; s += kDt, t += kDt) samples.push_back(at(t, Eigen::Vector3d(0.5 * s, 0.0, 0.0)));
  const auto spans = chunks(segmenter, samples);
  ASSERT_GE(spans.size(), 3u);
  for (const auto& s : spans) EXPECT_LE(s.end - s.start, 2.0 + 1e-9);
}

TEST(PauseSegmenter, ASingleSampleMotionIsNoChunk) {
  PauseSegmenter segmenter;
  for (int i = 0; i < 100; ++i) segmenter.add(at(i * kDt, Eigen::Vector3d::Zero()));
  segmenter.add(at(1.0, Eigen::Vector3d(0.05, 0.0, 0.0)));  // one spike
  for (int i = 1; i < 100; ++i)
    EXPECT_EQ(segmenter.add(at(1.0 + i * kDt, Eigen::Vector3d::Zero())), SegmentStep::Still);
}

TEST(PauseSegmenter, RefusesOptionsOutOfRangeNamingThem) {
  PauseOptions options;
  options.pause_s = 0.0;
  try {
    PauseSegmenter segmenter(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("pause_s = 0 s is not a finite number > 0"));
  }
}

}  // namespace
}  // namespace selfsim::segmentation
