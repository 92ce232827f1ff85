// The virtual human's face model: which regions each expression moves (the facial mapping
// learns per region), the minimum-jerk blend, the head's similarity transform, seeded
// noise, natural and deliberate blinks, and its errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../../../sensors/virtual_human/face_model.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim;
using namespace selfsim::virtual_human;
using ::testing::HasSubstr;

namespace {

// No noise and no natural blinks: every point is where the expression puts it.
FaceOptions exact() {
  FaceOptions o;
  o.point_noise_px = 0.0;
  o.mean_blink_interval_s = 0.0;
  return o;
}

std::size_t index_of(const FaceModel& face, const std::string& name) {
  const auto& names = *face.point_names();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << "no point named " << name;
  return static_cast<std::size_t>(it - names.begin());
}

double weight_of(const std::vector<std::pair<std::string, double>>& weights, const std::string& name) {
  for (const auto& [n, w] : weights) {
    if (n == name) return w;
  }
  ADD_FAILURE() << "no weight named " << name;
  return 0.0;
}

const std::vector<std::string> kBrows = {"left_brow_inner",  "left_brow_middle",  "left_brow_outer",
                                         "right_brow_inner", "right_brow_middle", "right_brow_outer"};
const std::vector<std::string> kMouth = {"left_mouth_corner", "right_mouth_corner", "upper_lip", "lower_lip"};

// The names of the points that moved between two shapes.
std::set<std::string> moved(const FaceModel& face, const std::vector<Eigen::Vector2d>& a,
                            const std::vector<Eigen::Vector2d>& b) {
  std::set<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a[i] - b[i]).norm() > 1e-9) out.insert((*face.point_names())[i]);
  }
  return out;
}

double lid_gap(const FaceModel& face, const std::vector<Eigen::Vector2d>& s, const std::string& side) {
  return s[index_of(face, side + "_lower_lid")].y() - s[index_of(face, side + "_upper_lid")].y();
}

}  // namespace

TEST(FaceModel, HasTheFeaturePointsAFaceTrackerReportsAndSharesTheirNames) {
  FaceModel face(FaceOptions{}, 1);
  for (const std::string name :
       {"left_brow_inner", "left_brow_middle", "left_brow_outer", "right_brow_inner", "right_brow_middle",
        "right_brow_outer", "left_eye_outer", "left_eye_inner", "right_eye_outer", "right_eye_inner", "left_upper_lid",
        "left_lower_lid", "right_upper_lid", "right_lower_lid", "left_mouth_corner", "right_mouth_corner", "upper_lip",
        "lower_lip", "nose_tip"}) {
    (void)index_of(face, name);
  }
  const auto a = face.frame(0.0, HeadInImage{{320, 240}, 1.0, 0.0}, "human");
  const auto b = face.frame(0.1, HeadInImage{{320, 240}, 1.0, 0.0}, "human");
  EXPECT_EQ(a.names.get(), face.point_names().get());
  EXPECT_EQ(b.names.get(), face.point_names().get());
  EXPECT_EQ(a.points.size(), face.point_names()->size());
  EXPECT_EQ(a.source, "human");
  EXPECT_DOUBLE_EQ(b.t, 0.1);
  ASSERT_TRUE(a.index_of("nose_tip").has_value());
}

TEST(FaceModel, ListsItsExpressionsInADocumentedOrderStartingWithNeutral) {
  const auto& names = FaceModel::expressions();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "neutral");
  for (const std::string name : {"smile", "sad", "surprise", "anger", "disgust", "brows_up", "brows_down", "mouth_open",
                                 "eyes_closed", "blink", "left_wink", "left_brow_up"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  FaceModel face(exact(), 1);
  const auto w = face.weights(0.0);
  ASSERT_EQ(w.size(), names.size());
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i].first, names[i]);
  EXPECT_DOUBLE_EQ(weight_of(w, "neutral"), 1.0);
}

