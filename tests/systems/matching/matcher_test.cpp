// The matchers on Leo's repertoire. The DTW matcher: each of Leo's movements, performed at
// another speed, shifted and with sensor noise, is decided to be itself early in every
// chunk and judged so at its end (a push with the blend nearest to where it pressed). The
// Movement Axis matcher as the thesis has it: its distance puts each whole chunk nearest
// its own movement, but its votes, declared after 20 observations, come too soon (early
// in a motion the hand has hardly moved). Both: motions Leo never makes are "not one of
// mine"; chunks too short to judge, or an empty repertoire, have a defined verdict.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "leo_test_util.hpp"
#include "selfsim/matching/matcher.hpp"
#include "selfsim/matching/movement_axis_matcher.hpp"
#include "selfsim/matching/recognizer.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::matching {
namespace {

using ::testing::HasSubstr;
using testing::leo;
using testing::perform;
using testing::Performance;

class BothMatchers : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Matcher> matcher() const { return make_matcher(GetParam(), leo().movements, MatcherOptions{}); }
  std::vector<ChunkVerdict> run(const std::vector<EffectorSample>& samples) const {
    auto m = matcher();
    return recognize(samples, segmentation::PauseOptions{}, *m);
  }
};

class DtwOnly : public BothMatchers {};

TEST_P(DtwOnly, EachOfLeosMovementsPerformedByAnotherIsDecidedAndJudgedToBeItselfInEveryChunk) {
  const std::vector<std::pair<std::string, motor_system::PoseParameters>> movements{
      {"push", {{"x", 0.30}, {"y", -0.17}}}, {"point", {}}, {"wave", {}}, {"reach", {}}, {"nod", {}}, {"shrug", {}}};
  for (const auto& [name, parameters] : movements) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Performance how;
      how.seed = seed;
      how.speed = 0.65 + 0.1 * seed;
      how.offset = Eigen::Vector3d(0.01 * seed, -0.01, 0.005);
      const auto verdicts = run(perform(name, parameters, how));
      ASSERT_FALSE(verdicts.empty()) << name;
      for (const auto& v : verdicts) {
        EXPECT_EQ(v.final_movement, name)
            << GetParam() << ": chunk [" << v.start << ", " << v.end << "] of " << name << " seed " << seed;
        EXPECT_EQ(v.movement, name) << "decided at " << v.fraction_seen;
      }
    }
  }
}

TEST_P(DtwOnly, APushComesWithTheBlendNearestToWhereItPressed) {
  const auto verdicts = run(perform("push", {{"x", 0.35}, {"y", -0.28}}));
  ASSERT_FALSE(verdicts.empty());
  ASSERT_EQ(verdicts.front().final_movement, "push");
  ASSERT_TRUE(verdicts.front().final_model);
  const auto& blend = leo().movements->parts()[*verdicts.front().final_model].parameters;
  EXPECT_NEAR(blend.at("x"), 0.35, 0.05);
  EXPECT_NEAR(blend.at("y"), -0.28, 0.05);
}

// The right hand circles high beside the head: nothing Leo does.
std::vector<EffectorSample> circle_overhead() {
  auto samples = perform("nod", {}, Performance{});  // for the left hand and head at rest
  samples.resize(100);
  const Eigen::Vector3d centre = samples.front().points[2] + Eigen::Vector3d(0.0, -0.35, 0.25);
  double t = samples.back().time;
  for (int i = 0; i < 300; ++i) {
    t += 0.01;
    auto s = samples.front();
    s.time = t;
    const double a = 2 * M_PI * i / 150.0;
    s.points[0] = centre + 0.15 * Eigen::Vector3d(std::cos(a), 0.0, std::sin(a));
    samples.push_back(s);
  }
  for (int i = 0; i < 100; ++i) {
    auto s = samples.back();
    s.time += 0.01;
    samples.push_back(s);
  }
  return samples;
}

TEST_P(DtwOnly, AMotionLeoNeverMakesIsNotOneOfHis) {
  const auto verdicts = run(circle_overhead());
  ASSERT_FALSE(verdicts.empty());
  for (const auto& v : verdicts) {
    EXPECT_FALSE(v.final_model.has_value()) << GetParam() << " took it for " << v.final_movement;
    EXPECT_FALSE(v.model.has_value()) << GetParam() << " decided " << v.movement;
  }
}

TEST_P(BothMatchers, AChunkTooShortToJudgeIsNotOneOfMine) {
  auto m = matcher();
  m->begin(0.0);
  EffectorSample s = perform("nod", {}).front();
  m->add(s);
  const auto state = m->finish(0.01);
  EXPECT_TRUE(state.decided);
  EXPECT_FALSE(state.candidate.has_value());
}

TEST_P(BothMatchers, AnEmptyRepertoireRecognisesNothing) {
  auto m = make_matcher(GetParam(), std::make_shared<const OwnMovements>(std::vector<OwnMovementPart>{}), {});
  const auto verdicts = recognize(perform("wave", {}), segmentation::PauseOptions{}, *m);
  ASSERT_FALSE(verdicts.empty());
  for (const auto& v : verdicts) {
    EXPECT_FALSE(v.model.has_value());
    EXPECT_FALSE(v.final_model.has_value());
  }
}

INSTANTIATE_TEST_SUITE_P(Matchers, BothMatchers, ::testing::Values("movement_axis", "dtw"));
INSTANTIATE_TEST_SUITE_P(Matchers, DtwOnly, ::testing::Values("dtw"));

