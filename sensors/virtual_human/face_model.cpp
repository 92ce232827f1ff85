// The virtual human's face: a canonical feature-point shape, one displacement field per
// expression, a minimum-jerk blend between weight vectors, lid closure for eyes_closed,
// winks and blinks, and the similarity transform and noise a face tracker adds.
#include "face_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::virtual_human {
namespace {

// Point indices; kPointNames below is in the same order.
enum Point : std::size_t {
  kLeftBrowInner,
  kLeftBrowMiddle,
  kLeftBrowOuter,
  kRightBrowInner,
  kRightBrowMiddle,
  kRightBrowOuter,
  kLeftEyeInner,
  kLeftEyeOuter,
  kLeftUpperLid,
  kLeftLowerLid,
  kRightEyeInner,
  kRightEyeOuter,
  kRightUpperLid,
  kRightLowerLid,
  kLeftMouthCorner,
  kRightMouthCorner,
  kUpperLip,
  kLowerLip,
  kNoseTip,
  kPointCount
};

const std::array<const char*, kPointCount> kPointNames = {
    "left_brow_inner",    "left_brow_middle", "left_brow_outer", "right_brow_inner", "right_brow_middle",
    "right_brow_outer",   "left_eye_inner",   "left_eye_outer",  "left_upper_lid",   "left_lower_lid",
    "right_eye_inner",    "right_eye_outer",  "right_upper_lid", "right_lower_lid",  "left_mouth_corner",
    "right_mouth_corner", "upper_lip",        "lower_lip",       "nose_tip"};

// The pairs of a left point and its mirror image on the right.
constexpr std::array<std::pair<Point, Point>, 8> kMirrored = {{{kLeftBrowInner, kRightBrowInner},
                                                               {kLeftBrowMiddle, kRightBrowMiddle},
                                                               {kLeftBrowOuter, kRightBrowOuter},
                                                               {kLeftEyeInner, kRightEyeInner},
                                                               {kLeftEyeOuter, kRightEyeOuter},
                                                               {kLeftUpperLid, kRightUpperLid},
                                                               {kLeftLowerLid, kRightLowerLid},
                                                               {kLeftMouthCorner, kRightMouthCorner}}};

using Shape = std::array<Eigen::Vector2d, kPointCount>;

Shape zero_shape() {
  Shape s;
  s.fill(Eigen::Vector2d::Zero());
  return s;
}

// Sets a left point and its mirror (x negated); points on the midline are set directly.
void set_both(Shape& s, Point left, double x, double y) {
  s[left] = {x, y};
  for (const auto& [l, r] : kMirrored) {
    if (l == left) s[r] = {-x, y};
  }
}

// A face of average proportions, in face widths from the face's centre (y down).
Shape canonical_shape() {
  Shape s = zero_shape();
  set_both(s, kLeftBrowInner, 0.08, -0.19);
  set_both(s, kLeftBrowMiddle, 0.20, -0.235);
  set_both(s, kLeftBrowOuter, 0.32, -0.205);
  set_both(s, kLeftEyeInner, 0.09, -0.08);
  set_both(s, kLeftEyeOuter, 0.31, -0.085);
  set_both(s, kLeftUpperLid, 0.20, -0.115);
  set_both(s, kLeftLowerLid, 0.20, -0.055);
  set_both(s, kLeftMouthCorner, 0.17, 0.27);
  s[kUpperLip] = {0.0, 0.235};
  s[kLowerLip] = {0.0, 0.31};
  s[kNoseTip] = {0.0, 0.10};
  return s;
}

// One blendable expression: a displacement per point at full intensity, and how far it
// closes each eye (closing is not a displacement: it moves the upper lid to the lower one
// from wherever the other expressions put them).
struct ExpressionShape {
  const char* name;
  Shape displacement = zero_shape();
  double close_left = 0.0;
  double close_right = 0.0;
};

// Displacements for the left side and its mirror (dx outward on the left is +x).
void move_both(Shape& d, Point left, double dx, double dy) { set_both(d, left, dx, dy); }

void brows(Shape& d, double inner_dx, double inner_dy, double middle_dx, double middle_dy, double outer_dy) {
  move_both(d, kLeftBrowInner, inner_dx, inner_dy);
  move_both(d, kLeftBrowMiddle, middle_dx, middle_dy);
  move_both(d, kLeftBrowOuter, 0.0, outer_dy);
}

std::vector<ExpressionShape> make_expression_shapes() {
  std::vector<ExpressionShape> out;
  out.push_back({"neutral"});

  ExpressionShape smile{"smile"};
  move_both(smile.displacement, kLeftMouthCorner, 0.035, -0.045);
  smile.displacement[kUpperLip] = {0.0, -0.008};
  smile.displacement[kLowerLip] = {0.0, 0.012};
  move_both(smile.displacement, kLeftLowerLid, 0.0, -0.008);
  out.push_back(smile);

  ExpressionShape sad{"sad"};
  brows(sad.displacement, -0.005, -0.03, 0.0, -0.01, 0.02);
  move_both(sad.displacement, kLeftUpperLid, 0.0, 0.012);
  move_both(sad.displacement, kLeftMouthCorner, -0.01, 0.035);
  sad.displacement[kLowerLip] = {0.0, -0.006};
  out.push_back(sad);

  ExpressionShape surprise{"surprise"};
  brows(surprise.displacement, 0.0, -0.05, 0.0, -0.06, -0.05);
  move_both(surprise.displacement, kLeftUpperLid, 0.0, -0.02);
  move_both(surprise.displacement, kLeftLowerLid, 0.0, 0.006);
  move_both(surprise.displacement, kLeftMouthCorner, -0.03, 0.02);
  surprise.displacement[kUpperLip] = {0.0, -0.01};
  surprise.displacement[kLowerLip] = {0.0, 0.09};
  out.push_back(surprise);

  ExpressionShape anger{"anger"};
  brows(anger.displacement, -0.025, 0.035, -0.01, 0.025, 0.01);
  move_both(anger.displacement, kLeftUpperLid, 0.0, -0.008);
  move_both(anger.displacement, kLeftLowerLid, 0.0, -0.01);
  move_both(anger.displacement, kLeftMouthCorner, -0.02, 0.005);
  anger.displacement[kUpperLip] = {0.0, 0.01};
  anger.displacement[kLowerLip] = {0.0, -0.015};
  out.push_back(anger);

  ExpressionShape disgust{"disgust"};
  brows(disgust.displacement, -0.01, 0.02, 0.0, 0.015, 0.005);
  move_both(disgust.displacement, kLeftLowerLid, 0.0, -0.012);
  move_both(disgust.displacement, kLeftMouthCorner, -0.01, 0.015);
  disgust.displacement[kUpperLip] = {0.0, -0.03};
  disgust.displacement[kLowerLip] = {0.0, 0.005};
  out.push_back(disgust);

  ExpressionShape brows_up{"brows_up"};
  brows(brows_up.displacement, 0.0, -0.045, 0.0, -0.055, -0.045);
  out.push_back(brows_up);

  ExpressionShape brows_down{"brows_down"};
  brows(brows_down.displacement, -0.02, 0.035, -0.008, 0.03, 0.02);
  out.push_back(brows_down);

  // A cocked eyebrow: the outer end rises most.
  ExpressionShape left_brow_up{"left_brow_up"};
  left_brow_up.displacement[kLeftBrowInner] = {0.0, -0.035};
  left_brow_up.displacement[kLeftBrowMiddle] = {0.0, -0.055};
  left_brow_up.displacement[kLeftBrowOuter] = {0.0, -0.05};
  out.push_back(left_brow_up);

  ExpressionShape right_brow_up{"right_brow_up"};
  right_brow_up.displacement[kRightBrowInner] = {0.0, -0.035};
  right_brow_up.displacement[kRightBrowMiddle] = {0.0, -0.055};
  right_brow_up.displacement[kRightBrowOuter] = {0.0, -0.05};
  out.push_back(right_brow_up);

  ExpressionShape mouth_open{"mouth_open"};
  move_both(mouth_open.displacement, kLeftMouthCorner, -0.025, 0.04);
  mouth_open.displacement[kUpperLip] = {0.0, -0.01};
  mouth_open.displacement[kLowerLip] = {0.0, 0.10};
  out.push_back(mouth_open);

  ExpressionShape eyes_closed{"eyes_closed"};
  eyes_closed.close_left = eyes_closed.close_right = 1.0;
  out.push_back(eyes_closed);

  ExpressionShape left_wink{"left_wink"};
  left_wink.close_left = 1.0;
  out.push_back(left_wink);

  ExpressionShape right_wink{"right_wink"};
  right_wink.close_right = 1.0;
  out.push_back(right_wink);

  // One side's brows and lids alone, and the mouth's parts alone: what a person shows
  // when imitating one region of a robot's face (a raised inner brow, a widened eye).
  for (const bool left : {true, false}) {
    const double outward = left ? 1.0 : -1.0;  // the person's left is at positive x
    const Point inner = left ? kLeftBrowInner : kRightBrowInner;
    const Point middle = left ? kLeftBrowMiddle : kRightBrowMiddle;
    const Point outer = left ? kLeftBrowOuter : kRightBrowOuter;
    const Point upper_lid = left ? kLeftUpperLid : kRightUpperLid;
    const Point lower_lid = left ? kLeftLowerLid : kRightLowerLid;

    ExpressionShape inner_up{left ? "left_brow_inner_up" : "right_brow_inner_up"};
    inner_up.displacement[inner] = {0.0, -0.045};
    inner_up.displacement[middle] = {0.0, -0.02};
    out.push_back(inner_up);

    ExpressionShape outer_up{left ? "left_brow_outer_up" : "right_brow_outer_up"};
    outer_up.displacement[outer] = {0.0, -0.045};
    outer_up.displacement[middle] = {0.0, -0.02};
    out.push_back(outer_up);

    ExpressionShape down{left ? "left_brow_down" : "right_brow_down"};
    down.displacement[inner] = {-0.015 * outward, 0.03};
    down.displacement[middle] = {0.0, 0.03};
    down.displacement[outer] = {0.0, 0.02};
    out.push_back(down);

    ExpressionShape wide{left ? "left_eye_wide" : "right_eye_wide"};
    wide.displacement[upper_lid] = {0.0, -0.02};
    wide.displacement[lower_lid] = {0.0, 0.005};
    out.push_back(wide);

    ExpressionShape lower_lid_up{left ? "left_lower_lid_up" : "right_lower_lid_up"};
    lower_lid_up.displacement[lower_lid] = {0.0, -0.02};
    out.push_back(lower_lid_up);
  }

  ExpressionShape corners_up{"mouth_corners_up"};
  move_both(corners_up.displacement, kLeftMouthCorner, 0.01, -0.04);
  out.push_back(corners_up);

  ExpressionShape corners_down{"mouth_corners_down"};
  move_both(corners_down.displacement, kLeftMouthCorner, -0.005, 0.035);
  out.push_back(corners_down);

  ExpressionShape stretch{"mouth_stretch"};
  move_both(stretch.displacement, kLeftMouthCorner, 0.04, 0.0);
  out.push_back(stretch);

  ExpressionShape upper_lip_up{"upper_lip_up"};
  upper_lip_up.displacement[kUpperLip] = {0.0, -0.03};
  out.push_back(upper_lip_up);

  ExpressionShape lower_lip_down{"lower_lip_down"};
  lower_lip_down.displacement[kLowerLip] = {0.0, 0.04};
  out.push_back(lower_lip_down);
  return out;
}

const std::vector<ExpressionShape>& expression_shapes() {
  static const std::vector<ExpressionShape> shapes = make_expression_shapes();
  return shapes;
}

constexpr std::size_t kNeutral = 0;
constexpr const char* kBlink = "blink";

// Closest gaps the lids and lips keep while open, in face widths: stacked expressions
// (set_weights) may push them together, but never through each other.
constexpr double kMinLidGap = 0.01;
constexpr double kMinLipGap = 0.03;
// Where closed lids meet: this fraction of the open gap above the lower lid.
constexpr double kClosedLineFraction = 0.15;
// A blink closes in this fraction of its duration and reopens in the rest.
constexpr double kBlinkClosingFraction = 0.4;

// 0 at 0, 1 at 1, zero velocity and acceleration at both ends.
double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double unit_from(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// How closed a blink starting at `start` is at t: 0 open, `depth` fully closed.
double blink_profile(double t, double start, double duration, double depth) {
  const double s = (t - start) / duration;
  if (s <= 0.0 || s >= 1.0) return 0.0;
  if (s < kBlinkClosingFraction) return depth * minimum_jerk(s / kBlinkClosingFraction);
  return depth * (1.0 - minimum_jerk((s - kBlinkClosingFraction) / (1.0 - kBlinkClosingFraction)));
}

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string known_expressions() {
  std::string out;
  for (const auto& name : FaceModel::expressions()) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

[[noreturn]] void unknown_expression(const std::string& name) {
  std::string message = "virtual human face: unknown expression '" + name + "'";
  if (auto nearest = nearest_name(name, FaceModel::expressions())) message += " (did you mean '" + *nearest + "'?)";
  throw Error(message + "; the known expressions are " + known_expressions());
}

void check_intensity(const std::string& expression, double intensity) {
  if (!std::isfinite(intensity) || intensity < 0.0 || intensity > 1.0) {
    throw Error("virtual human face: the intensity of expression '" + expression + "' must be in [0, 1], not " +
                number(intensity));
  }
}

void check_blend(double blend_s) {
  if (!std::isfinite(blend_s) || blend_s < 0.0) {
    throw Error("virtual human face: a blend time must be 0 or more seconds, not " + number(blend_s));
  }
}

// Moves an eye's lids towards their closed line by `closure` in [0, 1].
void close_eye(Shape& s, Point upper, Point lower, double closure) {
  if (closure <= 0.0) return;
  const Eigen::Vector2d closed_line = s[lower] + kClosedLineFraction * (s[upper] - s[lower]);
  s[upper] += closure * (closed_line - s[upper]);
  s[lower] += closure * (closed_line - s[lower]);
}

// Keeps an upper point at least `gap` above a lower one (in y, image down).
void keep_apart(Shape& s, Point upper, Point lower, double gap) {
  const double overlap = s[upper].y() + gap - s[lower].y();
  if (overlap > 0.0) {
    s[upper].y() -= overlap / 2.0;
    s[lower].y() += overlap / 2.0;
  }
}

}  // namespace

const std::vector<std::string>& FaceModel::expressions() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& e : expression_shapes()) out.emplace_back(e.name);
    out.emplace_back(kBlink);
    return out;
  }();
  return names;
}