TEST(FaceModel, ASmileRaisesBothMouthCornersAndLeavesTheBrows) {
  FaceModel face(exact(), 1);
  const auto neutral = face.shape(0.0);
  face.set_expression("smile", 1.0, 0.0, 0.5);
  const auto smile = face.shape(0.5);
  for (const std::string corner : {"left_mouth_corner", "right_mouth_corner"}) {
    const auto i = index_of(face, corner);
    EXPECT_LT(smile[i].y(), neutral[i].y() - 0.03) << corner << " should rise (image y is down)";
  }
  // Both corners move outwards: the mouth widens.
  EXPECT_GT(smile[index_of(face, "left_mouth_corner")].x(), neutral[index_of(face, "left_mouth_corner")].x());
  EXPECT_LT(smile[index_of(face, "right_mouth_corner")].x(), neutral[index_of(face, "right_mouth_corner")].x());
  for (const auto& brow : kBrows) EXPECT_EQ(smile[index_of(face, brow)], neutral[index_of(face, brow)]) << brow;
  EXPECT_EQ(smile[index_of(face, "nose_tip")], neutral[index_of(face, "nose_tip")]);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(0.5), "smile"), 1.0);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(0.5), "neutral"), 0.0);
}

TEST(FaceModel, SurpriseRaisesTheBrowsAndOpensTheLidsAndTheMouth) {
  FaceModel face(exact(), 1);
  const auto neutral = face.shape(0.0);
  face.set_expression("surprise", 1.0, 0.0, 0.0);
  const auto surprise = face.shape(0.0);
  for (const auto& brow : kBrows) {
    EXPECT_LT(surprise[index_of(face, brow)].y(), neutral[index_of(face, brow)].y() - 0.02) << brow;
  }
  for (const std::string side : {"left", "right"}) {
    EXPECT_GT(lid_gap(face, surprise, side), lid_gap(face, neutral, side) * 1.2) << side;
  }
  const auto lips = [&](const std::vector<Eigen::Vector2d>& s) {
    return s[index_of(face, "lower_lip")].y() - s[index_of(face, "upper_lip")].y();
  };
  EXPECT_GT(lips(surprise), lips(neutral) * 2.0);
  EXPECT_EQ(surprise[index_of(face, "nose_tip")], neutral[index_of(face, "nose_tip")]);
}

// The facial mapping trains one network per region: there are expressions that move one
// region, or one side, alone.
TEST(FaceModel, RegionExpressionsMoveOnlyTheirRegion) {
  const std::vector<std::string> left_lids = {"left_upper_lid", "left_lower_lid"};
  const std::vector<std::string> right_lids = {"right_upper_lid", "right_lower_lid"};
  const auto set_of = [](std::initializer_list<std::vector<std::string>> groups) {
    std::set<std::string> out;
    for (const auto& g : groups) out.insert(g.begin(), g.end());
    return out;
  };
  const std::vector<std::pair<std::string, std::set<std::string>>> cases = {
      {"brows_up", set_of({kBrows})},
      {"brows_down", set_of({kBrows})},
      {"left_brow_up", {"left_brow_inner", "left_brow_middle", "left_brow_outer"}},
      {"right_brow_up", {"right_brow_inner", "right_brow_middle", "right_brow_outer"}},
      {"mouth_open", set_of({kMouth})},
      {"eyes_closed", set_of({left_lids, right_lids})},
      {"left_wink", set_of({left_lids})},
      {"right_wink", set_of({right_lids})},
      {"left_brow_inner_up", {"left_brow_inner", "left_brow_middle"}},
      {"right_brow_outer_up", {"right_brow_outer", "right_brow_middle"}},
      {"left_brow_down", {"left_brow_inner", "left_brow_middle", "left_brow_outer"}},
      {"right_eye_wide", set_of({right_lids})},
      {"left_lower_lid_up", {"left_lower_lid"}},
      {"mouth_corners_up", {"left_mouth_corner", "right_mouth_corner"}},
      {"mouth_stretch", {"left_mouth_corner", "right_mouth_corner"}},
      {"upper_lip_up", {"upper_lip"}},
      {"lower_lip_down", {"lower_lip"}},
  };
  for (const auto& [expression, region] : cases) {
    FaceModel face(exact(), 1);
    const auto neutral = face.shape(0.0);
    face.set_expression(expression, 0.8, 0.0, 0.0);
    EXPECT_EQ(moved(face, neutral, face.shape(0.0)), region) << expression;
  }
  // The nose tip is the reference no expression moves.
  for (const auto& expression : FaceModel::expressions()) {
    FaceModel face(exact(), 1);
    const auto neutral = face.shape(0.0);
    face.set_expression(expression, 1.0, 0.0, 0.0);
    EXPECT_EQ(face.shape(0.05)[index_of(face, "nose_tip")], neutral[index_of(face, "nose_tip")]) << expression;
  }
}

