// Flat-shaded overhead rendering of the virtual world (see overhead_renderer.hpp).
#include "selfsim/vision/overhead_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace selfsim::vision {

namespace {

const cv::Scalar kBackground(45, 45, 45);
const cv::Scalar kTable(112, 122, 112);  // grey-green: low saturation, no segmentation colour
const cv::Scalar kHousing(70, 70, 70);   // the button's body around the cap
const cv::Scalar kSkin(140, 175, 225);   // hue ~25 degrees, saturation ~0.38
const cv::Scalar kSleeve(75, 62, 62);    // a dark grey-blue sleeve: low saturation
const cv::Scalar kRobot(150, 130, 118);  // a lighter grey-blue: hue ~218 degrees, saturation ~0.21
constexpr int kCirclePoints = 48;
constexpr int kRimPoints = 24;      // per rim of a cylinder, and around a sphere's outline
constexpr double kSubPixel = 16.0;  // 4 fractional bits, as cv::fillPoly's shift 4

}  // namespace

cv::Scalar button_colour(const std::string& colour_name, bool lit) {
  // Lit caps are bright and saturated; unlit ones keep the hue at under half the brightness.
  const double v = lit ? 1.0 : 0.45;
  cv::Scalar base(200, 200, 200);
  if (colour_name == "red")
    base = cv::Scalar(20, 20, 255);
  else if (colour_name == "green")
    base = cv::Scalar(30, 230, 30);
  else if (colour_name == "blue")
    base = cv::Scalar(255, 90, 20);
  else if (colour_name == "yellow")
    base = cv::Scalar(20, 230, 240);
  return base * v;
}

cv::Scalar robot_colour(double height) {
  // 0.75 at the table top, brighter by 0.1 for every 10 cm above it; clamped so the hue holds.
  return kRobot * std::clamp(0.75 + height, 0.55, 1.15);
}

namespace {

// A body's sample points in the base frame (appended to `out`) and its height in the
// painter's order. `eye` is the camera's centre. False when it cannot be drawn: a camera
// inside a sphere, a mesh without points.
bool sample_body(const guard::WorldObject& body, const Eigen::Vector3d& eye, std::vector<Eigen::Vector3d>& out,
                 double& height) {
  const std::size_t start = out.size();
  if (const auto* box = std::get_if<robot::Box>(&body.shape)) {
    const Eigen::Vector3d half = box->size / 2.0;
    for (int k = 0; k < 8; ++k) {
      out.push_back(body.pose * Eigen::Vector3d((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                                (k & 4) ? half.z() : -half.z()));
    }
  } else if (const auto* cyl = std::get_if<robot::Cylinder>(&body.shape)) {
    for (int i = 0; i < kRimPoints; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kRimPoints;
      const double x = cyl->radius * std::cos(a), y = cyl->radius * std::sin(a);
      out.push_back(body.pose * Eigen::Vector3d(x, y, cyl->length / 2.0));
      out.push_back(body.pose * Eigen::Vector3d(x, y, -cyl->length / 2.0));
    }
  } else if (const auto* sphere = std::get_if<robot::Sphere>(&body.shape)) {
    // The rays from the eye touch the sphere along one circle: its outline, exactly.
    const Eigen::Vector3d centre = body.pose.translation();
    const Eigen::Vector3d to_eye = eye - centre;
    const double d = to_eye.norm(), r = sphere->radius;
    if (!(d > r)) return false;
    const Eigen::Vector3d axis = to_eye / d;
    const Eigen::Vector3d middle = centre + axis * (r * r / d);
    const double radius = r * std::sqrt(1.0 - (r * r) / (d * d));
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
    for (int i = 0; i < kRimPoints; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kRimPoints;
      out.push_back(middle + radius * (std::cos(a) * u + std::sin(a) * v));
    }
    height = centre.z();
    return true;
  } else {
    for (const auto& p : std::get<guard::ConvexMesh>(body.shape).points) out.push_back(body.pose * p);
    if (out.size() == start) return false;
  }
  double low = out[start].z(), high = low;
  for (std::size_t i = start; i < out.size(); ++i) {
    low = std::min(low, out[i].z());
    high = std::max(high, out[i].z());
  }
  height = (low + high) / 2.0;
  return true;
}

int to_fixed(double pixel) {
  // Far off-image points are pulled in (they only matter for bodies reaching out of view).
  return static_cast<int>(std::lround(std::clamp(pixel, -1.0e6, 1.0e6) * kSubPixel));
}

}  // namespace

std::span<const BodyView> BodyProjector::project(const Calibration& calibration,
                                                 const std::vector<guard::WorldObject>& bodies) {
  points_.clear();
  first_.clear();
  heights_.assign(bodies.size(), 0.0);
  std::vector<bool> drawable(bodies.size(), false);
  const Eigen::Vector3d eye = calibration.base_from_camera.translation();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    first_.push_back(points_.size());
    const std::size_t start = points_.size();
    drawable[b] = sample_body(bodies[b], eye, points_, heights_[b]);
    if (!drawable[b]) points_.resize(start);
  }
  first_.push_back(points_.size());

