// Face map files and the face mapper: a saved map loads and maps every frame exactly as
// it did; a map for another robot or region is refused with a sentence naming the file; a
// frame lacking a region's point, or with a NaN in it, leaves that region unmapped and is
// counted, while the other regions are mapped; and regions mapped separately read one
// raised brow, which no babbled pose showed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "../../support/files.hpp"
#include "selfsim/mapping/face_map.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/util/error.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = selfsim::mapping;
using ::testing::HasSubstr;

const fs::path kLeo = fs::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf";

const auto kNames = std::make_shared<const std::vector<std::string>>(
    std::vector<std::string>{"nose_tip", "left_eye_inner", "right_eye_inner", "left_brow_inner", "left_brow_outer",
                             "right_brow_inner", "right_brow_outer"});

// A face whose brows are raised by `left` and `right` (Leo's brow joints, metres: 0.012
// is fully raised), seen at `scale`, with a little noise.
selfsim::mocap::FaceFrame face(double left, double right, std::mt19937_64& random, double scale = 1.0) {
  std::normal_distribution<double> noise(0.0, 0.05);
  selfsim::mocap::FaceFrame f;
  f.names = kNames;
  const auto at = [&](double x, double y) {
    return Eigen::Vector2d(320 + scale * x + noise(random), 240 + scale * y + noise(random));
  };
  const double lift_left = 500.0 * left, lift_right = 500.0 * right;  // px per metre of the brow joint
  f.points = {at(0, 12),
              at(11, -10),
              at(-11, -10),
              at(10, -23 - lift_left),
              at(38, -25 - 1.3 * lift_left * lift_left / 6.0),
              at(-10, -23 - lift_right),
              at(-38, -25 - 1.3 * lift_right * lift_right / 6.0)};
  return f;
}

