// ReadingAssembler: a zone's reading taken from whole-suit mocap frames, whatever the
// order of their channels, and frames that lack a channel or hold a NaN refused and
// counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "selfsim/mapping/reading_assembler.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::mapping;
using selfsim::mocap::MocapFrame;
using ::testing::HasSubstr;

namespace {

MocapFrame frame(std::vector<std::string> channels, std::vector<double> values) {
  MocapFrame f;
  f.t = 1.5;
  f.source = "sensor.suit";
  f.channels = std::make_shared<const std::vector<std::string>>(std::move(channels));
  f.values = std::move(values);
  return f;
}

}  // namespace

TEST(ReadingAssembler, TakesTheZoneChannelsInTheZoneOrder) {
  ReadingAssembler assembler({"arm.Zrotation", "arm.Xrotation"});
  const MocapFrame f = frame({"hips.Xposition", "arm.Xrotation", "head.Yrotation", "arm.Zrotation"}, {0.1, 20, 5, -30});
  Eigen::VectorXd reading(2);
  ASSERT_TRUE(assembler.assemble(f, reading));
  EXPECT_EQ(reading, Eigen::Vector2d(-30, 20));
  EXPECT_EQ(assembler.dropped_missing() + assembler.dropped_non_finite(), 0u);
  EXPECT_EQ(assembler.last_problem(), "");
}

TEST(ReadingAssembler, RefusesAFrameWithoutOneOfTheChannels) {
  ReadingAssembler assembler({"arm.Zrotation", "arm.Xrotation"});
  Eigen::VectorXd reading = Eigen::Vector2d(7, 7);
  EXPECT_FALSE(assembler.assemble(frame({"arm.Zrotation"}, {4}), reading));
  EXPECT_EQ(assembler.dropped_missing(), 1u);
  EXPECT_EQ(assembler.last_problem(), "the mocap frame at t = 1.5 s from 'sensor.suit' has no channel 'arm.Xrotation'");
  EXPECT_EQ(reading, Eigen::Vector2d(7, 7));  // left as it was
  MocapFrame no_names;
  EXPECT_FALSE(assembler.assemble(no_names, reading));
  MocapFrame too_few = frame({"arm.Zrotation", "arm.Xrotation"}, {1});
  EXPECT_FALSE(assembler.assemble(too_few, reading));
  EXPECT_THAT(assembler.last_problem(), HasSubstr("holds only 1 values"));
  EXPECT_EQ(assembler.dropped_missing(), 3u);
}

TEST(ReadingAssembler, RefusesANonFiniteValueAndNamesItsChannel) {
  ReadingAssembler assembler({"arm.Zrotation", "arm.Xrotation"});
  Eigen::VectorXd reading(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(assembler.assemble(frame({"arm.Xrotation", "arm.Zrotation"}, {nan, 3}), reading));
  EXPECT_EQ(assembler.dropped_non_finite(), 1u);
  EXPECT_THAT(assembler.last_problem(), HasSubstr("holds nan for channel 'arm.Xrotation'"));
  EXPECT_TRUE(assembler.assemble(frame({"arm.Xrotation", "arm.Zrotation"}, {2, 3}), reading));
  EXPECT_EQ(reading, Eigen::Vector2d(3, 2));
}

TEST(ReadingAssembler, FollowsAChangeOfChannelTable) {
  ReadingAssembler assembler({"arm.Zrotation", "arm.Xrotation"});
  Eigen::VectorXd reading(2);
  MocapFrame f = frame({"arm.Zrotation", "arm.Xrotation"}, {1, 2});
  ASSERT_TRUE(assembler.assemble(f, reading));
  EXPECT_EQ(reading, Eigen::Vector2d(1, 2));
  f.values = {3, 4};  // the same table, new values
  ASSERT_TRUE(assembler.assemble(f, reading));
  EXPECT_EQ(reading, Eigen::Vector2d(3, 4));
  const MocapFrame swapped = frame({"head.Yrotation", "arm.Xrotation", "arm.Zrotation"}, {0, 5, 6});
  ASSERT_TRUE(assembler.assemble(swapped, reading));
  EXPECT_EQ(reading, Eigen::Vector2d(6, 5));
  ASSERT_TRUE(assembler.assemble(f, reading));
  EXPECT_EQ(reading, Eigen::Vector2d(3, 4));
}

TEST(ReadingAssembler, RefusesAVectorOfTheWrongSize) {
  ReadingAssembler assembler({"arm.Zrotation", "arm.Xrotation"});
  Eigen::VectorXd reading(3);
  EXPECT_THROW((void)assembler.assemble(frame({"arm.Zrotation", "arm.Xrotation"}, {1, 2}), reading), selfsim::Error);
  EXPECT_THROW(ReadingAssembler(std::vector<std::string>{}), selfsim::Error);
}