  // One projection for every body's points (cv::projectPoints has a fixed cost per call).
  const Eigen::Isometry3d camera_from_base = calibration.base_from_camera.inverse();
  camera_points_.resize(points_.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (std::size_t i = first_[b]; i < first_[b + 1]; ++i) {
      const Eigen::Vector3d c = camera_from_base * points_[i];
      if (!(c.z() > 1e-9)) {
        drawable[b] = false;  // reaching behind the camera: not drawn (never the case overhead)
        camera_points_[i] = cv::Point3d(0, 0, 1);
      } else {
        camera_points_[i] = cv::Point3d(c.x(), c.y(), c.z());
      }
    }
  }
  pixels_.clear();
  if (!camera_points_.empty()) {
    cv::projectPoints(camera_points_, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), calibration.camera_matrix,
                      calibration.distortion, pixels_);
  }

  used_ = 0;
  const int width = static_cast<int>(calibration.width * kSubPixel);
  const int height = static_cast<int>(calibration.height * kSubPixel);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!drawable[b]) continue;
    fixed_.clear();
    int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = std::numeric_limits<int>::min(), y1 = x1;
    for (std::size_t i = first_[b]; i < first_[b + 1]; ++i) {
      const cv::Point p(to_fixed(pixels_[i].x), to_fixed(pixels_[i].y));
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
      fixed_.push_back(p);
    }
    if (x1 < 0 || y1 < 0 || x0 >= width || y0 >= height) continue;  // wholly outside the image
    if (used_ == views_.size()) views_.emplace_back();
    BodyView& view = views_[used_++];
    view.body = b;
    view.height = heights_[b];
    cv::convexHull(fixed_, view.hull);
  }
  return {views_.data(), used_};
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
  render(state, obstacles, {}, image);
}

