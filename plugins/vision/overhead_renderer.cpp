// Flat-shaded overhead rendering of the virtual world (see overhead_renderer.hpp).
#include "selfsim/vision/overhead_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace selfsim::vision {

namespace {

const cv::Scalar kBackground(45, 45, 45);
const cv::Scalar kTable(112, 122, 112);      // grey-green: low saturation, no segmentation colour
const cv::Scalar kHousing(70, 70, 70);       // the button's body around the cap
const cv::Scalar kSkin(140, 175, 225);       // hue ~25 degrees, saturation ~0.38
const cv::Scalar kSleeve(75, 62, 62);        // a dark grey-blue sleeve: low saturation
constexpr int kCirclePoints = 48;

}  // namespace

cv::Scalar button_colour(const std::string& colour_name, bool lit) {
  // Lit caps are bright and saturated; unlit ones keep the hue at under half the brightness.
  const double v = lit ? 1.0 : 0.45;
  cv::Scalar base(200, 200, 200);
  if (colour_name == "red") base = cv::Scalar(20, 20, 255);
  else if (colour_name == "green") base = cv::Scalar(30, 230, 30);
  else if (colour_name == "blue") base = cv::Scalar(255, 90, 20);
  else if (colour_name == "yellow") base = cv::Scalar(20, 230, 240);
  return base * v;
}

OverheadRenderer::OverheadRenderer(Calibration calibration, RenderOptions options, std::uint64_t seed)
    : calibration_(std::move(calibration)), options_(options), rng_(seed == 0 ? 1 : seed) {}

void OverheadRenderer::fill_polygon(cv::Mat& image, const std::vector<Eigen::Vector3d>& corners,
                                    const cv::Scalar& colour) const {
  std::vector<cv::Point> pts;
  pts.reserve(corners.size());
  for (const auto& c : corners) {
    const auto p = calibration_.project(c);
    if (!p) return;  // partly behind the camera: not drawn (never the case overhead)
    // Sub-pixel vertices (4 fractional bits) so small shapes keep their centroids.
    pts.emplace_back(static_cast<int>(std::lround(p->x * 16.0)), static_cast<int>(std::lround(p->y * 16.0)));
  }
  const std::vector<std::vector<cv::Point>> polys{pts};
  cv::fillPoly(image, polys, colour, cv::LINE_AA, 4);
}

namespace {

const guard::WorldObject* find_object(const std::vector<guard::WorldObject>& obstacles, const std::string& name) {
  for (const auto& o : obstacles) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// The top face of a box object (the face whose outward normal points most upward).
std::vector<Eigen::Vector3d> box_top(const guard::WorldObject& o, const robot::Box& box) {
  const Eigen::Vector3d half = box.size / 2.0;
  int axis = 0;
  double best = -2.0;
  double sign = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double up = o.pose.linear()(2, k);
    if (std::abs(up) > best) {
      best = std::abs(up);
      axis = k;
      sign = up >= 0.0 ? 1.0 : -1.0;
    }
  }
  const int a1 = (axis + 1) % 3;
  const int a2 = (axis + 2) % 3;
  std::vector<Eigen::Vector3d> corners;
  for (const auto& [s1, s2] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    local[axis] = sign * half[axis];
    local[a1] = s1 * half[a1];
    local[a2] = s2 * half[a2];
    corners.push_back(o.pose * local);
  }
  return corners;
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : points) sum += p;
  return points.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(points.size()));
}

perception_system::Hsv hsv_of(const cv::Scalar& bgr) {
  cv::Mat pixel(1, 1, CV_8UC3, bgr), hsv;
  cv::cvtColor(pixel, hsv, cv::COLOR_BGR2HSV);
  const auto v = hsv.at<cv::Vec3b>(0, 0);
  return {v[0] * 2.0, v[1] / 255.0, v[2] / 255.0};
}

bool in_image(const Calibration& c, const Eigen::Vector3d& p) {
  const auto px = c.project(p);
  return px && px->x >= 0 && px->y >= 0 && px->x < c.width && px->y < c.height;
}

}  // namespace

