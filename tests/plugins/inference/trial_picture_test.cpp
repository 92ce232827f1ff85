// TrialPicture: the picture has the size and type asked for; a lit red button is drawn red
// where the table view puts it; the hand's path is drawn; a scene with nothing but a title
// and scenes with positions that are not finite draw without throwing (the latter as if
// those positions were not there); the example scene of the buttons task shows its verdict.
//
// To look at a picture: SELFSIM_TRIAL_PICTURE=OUT.png makes TrialPicture.ExampleScene write
// the example scene there, e.g. from the repository's root (one command line):
//   SELFSIM_TRIAL_PICTURE=trial.png
//   build/release/tests/plugins/inference/test_plugins_inference --gtest_filter='*ExampleScene'
// (`selfsim run configs/button_demo.yaml --pictures DIR` draws the demo's real trials.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../../plugins/inference/trial_picture.hpp"

namespace {

using selfsim::inference_plugin::TrialPicture;
using selfsim::inference_plugin::TrialScene;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TrialScene::Object button(const std::string& id, const Eigen::Vector3d& p, bool lit, bool locked = false,
                          const std::string& locks = "") {
  return {
      .id = id, .object_class = "button", .colour = id, .position = p, .lit = lit, .locked = locked, .locks = locks};
}

// The buttons task of configs/worlds/buttons.yaml: the person pushes blue, which red locks.
TrialScene example_scene() {
  TrialScene scene;
  scene.t = 12.34;
  scene.trial = 2;
  scene.chunk = 3;
  scene.motion = "push";
  scene.chunk_start = 10.52;
  scene.chunk_end = 12.18;
  scene.scores = {{"push", 0.021}, {"point", 0.058}, {"wave", 0.094}, {"none", 0.12}};
  scene.votes = 9;
  scene.observations = 11;
  scene.objects = {button("green", {0.36, -0.30, 0.0}, false), button("blue", {0.34, -0.17, 0.0}, false, true),
                   button("red", {0.27, -0.06, 0.0}, true, false, "blue")};
  for (int i = 0; i <= 24; ++i) {
    const double u = i / 24.0;
    // From the hand's rest above the far half of the table, curving down onto blue.
    scene.hand_path.emplace_back(0.78 + (0.35 - 0.78) * u,
                                 0.15 + (-0.165 - 0.15) * u - 0.08 * std::sin(std::numbers::pi * u), 0.12 - 0.09 * u);
  }
  scene.human_hand = scene.hand_path.back();
  scene.movement_axis = {{0.62, 0.05, 0.08}, {0.39, -0.14, 0.04}};
  scene.robot_base = Eigen::Vector3d::Zero();
  scene.robot_reach = 0.75;
  scene.candidates = {{"push_button", "target=blue", 0.046}, {"unlock_button", "target=blue", 0.141}};
  scene.segment = "push_button";
  scene.parameters = "target=blue, hand_start=(0.78, 0.15, 0.12)";
  scene.goal = "button_on(blue)";
  scene.goal_met = false;
  scene.unmet = {"button_unlocked(blue)"};
  scene.strategy = "achieve_preconditions";
  scene.reason =
      "the person pushed blue, but red locks it: blue cannot light until red is off. Leo pushes red off and "
      "leaves blue to the person";
  return scene;
}

cv::Vec3b pixel(const cv::Mat& image, const cv::Point2d& p) {
  return image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
}

bool reddish(const cv::Vec3b& bgr) { return bgr[2] > 150 && bgr[2] > bgr[1] + 80 && bgr[2] > bgr[0] + 80; }

TEST(TrialPicture, HasTheSizeAndTypeAskedFor) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{640, 360}, std::pair{800, 800}}) {
    const cv::Mat image = TrialPicture(w, h).draw(example_scene());
    EXPECT_EQ(image.cols, w);
    EXPECT_EQ(image.rows, h);
    EXPECT_EQ(image.type(), CV_8UC3);
  }
}

TEST(TrialPicture, DrawsALitRedButtonRedWhereItIs) {
  const TrialPicture picture;
  TrialScene scene;
  scene.trial = 1;
  scene.objects = {button("red", {0.5, 0.2, 0.0}, true)};
  const cv::Mat image = picture.draw(scene);
  const cv::Point2d c = picture.to_pixel({0.5, 0.2, 0.0});
  // x toward the person is drawn upward, y to the robot's left leftward.
  EXPECT_LT(c.y, picture.to_pixel({0.4, 0.2, 0.0}).y);
  EXPECT_LT(c.x, picture.to_pixel({0.5, 0.1, 0.0}).x);
  ASSERT_LT(c.x, picture.view_width());
  for (const cv::Point2d d : {cv::Point2d(0, 0), cv::Point2d(4, 0), cv::Point2d(0, -4), cv::Point2d(-3, 3)})
    EXPECT_TRUE(reddish(pixel(image, c + d))) << pixel(image, c + d);
  // Elsewhere on the table it is not red, and an unlit red button is dark.
  EXPECT_FALSE(reddish(pixel(image, picture.to_pixel({0.5, -0.2, 0.0}))));
  scene.objects[0].lit = false;
  const cv::Vec3b dark = pixel(picture.draw(scene), c);
  EXPECT_GT(dark[2], dark[1]);
  EXPECT_LT(dark[2], 150);
}