// A region's map trained on both brows moving together (the babbling never moved one alone).
mapping::FaceRegionMap brow_map(const std::string& side, const std::string& robot = "leo") {
  mapping::FaceRegionMap m;
  m.robot = robot;
  m.region = side + "_eye_brow";
  m.points = {side + "_brow_inner", side + "_brow_outer"};
  m.joints = {side + "_brow_inner"};
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> lift(-0.008, 0.012);
  Eigen::MatrixXd x(4, 30), y(1, 30);
  for (int i = 0; i < 30; ++i) {
    const double both = lift(random);
    x.col(i) = *mapping::normalised_face_points(face(both, both, random), m.points);
    y(0, i) = both;
  }
  const auto fit = m.network.fit(x, y);
  m.samples = fit.samples;
  m.training_rms = fit.rms;
  return m;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(FaceMapFile, ALoadedMapMapsEveryFrameExactlyAsTheSavedOne) {
  const auto dir = selfsim::test_support::scratch_dir("face_map_file");
  const mapping::FaceRegionMap saved = brow_map("left");
  mapping::save_face_map(saved, dir / "left.yaml");
  const mapping::FaceRegionMap loaded = mapping::load_face_map(dir / "left.yaml", {"leo", "left_eye_brow"});
  EXPECT_EQ(loaded.robot, "leo");
  EXPECT_EQ(loaded.region, "left_eye_brow");
  EXPECT_EQ(loaded.points, saved.points);
  EXPECT_EQ(loaded.joints, saved.joints);
  EXPECT_EQ(loaded.samples, 30u);
  EXPECT_EQ(loaded.network.hidden(), 7);
  std::mt19937_64 random(11);
  Eigen::VectorXd a(1), b(1);
  for (int i = 0; i < 20; ++i) {
    const auto x = *mapping::normalised_face_points(face(0.001 * i - 0.008, 0.0, random), saved.points);
    saved.network.map(x, a);
    loaded.network.map(x, b);
    EXPECT_EQ(a[0], b[0]);
  }
  fs::remove_all(dir);
}

TEST(FaceMapFile, AMapForAnotherRobotOrRegionIsRefusedNamingTheFile) {
  const auto dir = selfsim::test_support::scratch_dir("face_map_refused");
  mapping::save_face_map(brow_map("left", "baxter"), dir / "baxter.yaml");
  const std::string robot = error_of([&] { (void)mapping::load_face_map(dir / "baxter.yaml", {"leo", ""}); });
  EXPECT_THAT(robot, HasSubstr((dir / "baxter.yaml").string()));
  EXPECT_THAT(robot, HasSubstr("this face map was trained for robot 'baxter', not 'leo'"));
  mapping::save_face_map(brow_map("left"), dir / "left.yaml");
  EXPECT_THAT(error_of([&] {
                (void)mapping::load_face_map(dir / "left.yaml", {"leo", "mouth"});
              }),
              HasSubstr("this face map was trained for region 'left_eye_brow', not 'mouth'"));
  // A hand-edited file: every problem at its line.
  std::string text = mapping::face_map_to_yaml(brow_map("left"));
  text.replace(text.find("hidden: 7"), 9, "hidden: 6");
  std::ofstream(dir / "edited.yaml") << text;
  const std::string edited = error_of([&] { (void)mapping::load_face_map(dir / "edited.yaml"); });
  EXPECT_THAT(edited, HasSubstr("'model.hidden_weights' must be a list of 6 rows, one per hidden node"));
  EXPECT_THAT(edited, HasSubstr((dir / "edited.yaml").string() + ":"));
  fs::remove_all(dir);
}

TEST(FaceMapper, AFrameWithANaNOrWithoutAPointLeavesItsRegionUnmappedAndCounted) {
  const auto model = selfsim::robot::RobotModel::load(kLeo);
  mapping::FaceMapper mapper(model, {brow_map("left"), brow_map("right")});
  std::mt19937_64 random(5);
  mapping::OtherJointState out;
  ASSERT_TRUE(mapper.map(face(0.01, 0.01, random), out));
  const auto left = *model.find_dof("left_brow_inner"), right = *model.find_dof("right_brow_inner");
  EXPECT_EQ(out.mapped[left], 1);
  EXPECT_EQ(out.mapped[right], 1);
  EXPECT_TRUE(mapper.skipped().empty());

  auto broken = face(0.0, 0.0, random);
  broken.points[4].x() = std::numeric_limits<double>::quiet_NaN();  // left_brow_outer
  const double right_before = out.positions[static_cast<Eigen::Index>(right)];
  ASSERT_TRUE(mapper.map(broken, out)) << "the right brow is still mapped";
  EXPECT_EQ(out.mapped[left], 0);
  EXPECT_EQ(out.mapped[right], 1);
  EXPECT_NE(out.positions[static_cast<Eigen::Index>(right)], right_before);
  ASSERT_EQ(mapper.skipped(), std::vector<std::size_t>{0});
  EXPECT_EQ(mapper.status()[0].dropped, 1u);
  EXPECT_EQ(mapper.status()[0].last_problem, "point 'left_brow_outer' is not finite");
  EXPECT_TRUE(out.positions.allFinite());

  auto partial = face(0.0, 0.0, random);
  auto names = *kNames;
  names.pop_back();  // no right_brow_outer
  partial.names = std::make_shared<const std::vector<std::string>>(names);
  partial.points.pop_back();
  ASSERT_TRUE(mapper.map(partial, out));
  EXPECT_EQ(mapper.status()[1].dropped, 1u);
  EXPECT_EQ(mapper.status()[1].last_problem, "the frame lacks point 'right_brow_outer'");

  auto blind = face(0.0, 0.0, random);
  blind.points[0].y() = std::numeric_limits<double>::infinity();  // the nose tip
  EXPECT_FALSE(mapper.map(blind, out)) << "no region without the reference point";
  EXPECT_EQ(mapper.status()[0].last_problem, "the reference point 'nose_tip' is not finite");
}

TEST(FaceMapper, MapsForAnotherRobotOrTwiceTheSameRegionAreRefused) {
  const auto model = selfsim::robot::RobotModel::load(kLeo);
  EXPECT_THAT(error_of([&] { mapping::FaceMapper(model, {brow_map("left", "baxter")}); }),
              HasSubstr("was trained for robot 'baxter', but the robot is 'leo'"));
  EXPECT_THAT(error_of([&] {
                mapping::FaceMapper(model, {brow_map("left"), brow_map("left")});
              }),
              HasSubstr("region 'left_eye_brow' has two face maps"));
}

// Thesis 3.1.6: the babbling only raised both brows together; mapped region by region,
// one raised brow comes out as one raised brow, wherever and however big the face is.
TEST(FaceMapper, RegionsMappedSeparatelyReadOneRaisedBrow) {
  const auto model = selfsim::robot::RobotModel::load(kLeo);
  mapping::FaceMapper mapper(model, {brow_map("left"), brow_map("right")});
  const auto left = static_cast<Eigen::Index>(*model.find_dof("left_brow_inner"));
  const auto right = static_cast<Eigen::Index>(*model.find_dof("right_brow_inner"));
  std::mt19937_64 random(8);
  mapping::OtherJointState out;
  ASSERT_TRUE(mapper.map(face(0.011, 0.0, random, 1.3), out));
  EXPECT_NEAR(out.positions[left], 0.011, 0.0015) << "the left brow is up";
  EXPECT_NEAR(out.positions[right], 0.0, 0.0015) << "the right brow stays";
  ASSERT_TRUE(mapper.map(face(-0.004, 0.009, random, 0.8), out));
  EXPECT_NEAR(out.positions[left], -0.004, 0.0015);
  EXPECT_NEAR(out.positions[right], 0.009, 0.0015);
}

}  // namespace
