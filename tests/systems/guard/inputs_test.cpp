// Bad input: degenerate hulls, pose CSVs with unknown joints or wrong rows, SRDFs and
// allowed-collision files: a clear error, never a crash.
#include <gtest/gtest.h>

#include <fstream>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/guard/convex_hull.hpp"
#include "selfsim/guard/pose_csv.hpp"
#include "selfsim/guard/srdf.hpp"

using namespace selfsim;
using namespace selfsim::guard;
using guard_test::leo;

namespace {
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(GuardInputs, DegenerateHullIsAClearError) {
  const auto model = robot::RobotModel::load(guard_test::data("degenerate.urdf"));
  const std::string msg = error_of([&] { CollisionGuard guard(model, adjacent_pairs(model)); });
  EXPECT_NE(msg.find("plate"), std::string::npos) << msg;
  EXPECT_NE(msg.find("flat.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("degenerate"), std::string::npos) << msg;
  EXPECT_THROW(compute_convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "three points"), Error);
  EXPECT_THROW(compute_convex_hull({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}}, "a line"), Error);
  EXPECT_THROW(compute_convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}}, "nan"), Error);
  CollisionGuard guard(leo(), adjacent_pairs(leo()));
  EXPECT_THROW(guard.add_object({"flat", ConvexMesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}},
                                 Eigen::Isometry3d::Identity(), 0.01}),
               GuardError);
  EXPECT_THROW(
      guard.add_object({"bad_box", robot::Box{Eigen::Vector3d(0.1, 0, 0.1)}, Eigen::Isometry3d::Identity(), 0}),
      GuardError);
}

TEST(GuardInputs, ConvexHullOfACube) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior: dropped
  const ConvexHull hull = compute_convex_hull(pts, "cube");
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.faces.size(), 6u);
  for (const auto& f : hull.faces) {
    const Eigen::Vector3d n =
        (hull.vertices[f[1]] - hull.vertices[f[0]]).cross(hull.vertices[f[2]] - hull.vertices[f[0]]);
    EXPECT_GT(n.dot(hull.vertices[f[0]] - Eigen::Vector3d::Constant(0.5)), 0.0);  // outward
  }
}