FaceModel::FaceModel(FaceOptions options, std::uint64_t seed)
    : options_(options),
      blink_seed_(splitmix64(seed ^ 0x6a09e667f3bcc909ull)),
      names_(std::make_shared<const std::vector<std::string>>(kPointNames.begin(), kPointNames.end())),
      noise_rng_(splitmix64(seed)),
      blend_from_(expression_shapes().size(), 0.0),
      blend_to_(expression_shapes().size(), 0.0) {
  if (!std::isfinite(options_.point_noise_px) || options_.point_noise_px < 0.0) {
    throw Error("virtual human face: point_noise_px must be 0 or more pixels, not " + number(options_.point_noise_px));
  }
  if (!std::isfinite(options_.face_width_px) || options_.face_width_px <= 0.0) {
    throw Error("virtual human face: face_width_px must be more than 0 pixels, not " + number(options_.face_width_px));
  }
  if (!std::isfinite(options_.blink_duration_s) || options_.blink_duration_s <= 0.0) {
    throw Error("virtual human face: blink_duration_s must be more than 0 seconds, not " +
                number(options_.blink_duration_s));
  }
  if (!std::isfinite(options_.mean_blink_interval_s) || options_.mean_blink_interval_s < 0.0 ||
      (options_.mean_blink_interval_s > 0.0 && options_.mean_blink_interval_s < options_.blink_duration_s)) {
    throw Error("virtual human face: mean_blink_interval_s must be 0 (no blinks) or at least blink_duration_s (" +
                number(options_.blink_duration_s) + " s), not " + number(options_.mean_blink_interval_s));
  }
}

