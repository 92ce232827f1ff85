#include "body.hpp"

#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::virtual_human {
namespace {

using mocap::BvhChannel;
constexpr double kDeg = M_PI / 180.0;

std::vector<BvhChannel> rotations(const std::string& order) {
  std::vector<BvhChannel> out;
  for (char axis : order) {
    out.push_back(axis == 'X' ? BvhChannel::Xrotation : axis == 'Y' ? BvhChannel::Yrotation : BvhChannel::Zrotation);
  }
  return out;
}

int axis_index(char axis) { return axis == 'X' ? 0 : axis == 'Y' ? 1 : 2; }

// Rest directions in the base frame: the upper arm hangs down; its elbow bends about the
// person's right (+y); the right hand hangs with its back outward (+y), the left's inward.
const Eigen::Vector3d kDown(0, 0, -1);
const Eigen::Vector3d kRight(0, 1, 0);

Eigen::Matrix3d frame_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Matrix3d f;
  f.col(0) = a;
  f.col(1) = b;
  f.col(2) = a.cross(b);
  return f;
}

}  // namespace

Eigen::Vector3d euler_angles(const Eigen::Matrix3d& r, const std::string& order) {
  const int i = axis_index(order[0]), j = axis_index(order[1]), k = axis_index(order[2]);
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;  // +1 for a cyclic order (XYZ, YZX, ZXY)
  const double b = std::asin(std::clamp(s * r(i, k), -1.0, 1.0));
  const double a = std::atan2(-s * r(j, k), r(k, k));
  const double c = std::atan2(-s * r(i, j), r(i, i));
  return {a, b, c};
}

HandPose HandPose::facing(const Eigen::Vector3d& palm, const Eigen::Vector3d& fingers, const Eigen::Vector3d& back) {
  HandPose h;
  h.palm = palm;
  const Eigen::Vector3d x = fingers.normalized();
  const Eigen::Vector3d z = (back - back.dot(x) * x).normalized();
  h.axes.col(0) = x;
  h.axes.col(1) = z.cross(x);
  h.axes.col(2) = z;
  return h;
}

Eigen::Matrix3d Body::bvh_from_base() {
  Eigen::Matrix3d m;
  m << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  return m;
}

Body::Body(BodyProportions p) : proportions_(p) {
  const auto check = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw Error(std::string("the virtual human's '") + what + "' must be positive");
  };
  check(p.torso, "torso");
  check(p.shoulder_half_width, "shoulder_half_width");
  check(p.neck, "neck");
  check(p.upper_arm, "upper_arm");
  check(p.forearm, "forearm");
  check(p.hand, "hand");
  check(p.hand_thickness, "hand_thickness");
  if (!(p.max_lean_deg >= 0.0 && p.max_lean_deg <= 80.0))
    throw Error("the virtual human's 'max_lean_deg' must be in [0, 80]");
  if (!p.stand_at.allFinite() || !std::isfinite(p.hip_height))
    throw Error("the virtual human's 'stand_at' must be finite");

  using V = Eigen::Vector3d;
  std::vector<BvhChannel> root = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
  for (auto c : rotations("ZXY")) root.push_back(c);
  hips_ = skeleton_.add_joint("hips", std::nullopt, V::Zero(), root);
  neck_ = skeleton_.add_joint("neck", hips_, V(0, p.torso, 0), rotations("ZXY"));
  head_ = skeleton_.add_joint("head", neck_, V(0, p.neck, 0), rotations("ZXY"), V(0, 0.12, 0));
  right_shoulder_ =
      skeleton_.add_joint("right_shoulder", hips_, V(-p.shoulder_half_width, p.torso, 0), rotations("XZY"));
  right_elbow_ = skeleton_.add_joint("right_elbow", right_shoulder_, V(0, -p.upper_arm, 0), rotations("XYZ"));
  right_wrist_ =
      skeleton_.add_joint("right_wrist", right_elbow_, V(0, -p.forearm, 0), rotations("XZY"), V(0, -p.hand, 0));
  left_shoulder_ = skeleton_.add_joint("left_shoulder", hips_, V(p.shoulder_half_width, p.torso, 0), rotations("XZY"));
  left_elbow_ = skeleton_.add_joint("left_elbow", left_shoulder_, V(0, -p.upper_arm, 0), rotations("XYZ"));
  left_wrist_ = skeleton_.add_joint("left_wrist", left_elbow_, V(0, -p.forearm, 0), rotations("XZY"), V(0, -p.hand, 0));
  for (const auto& joint : skeleton_.joints()) {
    for (auto c : joint.channels) channel_names_.push_back(joint.name + "." + mocap::to_string(c));
  }
}