TEST(FaceModel, ClosedEyesBringTheLidsTogether) {
  FaceModel face(exact(), 1);
  const auto open = face.shape(0.0);
  face.set_expression("eyes_closed", 1.0, 0.0, 0.0);
  const auto closed = face.shape(0.0);
  for (const std::string side : {"left", "right"}) {
    EXPECT_NEAR(lid_gap(face, closed, side), 0.0, 1e-12) << side;
    EXPECT_GT(lid_gap(face, open, side), 0.04) << side;
  }
  face.set_expression("eyes_closed", 0.5, 0.0, 0.0);
  EXPECT_NEAR(lid_gap(face, face.shape(0.0), "left"), lid_gap(face, open, "left") * 0.5, 1e-12);
}

TEST(FaceModel, TheBlendReachesItsTargetAtBlendTimeAndIsMonotoneAndSmoothOnTheWay) {
  FaceModel face(exact(), 1);
  const auto corner = index_of(face, "left_mouth_corner");
  face.set_expression("smile", 0.8, 1.0, 0.5);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.0), "smile"), 0.0);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.5), "smile"), 0.8);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(3.0), "smile"), 0.8);
  EXPECT_NEAR(weight_of(face.weights(1.25), "smile"), 0.4, 1e-12);  // minimum jerk is symmetric
  double last_weight = -1.0;
  double last_y = 1e9;
  for (int i = 0; i <= 100; ++i) {
    const double t = 1.0 + 0.005 * i;
    const double w = weight_of(face.weights(t), "smile");
    const double y = face.shape(t)[corner].y();
    EXPECT_GE(w, last_weight) << "at t = " << t;
    EXPECT_LE(y, last_y) << "at t = " << t;
    last_weight = w;
    last_y = y;
  }
  // Smooth: it starts and ends at rest (minimum jerk: 10s^3 - 15s^4 + 6s^5).
  EXPECT_LT(weight_of(face.weights(1.025), "smile"), 0.8 * 0.002);
  EXPECT_GT(weight_of(face.weights(1.475), "smile"), 0.8 * 0.998);
}

TEST(FaceModel, ANewExpressionBlendsFromWhereverTheFaceIs) {
  FaceModel face(exact(), 1);
  face.set_expression("smile", 1.0, 0.0, 1.0);
  const auto halfway = face.shape(0.5);
  const double smile_then = weight_of(face.weights(0.5), "smile");
  face.set_expression("surprise", 1.0, 0.5, 1.0);
  EXPECT_EQ(face.shape(0.5), halfway);  // no jump
  EXPECT_DOUBLE_EQ(weight_of(face.weights(0.5), "smile"), smile_then);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.5), "smile"), 0.0);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.5), "surprise"), 1.0);

  face.set_expression("neutral", 0.5, 2.0, 0.0);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(2.0), "surprise"), 0.5);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(2.0), "neutral"), 0.5);
  face.set_expression("neutral", 1.0, 2.0, 0.0);
  FaceModel fresh(exact(), 1);
  EXPECT_EQ(face.shape(2.0), fresh.shape(0.0));
}

TEST(FaceModel, WeightsCombineRegionsForExpressionsNoSingleOneShows) {
  FaceModel face(exact(), 1);
  const auto neutral = face.shape(0.0);
  face.set_weights({{"left_brow_up", 1.0}, {"smile", 0.6}}, 0.0, 0.0);
  const auto cocked = face.shape(0.0);
  EXPECT_LT(cocked[index_of(face, "left_brow_outer")].y(), neutral[index_of(face, "left_brow_outer")].y());
  EXPECT_EQ(cocked[index_of(face, "right_brow_outer")], neutral[index_of(face, "right_brow_outer")]);
  EXPECT_LT(cocked[index_of(face, "right_mouth_corner")].y(), neutral[index_of(face, "right_mouth_corner")].y());
  EXPECT_DOUBLE_EQ(weight_of(face.weights(0.0), "smile"), 0.6);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(0.0), "neutral"), 0.0);
  // Stacked expressions never push the lips or the lids through each other.
  face.set_weights({{"anger", 1.0}, {"sad", 1.0}, {"disgust", 1.0}, {"brows_down", 1.0}}, 0.0, 0.0);
  const auto stacked = face.shape(0.0);
  EXPECT_GT(stacked[index_of(face, "lower_lip")].y(), stacked[index_of(face, "upper_lip")].y());
  EXPECT_GT(lid_gap(face, stacked, "left"), 0.0);
}