void FaceModel::check_time(double t, const std::string& what) const {
  if (!std::isfinite(t)) throw Error("virtual human face: " + what + " at a time that is not finite");
  if (any_call_ && t < last_call_t_) {
    throw Error("virtual human face: " + what + " at t = " + number(t) +
                " s, earlier than the previous change at t = " + number(last_call_t_) + " s; time must not go back");
  }
}

void FaceModel::start_blend(std::vector<double> target, double t, double blend_s) {
  blend_from_ = blend_weights(t);
  blend_to_ = std::move(target);
  blend_start_ = t;
  blend_s_ = blend_s;
  any_call_ = true;
  last_call_t_ = t;
}

void FaceModel::set_expression(const std::string& expression, double intensity, double t, double blend_s) {
  const auto& shapes = expression_shapes();
  std::size_t index = shapes.size();
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (expression == shapes[i].name) index = i;
  }
  if (index == shapes.size() && expression != kBlink) unknown_expression(expression);
  check_intensity(expression, intensity);
  check_blend(blend_s);
  check_time(t, "set_expression('" + expression + "')");

  if (expression == kBlink) {
    // Blinks that are over by now can no longer show in a frame at t or later.
    std::erase_if(deliberate_blinks_, [t](const Blink& b) { return b.start + b.duration <= t; });
    deliberate_blinks_.push_back({t, blend_s > 0.0 ? blend_s : options_.blink_duration_s, intensity});
    any_call_ = true;
    last_call_t_ = t;
    return;
  }
  std::vector<double> target(shapes.size(), 0.0);
  if (index == kNeutral) {
    target = blend_weights(t);
    for (auto& w : target) w *= 1.0 - intensity;
  } else {
    target[index] = intensity;
  }
  start_blend(std::move(target), t, blend_s);
}