TEST(TrialPicture, DrawsTheHandsPath) {
  const TrialPicture picture;
  TrialScene scene;
  scene.trial = 1;
  const cv::Mat background = picture.draw(scene);
  scene.hand_path = {{0.8, 0.3, 0.1}, {0.6, 0.3, 0.1}, {0.4, 0.1, 0.1}};
  const cv::Mat drawn = picture.draw(scene);
  for (const auto& [a, b] : {std::pair{0, 1}, std::pair{1, 2}}) {
    const cv::Point2d p = (picture.to_pixel(scene.hand_path[a]) + picture.to_pixel(scene.hand_path[b])) / 2.0;
    EXPECT_NE(pixel(drawn, p), pixel(background, p)) << "segment " << a << "-" << b;
  }
  // Away from the path nothing changed.
  const cv::Point2d away = picture.to_pixel({0.3, -0.4, 0.0});
  EXPECT_EQ(pixel(drawn, away), pixel(background, away));
}

TEST(TrialPicture, DrawsASceneWithNothingButATitle) {
  TrialScene scene;
  scene.trial = 4;
  scene.t = 1.5;
  cv::Mat image;
  EXPECT_NO_THROW(image = TrialPicture().draw(scene));
  EXPECT_EQ(image.size(), cv::Size(1280, 720));
  // The title is there: the top of the right-hand panel has light pixels.
  cv::Mat gray;
  cv::cvtColor(image(cv::Rect(TrialPicture().view_width(), 0, 1280 - TrialPicture().view_width(), 50)), gray,
               cv::COLOR_BGR2GRAY);
  double max = 0.0;
  cv::minMaxLoc(gray, nullptr, &max);
  EXPECT_GT(max, 200.0);
  EXPECT_NO_THROW((void)TrialPicture(16, 9).draw(example_scene()));
  EXPECT_NO_THROW((void)TrialPicture(64, 48).draw(TrialScene{}));
}

TEST(TrialPicture, SkipsPositionsThatAreNotFinite) {
  const TrialPicture picture;
  TrialScene clean = example_scene();
  TrialScene broken = clean;
  const Eigen::Vector3d nan(kNaN, 0.3, 0.0);
  broken.objects.push_back(button("yellow", nan, true, true, "red"));
  broken.objects.push_back(button("inf", {0.3, std::numeric_limits<double>::infinity(), 0.0}, true));
  broken.hand_path.insert(broken.hand_path.begin() + 5, nan);
  broken.hand_path.push_back(Eigen::Vector3d::Constant(kNaN));
  cv::Mat image;
  ASSERT_NO_THROW(image = picture.draw(broken));
  EXPECT_EQ(cv::norm(image, picture.draw(clean), cv::NORM_INF), 0.0);

  // Every position not finite, and huge ones: drawn without them, without throwing.
  broken.human_hand = nan;
  broken.robot_hand = Eigen::Vector3d(1e300, -1e300, 0.0);
  broken.movement_axis = {nan, {0.4, 0.0, 0.0}};
  broken.robot_base = nan;
  broken.robot_reach = kNaN;
  broken.candidates.push_back({"push_button", "target=yellow", kNaN});
  broken.t = kNaN;
  EXPECT_NO_THROW((void)picture.draw(broken));
  broken.robot_base = Eigen::Vector3d::Zero();
  broken.robot_reach = 1e12;
  broken.objects.push_back(button("far", {1e300, -1e300, 0.0}, false, true));
  broken.objects.push_back(button("near", {0.2, 0.2, 0.0}, true, false, "far"));
  EXPECT_NO_THROW((void)picture.draw(broken));
}

TEST(TrialPicture, ExampleScene) {
  const TrialPicture picture;
  const TrialScene scene = example_scene();
  const cv::Mat image = picture.draw(scene);
  // The lit red button, and the NOT MET badge in red somewhere on the right.
  EXPECT_TRUE(reddish(pixel(image, picture.to_pixel(scene.objects[2].position))));
  const cv::Mat right = image(cv::Rect(picture.view_width(), 0, image.cols - picture.view_width(), image.rows));
  cv::Mat badge;
  cv::inRange(right, cv::Scalar(40, 40, 200), cv::Scalar(60, 60, 230), badge);
  EXPECT_GT(cv::countNonZero(badge), 200);
  // A met goal turns it green.
  TrialScene met = scene;
  met.goal_met = true;
  met.unmet.clear();
  cv::inRange(picture.draw(met)(cv::Rect(picture.view_width(), 0, right.cols, right.rows)), cv::Scalar(50, 175, 50),
              cv::Scalar(70, 195, 70), badge);
  EXPECT_GT(cv::countNonZero(badge), 200);

  if (const char* out = std::getenv("SELFSIM_TRIAL_PICTURE"); out != nullptr && *out != '\0') {
    ASSERT_TRUE(cv::imwrite(out, image)) << out;
    std::printf("wrote %s\n", out);
  }
}

}  // namespace