void OverheadRenderer::render(const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles,
                              const std::vector<guard::WorldObject>& robot_bodies, cv::Mat& image) {
  image.create(calibration_.height, calibration_.width, CV_8UC3);
  image.setTo(kBackground);

  // Painter's order from above: everything by height, the lowest first; on a tie, in the
  // order added (table, buttons, doors, human, robot).
  enum class Kind { Table, Button, Door, Human, Robot };
  struct Item {
    double height;
    Kind kind;
    std::size_t index;
  };
  std::vector<Item> items;
  items.reserve(3 + state.buttons.size() + state.doors.size() + robot_bodies.size());

  const auto* table = find_object(obstacles, "table");
  const auto* table_box = table ? std::get_if<robot::Box>(&table->shape) : nullptr;
  std::vector<Eigen::Vector3d> table_top;
  if (table_box) {
    table_top = box_top(*table, *table_box);
    items.push_back({centroid(table_top).z(), Kind::Table, 0});
  }
  for (std::size_t b = 0; b < state.buttons.size(); ++b) {
    items.push_back({state.buttons[b].top.z() - state.buttons[b].depth, Kind::Button, b});
  }
  for (std::size_t d = 0; d < state.doors.size(); ++d) items.push_back({state.doors[d].top().z(), Kind::Door, d});
  // The human: the forearm as a sleeve (the band its cylinder covers), the hand as the top
  // face of its box.
  std::vector<const guard::WorldObject*> parts;
  for (const char* name : {"human_forearm", "human_hand"}) {
    if (const auto* o = find_object(obstacles, name)) parts.push_back(o);
  }
  for (std::size_t k = 0; k < parts.size(); ++k) items.push_back({parts[k]->pose.translation().z(), Kind::Human, k});
  const std::span<const BodyView> views = projector_.project(calibration_, robot_bodies);
  for (std::size_t k = 0; k < views.size(); ++k) items.push_back({views[k].height, Kind::Robot, k});
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.height < b.height; });

  auto disc = [](const Eigen::Vector3d& centre, double radius) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < kCirclePoints; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kCirclePoints;
      pts.emplace_back(centre + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0));
    }
    return pts;
  };
  for (const Item& item : items) {
    switch (item.kind) {
      case Kind::Table:
        fill_polygon(image, table_top, kTable);
        break;
      case Kind::Button: {
        const auto& b = state.buttons[item.index];
        fill_polygon(image, disc(b.top - Eigen::Vector3d(0, 0, 0.002), b.radius * 1.35), kHousing);
        fill_polygon(image, disc(b.top - Eigen::Vector3d(0, 0, b.depth), b.radius), button_colour(b.color, b.on));
        break;
      }
      case Kind::Door: {
        // The panel's top face (a box along the world's axes), brightly painted.
        const auto& d = state.doors[item.index];
        const Eigen::Vector3d top = d.top();
        const double hx = d.size.x() / 2.0, hy = d.size.y() / 2.0;
        fill_polygon(image,
                     {top + Eigen::Vector3d(-hx, -hy, 0), top + Eigen::Vector3d(hx, -hy, 0),
                      top + Eigen::Vector3d(hx, hy, 0), top + Eigen::Vector3d(-hx, hy, 0)},
                     button_colour(d.color, true));
        break;
      }
      case Kind::Human: {
        const auto* p = parts[item.index];
        const cv::Scalar colour = p->name == "human_hand" ? kSkin : kSleeve;
        if (const auto* box = std::get_if<robot::Box>(&p->shape)) {
          fill_polygon(image, box_top(*p, *box), colour);
        } else if (const auto* cyl = std::get_if<robot::Cylinder>(&p->shape)) {
          const Eigen::Vector3d a = p->pose * Eigen::Vector3d(0, 0, -cyl->length / 2.0);
          const Eigen::Vector3d b = p->pose * Eigen::Vector3d(0, 0, cyl->length / 2.0);
          Eigen::Vector3d side = (b - a).cross(Eigen::Vector3d::UnitZ());
          if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
          side = side.normalized() * cyl->radius;
          fill_polygon(image, {a + side, b + side, b - side, a - side}, colour);
        }
        break;
      }
      case Kind::Robot: {
        const BodyView& view = views[item.index];
        if (view.hull.size() < 3) break;
        const cv::Scalar colour = robot_colour(view.height);
        cv::fillConvexPoly(image, view.hull, colour, cv::LINE_AA, 4);
        // A darker rim, so that links over links read apart.
        cv::polylines(image, view.hull, true, colour * 0.72, 1, cv::LINE_AA, 4);
        break;
      }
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
  return ground_truth_percepts(state, obstacles, {}, calibration, options, t, camera);
}

std::vector<perception_system::PerceptDatum> ground_truth_percepts(const world::WorldState& state,
                                                                   const std::vector<guard::WorldObject>& obstacles,
                                                                   const std::vector<guard::WorldObject>& robot_bodies,
                                                                   const Calibration& calibration,
                                                                   const VisionOptions& options, double t,
                                                                   const std::string& camera) {
  BodyProjector projector;
  const std::span<const BodyView> views = projector.project(calibration, robot_bodies);
  // As render() paints it: a body at or above a cap's (or a door's top face's) height
  // covers its centre `top` where the body's outline is.
  auto covered = [&](const Eigen::Vector3d& top) {
    const auto pixel = calibration.project(top);
    if (!pixel) return false;
    const cv::Point2f at(static_cast<float>(pixel->x * kSubPixel), static_cast<float>(pixel->y * kSubPixel));
    return std::any_of(views.begin(), views.end(), [&](const BodyView& v) {
      return v.height >= top.z() && v.hull.size() >= 3 && cv::pointPolygonTest(v.hull, at, false) >= 0.0;
    });
  };
  std::vector<perception_system::PerceptDatum> out;
  for (const auto& b : state.buttons) {
    const Eigen::Vector3d cap(b.top.x(), b.top.y(), options.button_plane_z);
    if (!in_image(calibration, cap)) continue;
    if (covered(b.top - Eigen::Vector3d(0, 0, b.depth))) continue;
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
  for (const auto& door : state.doors) {
    const Eigen::Vector3d top = door.top();
    if (!in_image(calibration, top)) continue;
    if (covered(top)) continue;
    perception_system::PerceptDatum d;
    d.modality = perception_system::Modality::Visual;
    d.sensor = camera;
    d.t = t;
    d.position = top;
    d.colour = hsv_of(button_colour(door.color, true));
    d.lit = false;
    d.object_class = "door";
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