// Every chunk of each of Leo's movements, performed by another: what each matcher decided
// and when.
struct Decisions {
  int chunks = 0, right = 0;
  double fraction = 0.0;
  std::string log;  // the wrong ones
};
Decisions decisions(const std::string& kind) {
  Decisions d;
  for (const std::string name : {"push", "point", "wave", "reach", "nod", "shrug"}) {
    const motor_system::PoseParameters parameters =
        name == "push" ? motor_system::PoseParameters{{"x", 0.25}, {"y", -0.1}} : motor_system::PoseParameters{};
    auto m = make_matcher(kind, leo().movements, {});
    for (const auto& v : recognize(perform(name, parameters), {}, *m)) {
      ++d.chunks;
      d.right += v.movement == name ? 1 : 0;
      if (v.movement != name) d.log += name + " taken for '" + v.movement + "'; ";
      d.fraction += v.fraction_seen;
    }
  }
  d.fraction /= d.chunks;
  return d;
}

TEST(Matchers, DtwsEarlyDecisionsAreRightWhereTheMovementAxisVotesDeclareTooSoon) {
  const auto axis = decisions("movement_axis");
  const auto dtw = decisions("dtw");
  EXPECT_EQ(dtw.right, dtw.chunks) << dtw.log;
  EXPECT_LT(dtw.fraction, 0.6);
  // The thesis's rule declares after 20 observations (0.2 s at 100 Hz), when a reach has
  // hardly left the rest pose and looks like a nod: most decisions are wrong.
  EXPECT_LT(axis.right, axis.chunks / 2);
}

TEST(MovementAxisMatcher, TheWholeChunksModelIsNearestItsOwnMovement) {
  const MovementAxisMatcher matcher(leo().movements, {});
  for (const std::string name : {"push", "point", "wave", "reach", "nod", "shrug"}) {
    const motor_system::PoseParameters parameters =
        name == "push" ? motor_system::PoseParameters{{"x", 0.33}, {"y", -0.2}} : motor_system::PoseParameters{};
    const auto samples = perform(name, parameters);
    auto m = make_matcher("movement_axis", leo().movements, {});
    for (const auto& v : recognize(samples, {}, *m)) {
      std::vector<EffectorSample> chunk;
      for (const auto& s : samples) {
        if (s.time >= v.start && s.time <= v.end) chunk.push_back(s);
      }
      const auto model = movement_axis_model(chunk);
      std::size_t nearest = 0;
      for (std::size_t i = 1; i < matcher.models().size(); ++i) {
        if (movement_axis_distance(model, matcher.models()[i]) <
            movement_axis_distance(model, matcher.models()[nearest])) {
          nearest = i;
        }
      }
      EXPECT_EQ(leo().movements->parts()[nearest].movement, name) << "chunk [" << v.start << ", " << v.end << "]";
    }
  }
}

// Two movements along x and y; chunks along x, y, or x then y.
std::shared_ptr<const OwnMovements> two_lines() {
  std::vector<OwnMovementPart> parts(2);
  for (int k = 0; k < 2; ++k) {
    parts[k].movement = k == 0 ? "along_x" : "along_y";
    for (int i = 0; i <= 50; ++i) {
      EffectorSample s;
      s.time = i * 0.01;
      s.points[0] = (k == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()) * 0.006 * i;
      parts[k].samples.push_back(s);
    }
  }
  return std::make_shared<const OwnMovements>(std::move(parts));
}

TEST(MovementAxisMatcher, DeclaresAtTheTwentiethObservationWithATwoThirdsMajorityAndResetsAtANewChunk) {
  MovementAxisMatcher m(two_lines(), {});
  const auto& x = m.repertoire().parts()[0].samples;
  m.begin(0.0);
  MatchState state;
  for (int i = 0; i < 19; ++i) {
    m.add(x[static_cast<std::size_t>(i) + 1]);
    state = m.observe(i * 0.01);
    EXPECT_FALSE(state.decided) << i;
  }
  m.add(x[20]);
  state = m.observe(0.2);
  EXPECT_TRUE(state.decided_now);
  EXPECT_EQ(state.observations, 20u);
  ASSERT_TRUE(state.decision);
  EXPECT_EQ(m.repertoire().parts()[*state.decision].movement, "along_x");
  // A new chunk along y starts afresh.
  m.begin(1.0);
  const auto& y = m.repertoire().parts()[1].samples;
  for (std::size_t i = 1; i < y.size(); ++i) {
    m.add(y[i]);
    state = m.observe(1.0 + i * 0.01);
  }
  state = m.finish(1.5);
  ASSERT_TRUE(state.decision);
  EXPECT_EQ(m.repertoire().parts()[*state.decision].movement, "along_y");
}

TEST(MovementAxisMatcher, VotesSplitBetweenAMovementAndNothingAreNotOneOfMine) {
  MovementAxisMatcher m(two_lines(), {});
  m.begin(0.0);
  // Along x for 12 observations, then two metres away (farther than max_distance from
  // either movement, so "none" gets the votes): no 2/3 majority for along_x.
  EffectorSample s;
  for (int i = 1; i <= 12; ++i) {
    s.points[0] = Eigen::Vector3d(0.006 * i, 0.0, 0.0);
    m.add(s);
    EXPECT_FALSE(m.observe(i * 0.01).decided);
  }
  for (int i = 1; i <= 12; ++i) {
    s.points[0] = Eigen::Vector3d(0.0, 0.0, 2.0 + 0.01 * i);
    m.add(s);
    EXPECT_FALSE(m.observe(0.12 + i * 0.01).decided);
  }
  const auto state = m.finish(0.25);
  EXPECT_TRUE(state.decided);
  EXPECT_FALSE(state.decision);
  EXPECT_FALSE(state.candidate);
}

TEST(Matchers, UnknownKindsAreRefusedWithTheKindsThereAre) {
  try {
    (void)make_matcher("hmm", leo().movements, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no matcher kind 'hmm' (kinds: movement_axis, dtw)"));
  }
}

}  // namespace
}  // namespace selfsim::matching