TEST(GuardInputs, PoseCsvUnknownJointNamesNearest) {
  const std::string msg = error_of([] { (void)read_pose_csv(guard_test::data("unknown_joint.csv"), leo()); });
  EXPECT_NE(msg.find("unknown_joint.csv:1:13"), std::string::npos) << msg;
  EXPECT_NE(msg.find("right_elbw"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'right_elbow'"), std::string::npos) << msg;
}

TEST(GuardInputs, PoseCsvWrongRowLength) {
  const std::string msg = error_of([] { (void)read_pose_csv(guard_test::data("wrong_length.csv"), leo()); });
  EXPECT_NE(msg.find("wrong_length.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 values"), std::string::npos) << msg;
}

TEST(GuardInputs, PoseCsvOtherErrors) {
  EXPECT_NE(
      error_of([] { (void)read_pose_csv(guard_test::data("not_a_number.csv"), leo()); }).find("'abc' is not a number"),
      std::string::npos);
  EXPECT_NE(error_of([] { (void)parse_pose_csv("right_index_distal\n0\n", "m.csv", leo()); }).find("mimic"),
            std::string::npos);
  EXPECT_NE(error_of([] { (void)parse_pose_csv("right_fingertip_joint\n0\n", "f.csv", leo()); }).find("fixed"),
            std::string::npos);
  EXPECT_NE(error_of([] { (void)parse_pose_csv("jaw,jaw\n0,0\n", "d.csv", leo()); }).find("named twice"),
            std::string::npos);
  EXPECT_NE(error_of([] { (void)parse_pose_csv("", "e.csv", leo()); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { (void)read_pose_csv(guard_test::data("missing.csv"), leo()); }).find("cannot read"),
            std::string::npos);
}

TEST(GuardInputs, PoseCsvNanIsAPoseTheGuardRejects) {
  const PoseTable table = read_pose_csv(guard_test::data("nan.csv"), leo());
  ASSERT_EQ(table.poses.size(), 1u);
  CollisionGuard guard(leo(), adjacent_pairs(leo()));
  EXPECT_EQ(guard.check_pose(table.poses[0]).str(), "nan left_elbow");
}

TEST(GuardInputs, PoseCsvAnyOrderOthersZero) {
  const PoseTable table = parse_pose_csv("left_elbow, right_elbow\n\n0.5, 0.25\n", "o.csv", leo());
  ASSERT_EQ(table.poses.size(), 1u);
  EXPECT_EQ(table.lines[0], 3);
  const Eigen::VectorXd& q = table.poses[0];
  EXPECT_DOUBLE_EQ(q[static_cast<Eigen::Index>(leo().dof_index("left_elbow"))], 0.5);
  EXPECT_DOUBLE_EQ(q[static_cast<Eigen::Index>(leo().dof_index("right_elbow"))], 0.25);
  EXPECT_DOUBLE_EQ(q.cwiseAbs().sum(), 0.75);
}

TEST(GuardInputs, SrdfDisableCollisions) {
  const AllowedCollisions srdf = load_srdf_disabled_collisions(guard_test::data("leo.srdf"));
  EXPECT_EQ(srdf.size(), 6u);
  EXPECT_TRUE(srdf.contains("right_middle_finger", "right_index_finger"));
  EXPECT_EQ(srdf.reason("right_middle_finger", "right_index_finger_distal"), "srdf:Default");
  EXPECT_FALSE(srdf.contains("commented", "out"));
  const std::string msg = error_of(
      [] { (void)parse_srdf_disabled_collisions("<robot>\n<disable_collisions link1=\"a\"/>\n</robot>", "x.srdf"); });
  EXPECT_NE(msg.find("x.srdf:2"), std::string::npos) << msg;
  AllowedCollisions bad;
  bad.add("torso", "right_hnd", "config");
  EXPECT_NE(error_of([&] { CollisionGuard g(leo(), bad); }).find("right_hand"), std::string::npos);
}

TEST(GuardInputs, AllowedFileRoundTripAndErrors) {
  AllowedCollisions set = adjacent_pairs(leo());
  set.add("torso", "head", "never");
  const auto file = std::filesystem::temp_directory_path() / "guard_test_allowed.yaml";
  ComputeAllowedOptions options;
  options.samples = 0;
  save_allowed_collisions(set, leo(), options, file);
  const AllowedFile loaded = load_allowed_collisions(file);
  EXPECT_EQ(loaded.allowed.pairs(), set.pairs());
  EXPECT_EQ(loaded.robot, "leo");
  EXPECT_EQ(loaded.model_hash, model_hash(leo()));
  {
    std::ofstream f(file);
    f << "robot: leo\npairs:\n  - [torso]\n";
  }
  const std::string msg = error_of([&] { (void)load_allowed_collisions(file); });
  EXPECT_NE(msg.find("guard_test_allowed.yaml:3"), std::string::npos) << msg;
  std::filesystem::remove(file);
}

TEST(GuardInputs, AllowedFileReportsEveryMistakeAtOnce) {
  // An unknown key and a short pair: one error, each mistake on its own line with its
  // file:line:column.
  const auto file = std::filesystem::temp_directory_path() / "guard_test_allowed_two.yaml";
  std::ofstream(file) << "robot: leo\nsample: 5\npairs:\n  - [torso, head]\n  - [torso]\n";
  const std::string msg = error_of([&] { (void)load_allowed_collisions(file); });
  std::filesystem::remove(file);
  const std::string name = file.string();
  EXPECT_EQ(msg, name + ":2:1: unknown key 'sample' in the allowed-collision file (did you mean 'samples'?)\n" + name +
                     ":5:5: each pair is [link, link] or [link, link, reason]");
}

TEST(GuardInputs, StoredLeoAllowedFileIsCurrent) {
  const AllowedFile f = load_allowed_collisions(default_allowed_file(guard_test::leo_urdf()));
  EXPECT_EQ(f.robot, "leo");
  EXPECT_EQ(f.model_hash, model_hash(leo())) << "regenerate it: selfsim guard allowed configs/robots/leo/leo.urdf";
  const AllowedCollisions adjacent = adjacent_pairs(leo());
  for (const auto& [a, b, r] : adjacent.pairs()) EXPECT_TRUE(f.allowed.contains(a, b)) << a << " " << b;
}