void FaceModel::set_weights(const std::vector<std::pair<std::string, double>>& weights, double t, double blend_s) {
  const auto& shapes = expression_shapes();
  std::vector<double> target(shapes.size(), 0.0);
  for (const auto& [name, weight] : weights) {
    if (name == shapes[kNeutral].name || name == kBlink) {
      throw Error("virtual human face: '" + name +
                  "' is not a weight of set_weights (leave expressions out for neutral; use set_expression for a "
                  "blink)");
    }
    std::size_t index = shapes.size();
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      if (name == shapes[i].name) index = i;
    }
    if (index == shapes.size()) unknown_expression(name);
    check_intensity(name, weight);
    target[index] = weight;
  }
  check_blend(blend_s);
  check_time(t, "set_weights");
  start_blend(std::move(target), t, blend_s);
}

std::vector<double> FaceModel::blend_weights(double t) const {
  const double s = blend_s_ > 0.0 ? minimum_jerk((t - blend_start_) / blend_s_) : (t >= blend_start_ ? 1.0 : 0.0);
  std::vector<double> w(blend_from_.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = blend_from_[i] + s * (blend_to_[i] - blend_from_[i]);
  return w;
}

double FaceModel::natural_blink(double t) const {
  if (options_.mean_blink_interval_s <= 0.0) return 0.0;
  // One blink per window of the mean interval, at a seeded place in its middle half, so
  // the intervals vary between half and one and a half times the mean, and any t is
  // answered without replaying the past. A blink may spill into the next window.
  const double window = options_.mean_blink_interval_s;
  const auto current = static_cast<std::int64_t>(std::floor(t / window));
  double closure = 0.0;
  for (std::int64_t k = current - 1; k <= current; ++k) {
    const double offset = window * (0.25 + 0.5 * unit_from(splitmix64(blink_seed_ ^ static_cast<std::uint64_t>(k))));
    closure =
        std::max(closure, blink_profile(t, static_cast<double>(k) * window + offset, options_.blink_duration_s, 1.0));
  }
  return closure;
}

double FaceModel::blink_closure(double t) const {
  double closure = natural_blink(t);
  for (const auto& b : deliberate_blinks_) closure = std::max(closure, blink_profile(t, b.start, b.duration, b.depth));
  return closure;
}

std::vector<std::pair<std::string, double>> FaceModel::weights(double t) const {
  const auto w = blend_weights(t);
  const auto& shapes = expression_shapes();
  std::vector<std::pair<std::string, double>> out;
  out.reserve(shapes.size() + 1);
  double others = 0.0;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (i != kNeutral) others += w[i];
  }
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    out.emplace_back(shapes[i].name, i == kNeutral ? std::max(0.0, 1.0 - others) : w[i]);
  }
  out.emplace_back(kBlink, blink_closure(t));
  return out;
}