std::optional<std::size_t> Body::channel(const std::string& name) const {
  for (std::size_t i = 0; i < channel_names_.size(); ++i) {
    if (channel_names_[i] == name) return i;
  }
  return std::nullopt;
}

void Body::set_rotation(std::vector<double>& values, std::size_t joint, const Eigen::Matrix3d& local_in_base) const {
  const Eigen::Matrix3d m = bvh_from_base();
  const Eigen::Matrix3d local = m * local_in_base * m.transpose();
  const auto& j = skeleton_.joints()[joint];
  const std::string order = j.rotation_order();
  const Eigen::Vector3d angles = euler_angles(local, order) / kDeg;
  std::size_t r = 0;
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    if (mocap::is_rotation(j.channels[c])) values[j.first_channel + c] = angles[static_cast<Eigen::Index>(r++)];
  }
}

std::vector<double> Body::neutral() const {
  std::vector<double> values(channel_count(), 0.0);
  const Eigen::Vector3d hips(proportions_.stand_at.x(), proportions_.stand_at.y(), proportions_.hip_height);
  const Eigen::Vector3d hips_bvh = bvh_from_base() * hips;
  for (int k = 0; k < 3; ++k) values[static_cast<std::size_t>(k)] = hips_bvh[k];
  const Eigen::Matrix3d bend(Eigen::AngleAxisd(15.0 * kDeg, kRight));  // elbows a little bent forward
  set_rotation(values, right_elbow_, bend);
  set_rotation(values, left_elbow_, bend);
  return values;
}

Eigen::Vector3d Body::upright_shoulder() const {
  return {proportions_.stand_at.x(), proportions_.stand_at.y() + proportions_.shoulder_half_width,
          proportions_.hip_height + proportions_.torso};
}

double Body::distance_from_shoulder(const Eigen::Vector3d& palm) const { return (palm - upright_shoulder()).norm(); }