void OverheadRenderer::render(const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles,
                              cv::Mat& image) {
  image.create(calibration_.height, calibration_.width, CV_8UC3);
  image.setTo(kBackground);
  if (const auto* table = find_object(obstacles, "table")) {
    if (const auto* box = std::get_if<robot::Box>(&table->shape)) fill_polygon(image, box_top(*table, *box), kTable);
  }

  auto disc = [](const Eigen::Vector3d& centre, double radius) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < kCirclePoints; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kCirclePoints;
      pts.emplace_back(centre + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0));
    }
    return pts;
  };
  for (const auto& b : state.buttons) {
    fill_polygon(image, disc(b.top - Eigen::Vector3d(0, 0, 0.002), b.radius * 1.35), kHousing);
    fill_polygon(image, disc(b.top - Eigen::Vector3d(0, 0, b.depth), b.radius), button_colour(b.color, b.on));
  }

  // The human, the lowest part first (painter's order from above): the forearm as a
  // sleeve (the band its cylinder covers), the hand as the top face of its box.
  std::vector<const guard::WorldObject*> parts;
  for (const char* name : {"human_forearm", "human_hand"}) {
    if (const auto* o = find_object(obstacles, name)) parts.push_back(o);
  }
  std::sort(parts.begin(), parts.end(),
            [](const auto* a, const auto* b) { return a->pose.translation().z() < b->pose.translation().z(); });
  for (const auto* p : parts) {
    if (const auto* box = std::get_if<robot::Box>(&p->shape)) {
      fill_polygon(image, box_top(*p, *box), p->name == "human_hand" ? kSkin : kSleeve);
    } else if (const auto* cyl = std::get_if<robot::Cylinder>(&p->shape)) {
      const Eigen::Vector3d a = p->pose * Eigen::Vector3d(0, 0, -cyl->length / 2.0);
      const Eigen::Vector3d b = p->pose * Eigen::Vector3d(0, 0, cyl->length / 2.0);
      Eigen::Vector3d side = (b - a).cross(Eigen::Vector3d::UnitZ());
      if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
      side = side.normalized() * cyl->radius;
      fill_polygon(image, {a + side, b + side, b - side, a - side}, p->name == "human_hand" ? kSkin : kSleeve);
    }
  }

  if (options_.occlusion) {
    const cv::Rect r = *options_.occlusion & cv::Rect(0, 0, image.cols, image.rows);
    image(r).setTo(cv::Scalar(60, 60, 60));
  }
  if (options_.noise_sigma > 0.0) {
    noise_.create(image.size(), CV_16SC3);
    rng_.fill(noise_, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(options_.noise_sigma));
    cv::add(image, noise_, image, cv::noArray(), CV_8UC3);
  }
}

std::vector<perception_system::PerceptDatum> ground_truth_percepts(const world::WorldState& state,
                                                                   const std::vector<guard::WorldObject>& obstacles,
                                                                   const Calibration& calibration,
                                                                   const VisionOptions& options, double t,
                                                                   const std::string& camera) {
  std::vector<perception_system::PerceptDatum> out;
  for (const auto& b : state.buttons) {
    const Eigen::Vector3d cap(b.top.x(), b.top.y(), options.button_plane_z);
    if (!in_image(calibration, cap)) continue;
    perception_system::PerceptDatum d;
    d.modality = perception_system::Modality::Visual;
    d.sensor = camera;
    d.t = t;
    d.position = cap;
    d.colour = hsv_of(button_colour(b.color, b.on));
    d.lit = b.on;
    d.object_class = "button";
    out.push_back(std::move(d));
  }
  if (const auto* hand = find_object(obstacles, "human_hand")) {
    if (const auto* box = std::get_if<robot::Box>(&hand->shape)) {
      const Eigen::Vector3d back = centroid(box_top(*hand, *box));
      if (in_image(calibration, back)) {
        perception_system::PerceptDatum d;
        d.modality = perception_system::Modality::Visual;
        d.sensor = camera;
        d.t = t;
        d.position = Eigen::Vector3d(back.x(), back.y(), options.hand_plane_z);
        d.colour = hsv_of(kSkin);
        d.object_class = "hand";
        out.push_back(std::move(d));
      }
    }
  }
  return out;
}

}  // namespace selfsim::vision