TEST(FaceModel, TheHeadMovesThePointsByASimilarityTransform) {
  FaceModel face(exact(), 1);
  face.set_expression("smile", 0.7, 0.0, 0.0);
  const HeadInImage reference{{0.0, 0.0}, 1.0, 0.0};
  const HeadInImage moved_head{{320.0, 240.0}, 1.7, 0.4};
  const auto a = face.frame(0.0, reference, "human");
  const auto b = face.frame(0.0, moved_head, "human");
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    for (std::size_t j = i + 1; j < a.points.size(); ++j) {
      const double da = (a.points[i] - a.points[j]).norm();
      const double db = (b.points[i] - b.points[j]).norm();
      EXPECT_NEAR(db / da, 1.7, 1e-9) << (*a.names)[i] << " to " << (*a.names)[j];
    }
  }
  // At scale 1 the shape is face_width_px wide, centred on the translation.
  const auto shape = face.shape(0.0);
  const auto nose = index_of(face, "nose_tip");
  EXPECT_NEAR((a.points[nose] - 120.0 * shape[nose]).norm(), 0.0, 1e-9);
  // The nose tip sits below the centre by its offset; rotating that downward offset
  // counter-clockwise on the screen (v down) swings it towards the image's right.
  const double offset = 1.7 * 120.0 * shape[nose].y();
  const Eigen::Vector2d expected_nose = moved_head.translation + offset * Eigen::Vector2d(std::sin(0.4), std::cos(0.4));
  EXPECT_NEAR((b.points[nose] - expected_nose).norm(), 0.0, 1e-9);
  // The line from the right eye's outer corner to the left one tilts up on the screen.
  const Eigen::Vector2d eyes = b.points[index_of(face, "left_eye_outer")] - b.points[index_of(face, "right_eye_outer")];
  EXPECT_NEAR(std::atan2(-eyes.y(), eyes.x()), 0.4, 0.05);
  EXPECT_EQ(b.head_translation, moved_head.translation);
  EXPECT_DOUBLE_EQ(b.head_scale, 1.7);
  EXPECT_DOUBLE_EQ(b.head_roll, 0.4);
}

TEST(FaceModel, NoiseIsSeeded) {
  FaceOptions noisy;
  noisy.mean_blink_interval_s = 0.0;
  FaceModel a(noisy, 7);
  FaceModel b(noisy, 7);
  FaceModel c(noisy, 8);
  FaceModel truth(exact(), 7);
  const HeadInImage head{{320.0, 240.0}, 1.0, 0.1};
  double sum_squares = 0.0;
  std::size_t count = 0;
  bool c_differs = false;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.01 * i;
    const auto fa = a.frame(t, head, "human");
    const auto fb = b.frame(t, head, "human");
    const auto fc = c.frame(t, head, "human");
    const auto ft = truth.frame(t, head, "human");
    ASSERT_EQ(fa.points, fb.points) << "at t = " << t;
    c_differs = c_differs || fa.points != fc.points;
    for (std::size_t p = 0; p < fa.points.size(); ++p) {
      sum_squares += (fa.points[p] - ft.points[p]).squaredNorm();
      count += 2;
    }
  }
  EXPECT_TRUE(c_differs);
  EXPECT_NEAR(std::sqrt(sum_squares / static_cast<double>(count)), noisy.point_noise_px, 0.03);
}

TEST(FaceModel, NaturalBlinksCloseTheLidsBrieflyEveryFewSeconds) {
  FaceOptions options;
  options.point_noise_px = 0.0;
  FaceModel face(options, 3);
  const double open = lid_gap(face, FaceModel(exact(), 3).shape(0.0), "left");
  int blinks = 0;
  double closed_since = -1.0;
  double longest = 0.0;
  double open_time = 0.0;
  const double dt = 0.002;
  for (int i = 0; i < 30000; ++i) {  // one minute
    const double t = dt * i;
    const auto s = face.shape(t);
    const double left = lid_gap(face, s, "left");
    EXPECT_DOUBLE_EQ(left, lid_gap(face, s, "right")) << "both eyes blink together, t = " << t;
    EXPECT_LE(left, open + 1e-12);
    if (left == open) open_time += dt;
    const bool closed = left < 0.3 * open;
    if (closed && closed_since < 0.0) {
      ++blinks;
      closed_since = t;
      EXPECT_GT(weight_of(face.weights(t), "blink"), 0.5);
    }
    if (!closed && closed_since >= 0.0) {
      longest = std::max(longest, t - closed_since);
      closed_since = -1.0;
    }
  }
  EXPECT_GE(blinks, 8);  // about 15 a minute
  EXPECT_LE(blinks, 25);
  EXPECT_LT(longest, 0.15);
  EXPECT_GT(open_time, 55.0);  // the eyes are open almost all the time

  // Blinks are part of the seed: the same seed blinks at the same times, another does not.
  FaceModel same(options, 3);
  FaceModel other(options, 4);
  bool other_differs = false;
  for (int i = 0; i < 5000; ++i) {
    const double t = 0.004 * i;
    ASSERT_EQ(same.shape(t), face.shape(t));
    other_differs = other_differs || other.shape(t) != face.shape(t);
  }
  EXPECT_TRUE(other_differs);
}