std::vector<Eigen::Vector2d> FaceModel::shape(double t) const {
  const auto w = blend_weights(t);
  const auto& shapes = expression_shapes();
  Shape s = canonical_shape();
  double open_left = 1.0;
  double open_right = 1.0;
  for (std::size_t e = 0; e < shapes.size(); ++e) {
    if (w[e] == 0.0) continue;
    for (std::size_t p = 0; p < kPointCount; ++p) s[p] += w[e] * shapes[e].displacement[p];
    open_left *= 1.0 - w[e] * shapes[e].close_left;
    open_right *= 1.0 - w[e] * shapes[e].close_right;
  }
  keep_apart(s, kLeftUpperLid, kLeftLowerLid, kMinLidGap);
  keep_apart(s, kRightUpperLid, kRightLowerLid, kMinLidGap);
  keep_apart(s, kUpperLip, kLowerLip, kMinLipGap);
  const double blink_open = 1.0 - blink_closure(t);
  close_eye(s, kLeftUpperLid, kLeftLowerLid, 1.0 - open_left * blink_open);
  close_eye(s, kRightUpperLid, kRightLowerLid, 1.0 - open_right * blink_open);
  return {s.begin(), s.end()};
}

mocap::FaceFrame FaceModel::frame(double t, const HeadInImage& head, const std::string& source) {
  if (!std::isfinite(t)) throw Error("virtual human face: a frame was asked for at a time that is not finite");
  if (!head.translation.allFinite() || !std::isfinite(head.roll)) {
    throw Error("virtual human face: the head's translation and roll must be finite");
  }
  if (!std::isfinite(head.scale) || head.scale <= 0.0) {
    throw Error("virtual human face: the head's scale must be more than 0, not " + number(head.scale));
  }
  // Counter-clockwise as seen in an image whose v axis points down.
  const double c = std::cos(head.roll);
  const double s = std::sin(head.roll);
  Eigen::Matrix2d rotation;
  rotation << c, s, -s, c;
  const Eigen::Matrix2d linear = options_.face_width_px * head.scale * rotation;

  mocap::FaceFrame out;
  out.t = t;
  out.source = source;
  out.names = names_;
  out.head_translation = head.translation;
  out.head_scale = head.scale;
  out.head_roll = head.roll;
  const auto canonical = shape(t);
  out.points.reserve(canonical.size());
  for (const auto& p : canonical) {
    Eigen::Vector2d image = head.translation + linear * p;
    if (options_.point_noise_px > 0.0) {
      const double du = noise_(noise_rng_);
      const double dv = noise_(noise_rng_);
      image += options_.point_noise_px * Eigen::Vector2d(du, dv);
    }
    out.points.push_back(image);
  }
  return out;
}

}  // namespace selfsim::virtual_human
