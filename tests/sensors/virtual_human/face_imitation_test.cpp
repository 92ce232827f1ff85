// The virtual human's face imitating the robot's face: region by region, each region after
// its own seeded delay, only with its probability (and sometimes only the mouth), and now
// and then a region moving without imitating anything. In a Performer, the face tracker's
// points of the imitated region move and the others stay.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "face_imitation.hpp"
#include "face_model.hpp"
#include "performer.hpp"
#include "scenario.hpp"

namespace {

using namespace selfsim::virtual_human;
using ::testing::HasSubstr;

const std::vector<std::string> kJoints = {"right_brow_inner", "left_brow_inner", "jaw", "elbow"};
constexpr double kDt = 0.01;

FaceImitationOptions options() {
  FaceImitationOptions o;
  o.links = {{"right_brow_inner", "right_eye_brow", "right_brow_up", "right_brow_down", 80.0, 0.0},
             {"left_brow_inner", "left_eye_brow", "left_brow_up", "left_brow_down", 80.0, 0.0},
             {"jaw", "mouth", "mouth_open", "", 4.0, 0.0}};
  o.default_probability = 1.0;
  o.mouth_only = 0.0;
  o.distraction_rate = 0.0;
  o.gain_spread = 0.0;
  return o;
}

double weight_of(const FaceImitation& face, const std::string& expression) {
  for (const auto& [name, w] : face.target()) {
    if (name == expression) return w;
  }
  return 0.0;
}

// The robot raises both brows and opens its jaw at `at` (a quick step, then held).
Eigen::VectorXd robot_at(double t, double at) {
  const double s = std::clamp((t - at) / 0.3, 0.0, 1.0);
  Eigen::VectorXd q(4);
  q << 0.01 * s, 0.01 * s, 0.2 * s, 0.0;
  return q;
}

// When each expression's weight first passes 0.1.
std::map<std::string, double> first_moves(FaceImitation& face, double robot_start, double seconds) {
  std::map<std::string, double> first;
  for (double t = 0.0; t < seconds; t += kDt) {
    face.step(t, robot_at(t, robot_start));
    for (const auto& [name, w] : face.target()) {
      if (w > 0.1 && !first.count(name)) first[name] = t;
    }
  }
  return first;
}

TEST(FaceImitation, EachRegionFollowsTheRobotAfterItsOwnDelay) {
  FaceImitation face(options(), kJoints, FaceModel::expressions(), 3);
  const auto first = first_moves(face, 1.0, 6.0);
  for (const auto& [region, expression] : std::vector<std::pair<std::string, std::string>>{
           {"right_eye_brow", "right_brow_up"}, {"left_eye_brow", "left_brow_up"}, {"mouth", "mouth_open"}}) {
    const double delay = face.delay(region);
    EXPECT_GE(delay, 0.3) << region;
    EXPECT_LE(delay, 1.5) << region;
    ASSERT_TRUE(first.count(expression)) << region << " never followed the robot";
    // The robot starts at 1 s; the face starts one delay later and takes a moment to show.
    EXPECT_GT(first.at(expression), 1.0 + delay) << region;
    EXPECT_LT(first.at(expression), 1.0 + delay + 0.6) << region;
  }
  EXPECT_NEAR(weight_of(face, "right_brow_up"), 0.8, 0.02) << "the held pose, at the link's gain";
  EXPECT_NEAR(weight_of(face, "mouth_open"), 0.8, 0.02);
  EXPECT_EQ(face.imitated_regions(), (std::vector<std::string>{"left_eye_brow", "mouth", "right_eye_brow"}));
}

TEST(FaceImitation, DifferentSeedsAreDifferentPeopleAndTheSameSeedTheSamePerson) {
  const FaceImitation a(options(), kJoints, FaceModel::expressions(), 1);
  const FaceImitation again(options(), kJoints, FaceModel::expressions(), 1);
  const FaceImitation b(options(), kJoints, FaceModel::expressions(), 2);
  for (const auto& region : a.regions()) EXPECT_EQ(a.delay(region), again.delay(region)) << region;
  bool differ = false;
  for (const auto& region : a.regions()) differ = differ || a.delay(region) != b.delay(region);
  EXPECT_TRUE(differ) << "another seed, other delays";
  // The regions of one person answer at different delays.
  EXPECT_NE(a.delay("mouth"), a.delay("right_eye_brow"));
}

TEST(FaceImitation, SomePeopleImitateOnlyTheMouth) {
  FaceImitationOptions o = options();
  o.mouth_only = 1.0;  // every movement: only its mouth
  FaceImitation face(o, kJoints, FaceModel::expressions(), 5);
  const auto first = first_moves(face, 1.0, 6.0);
  EXPECT_TRUE(first.count("mouth_open"));
  EXPECT_FALSE(first.count("right_brow_up"));
  EXPECT_FALSE(first.count("left_brow_up"));
  EXPECT_EQ(face.imitated_regions(), std::vector<std::string>{"mouth"});

  FaceImitationOptions never_brows = options();
  never_brows.probability = {{"right_eye_brow", 0.0}, {"left_eye_brow", 0.0}};
  FaceImitation other(never_brows, kJoints, FaceModel::expressions(), 5);
  const auto moved = first_moves(other, 1.0, 6.0);
  EXPECT_TRUE(moved.count("mouth_open"));
  EXPECT_FALSE(moved.count("right_brow_up")) << "a region imitated with probability 0 stays where it is";
}

TEST(FaceImitation, AtRandomARegionMovesWithoutImitatingAnything) {
  FaceImitationOptions o = options();
  o.distraction_rate = 2.0;
  FaceImitation face(o, kJoints, FaceModel::expressions(), 9);
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(4);  // the robot never moves
  int distracted = 0, moved = 0;
  std::vector<std::string> regions;
  for (double t = 0.0; t < 20.0; t += kDt) {
    face.step(t, still);
    EXPECT_TRUE(face.imitated_regions().empty());
    if (!face.distraction().empty()) {
      ++distracted;
      if (std::find(regions.begin(), regions.end(), face.distraction()) == regions.end()) {
        regions.push_back(face.distraction());
      }
    }
    moved += !face.target().empty();
  }
  EXPECT_GT(distracted, 100) << "ticks with a distraction";
  EXPECT_GT(moved, 100) << "the face moved though the robot never did";
  EXPECT_GE(regions.size(), 2u) << "distractions move one region or another";
  const auto events = face.take_events();
  EXPECT_TRUE(std::any_of(events.begin(), events.end(),
                          [](const FaceImitationEvent& e) { return e.type == "human_face_distraction"; }));
}

TEST(FaceImitation, UnknownJointsAndExpressionsAreNamedWithTheNearest) {
  FaceImitationOptions o = options();
  o.links[0].robot_joint = "right_brow_innr";
  EXPECT_THAT(
      [&] {
        try {
          FaceImitation(o, kJoints, FaceModel::expressions(), 1);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("robot joint 'right_brow_innr', which the robot model does not have (did you mean "
                "'right_brow_inner'?)"));
  o = options();
  o.links[2].raises = "mouth_opn";
  try {
    FaceImitation(o, kJoints, FaceModel::expressions(), 1);
    ADD_FAILURE() << "an unknown expression is refused";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'mouth_open'"));
  }
}

TEST(FaceImitation, ARobotWithNoneOfTheFacesJointsHasNoFaceToImitate) {
  const std::vector<std::string> arm{"panda_joint1", "panda_joint2"};
  const FaceImitation face(options(), arm, FaceModel::expressions(), 1);
  EXPECT_TRUE(face.regions().empty());
}

// In a performer, the face tracker's mouth points follow Leo's jaw, and its brows stay.
TEST(FaceImitation, InAnImitateStepTheTrackedMouthFollowsTheRobotsJaw) {
  PerformerOptions o;
  o.face.point_noise_px = 0.0;
  o.face.mean_blink_interval_s = 0.0;
  o.face_imitation = options();
  o.face_imitation.probability = {{"right_eye_brow", 0.0}, {"left_eye_brow", 0.0}};
  Performer p(Body{BodyProportions{}},
              Scenario::parse("steps:\n  - imitate: 8\n    distraction_rate: 0\n", "test.yaml", "."), o, {}, kJoints,
              4);
  p.step(0.0, robot_at(0.0, 1.0));
  const auto rest = p.face(0.0, "test");
  const auto index = [&](const std::string& name) { return *rest.index_of(name); };
  for (double t = kDt; t < 5.0; t += kDt) p.step(t, robot_at(t, 1.0));
  const auto now = p.face(5.0, "test");
  EXPECT_GT(now.points[index("lower_lip")].y() - rest.points[index("lower_lip")].y(), 4.0)
      << "pixels: the jaw drop is imitated";
  EXPECT_LT((now.points[index("right_brow_inner")] - rest.points[index("right_brow_inner")]).norm(), 1e-6)
      << "a region the person does not imitate stays";
  EXPECT_EQ(p.truth().imitated_face_regions, std::vector<std::string>{"mouth"});
}

}  // namespace