std::optional<std::vector<double>> Body::reach(const HandPose& hand, const std::vector<double>& from,
                                               double reach_margin) const {
  const BodyProportions& p = proportions_;
  const double l1 = p.upper_arm, l2 = p.forearm;
  const Eigen::Vector3d wrist = hand.palm - hand.axes.col(0) * (p.hand / 2);
  const Eigen::Vector3d hips(p.stand_at.x(), p.stand_at.y(), p.hip_height);
  const Eigen::Vector3d shoulder_offset(0, p.shoulder_half_width, p.torso);  // base frame, upright

  // Lean toward the wrist, about the horizontal axis across that direction.
  Eigen::Vector3d toward(wrist.x() - hips.x(), wrist.y() - hips.y(), 0.0);
  toward = toward.norm() > 1e-6 ? toward.normalized() : Eigen::Vector3d(-1, 0, 0);
  const Eigen::Vector3d lean_axis = Eigen::Vector3d::UnitZ().cross(toward);
  const auto shoulder_at = [&](double lean) -> Eigen::Vector3d {
    return hips + Eigen::AngleAxisd(lean, lean_axis) * shoulder_offset;
  };
  const double comfortable = reach_margin * (l1 + l2);
  const double max_lean = p.max_lean_deg * kDeg;
  double lean = 0.0;
  if ((wrist - shoulder_at(0.0)).norm() > comfortable) {
    if ((wrist - shoulder_at(max_lean)).norm() > (l1 + l2) * 0.999) return std::nullopt;
    double lo = 0.0, hi = max_lean;
    for (int k = 0; k < 40; ++k) {
      const double mid = (lo + hi) / 2;
      ((wrist - shoulder_at(mid)).norm() > comfortable ? lo : hi) = mid;
    }
    lean = hi;
  }
  const Eigen::Matrix3d torso(Eigen::AngleAxisd(lean, lean_axis));
  const Eigen::Vector3d shoulder = shoulder_at(lean);

  // Two-link arm: the elbow on the circle of solutions nearest "down and a little outward".
  Eigen::Vector3d to_wrist = wrist - shoulder;
  const double d = std::clamp(to_wrist.norm(), std::abs(l1 - l2) + 1e-3, l1 + l2 - 1e-6);
  const Eigen::Vector3d u = to_wrist.normalized();
  const double a = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
  const double r = std::sqrt(std::max(0.0, l1 * l1 - a * a));
  Eigen::Vector3d prefer(0.0, 0.3, -1.0);
  Eigen::Vector3d v = prefer - prefer.dot(u) * u;
  if (v.norm() < 1e-6) v = kRight - kRight.dot(u) * u;
  v.normalize();
  const Eigen::Vector3d elbow = shoulder + a * u + r * v;
  const Eigen::Vector3d upper = (elbow - shoulder).normalized();
  const Eigen::Vector3d fore = (shoulder + d * u - elbow).normalized();
  const Eigen::Vector3d bend_axis = v.cross(u).normalized();
  const double flex = std::atan2(upper.cross(fore).dot(bend_axis), upper.dot(fore));

  const Eigen::Matrix3d shoulder_global = frame_of(bend_axis, upper) * frame_of(kRight, kDown).transpose();
  const Eigen::Matrix3d elbow_local(Eigen::AngleAxisd(flex, kRight));
  const Eigen::Matrix3d elbow_global = shoulder_global * elbow_local;
  const Eigen::Matrix3d hand_rest = frame_of(kDown, Eigen::Vector3d(-1, 0, 0));  // fingers down, lateral back
  const Eigen::Matrix3d hand_global = hand.axes * hand_rest.transpose();

  std::vector<double> values = from;
  if (values.size() != channel_count()) values = neutral();
  const Eigen::Vector3d hips_bvh = bvh_from_base() * hips;
  for (int k = 0; k < 3; ++k) values[static_cast<std::size_t>(k)] = hips_bvh[k];
  set_rotation(values, hips_, torso);
  set_rotation(values, neck_, Eigen::Matrix3d(Eigen::AngleAxisd(-0.7 * lean, lean_axis)));  // keeps looking ahead
  set_rotation(values, right_shoulder_, torso.transpose() * shoulder_global);
  set_rotation(values, right_elbow_, elbow_local);
  set_rotation(values, right_wrist_, elbow_global.transpose() * hand_global);
  return values;
}

Segments Body::segments(const std::vector<double>& values) const {
  const auto g = skeleton_.global_transforms(values);
  const Eigen::Matrix3d m = bvh_from_base();
  const auto point = [&](std::size_t j) { return Eigen::Vector3d(m.transpose() * g[j].translation()); };
  const auto rotation = [&](std::size_t j) { return Eigen::Matrix3d(m.transpose() * g[j].linear() * m); };
  Segments s;
  s.hips = point(hips_);
  s.right_shoulder = point(right_shoulder_);
  s.right_elbow = point(right_elbow_);
  s.right_wrist = point(right_wrist_);
  s.head = point(head_);
  const Eigen::Matrix3d hand_rest = frame_of(kDown, Eigen::Vector3d(-1, 0, 0));
  s.right_hand.axes = rotation(right_wrist_) * hand_rest;
  s.right_hand.palm = s.right_wrist + s.right_hand.axes.col(0) * (proportions_.hand / 2);
  s.head_axes = m.transpose() * g[head_].linear();
  return s;
}

}  // namespace selfsim::virtual_human