TEST(FaceModel, ADeliberateBlinkClosesTheLidsAndLeavesTheExpression) {
  FaceModel face(exact(), 1);
  face.set_expression("smile", 1.0, 0.0, 0.0);
  const auto before = face.shape(1.0);
  face.set_expression("blink", 1.0, 1.0, 0.0);  // 0: the options' blink duration, 0.15 s
  const auto shut = face.shape(1.06);
  EXPECT_NEAR(lid_gap(face, shut, "left"), 0.0, 1e-12);
  EXPECT_NEAR(lid_gap(face, shut, "right"), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.06), "blink"), 1.0);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.06), "smile"), 1.0);
  const auto corner = index_of(face, "left_mouth_corner");
  EXPECT_EQ(shut[corner], before[corner]);
  EXPECT_EQ(face.shape(1.16), before);
  EXPECT_DOUBLE_EQ(weight_of(face.weights(1.16), "blink"), 0.0);
}

TEST(FaceModel, AnUnknownExpressionIsNamedWithTheNearestKnownOne) {
  FaceModel face(exact(), 1);
  try {
    face.set_expression("smlie", 1.0, 0.0, 0.5);
    FAIL() << "expected selfsim::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown expression 'smlie'"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'smile'?"));
  }
  try {
    face.set_weights({{"suprise", 1.0}}, 0.0, 0.5);
    FAIL() << "expected selfsim::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'surprise'?"));
  }
  try {
    face.set_expression("xyzzy", 1.0, 0.0, 0.5);
    FAIL() << "expected selfsim::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the known expressions are neutral, smile"));
  }
}

TEST(FaceModel, RefusesBadInputWithASentence) {
  FaceModel face(exact(), 1);
  EXPECT_THAT([&] { face.set_expression("smile", 1.5, 0.0, 0.5); },
              ::testing::ThrowsMessage<Error>(HasSubstr("intensity of expression 'smile' must be in [0, 1]")));
  EXPECT_THAT([&] { face.set_expression("smile", 1.0, 0.0, -1.0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("blend time must be 0 or more seconds")));
  face.set_expression("smile", 1.0, 2.0, 0.5);
  EXPECT_THAT([&] { face.set_expression("sad", 1.0, 1.0, 0.5); },
              ::testing::ThrowsMessage<Error>(HasSubstr("earlier than the previous change at t = 2 s")));
  EXPECT_THAT(
      [&] {
        face.set_weights({{"neutral", 1.0}}, 3.0, 0.0);
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("'neutral' is not a weight of set_weights")));
  EXPECT_THAT(
      [&] {
        (void)face.frame(3.0, HeadInImage{{0, 0}, 0.0, 0.0}, "human");
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("head's scale must be more than 0")));
  EXPECT_THAT([&] { (void)face.frame(std::nan(""), HeadInImage{}, "human"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not finite")));
  FaceOptions bad;
  bad.face_width_px = 0.0;
  EXPECT_THAT([&] { FaceModel f(bad, 1); },
              ::testing::ThrowsMessage<Error>(HasSubstr("face_width_px must be more than 0")));
  bad = FaceOptions{};
  bad.point_noise_px = -1.0;
  EXPECT_THAT([&] { FaceModel f(bad, 1); }, ::testing::ThrowsMessage<Error>(HasSubstr("point_noise_px")));
  bad = FaceOptions{};
  bad.mean_blink_interval_s = 0.1;
  EXPECT_THAT([&] { FaceModel f(bad, 1); }, ::testing::ThrowsMessage<Error>(HasSubstr("mean_blink_interval_s")));
}
