// Test support for the BVH commands: a take as another tool would write it.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "selfsim/mocap/bvh.hpp"

namespace selfsim::cli_test {

// The clip in Z-up metres with Mixamo's names: the root turned from Y up to Z up, every
// length scaled by 1/100.
inline std::string as_other_tool(const selfsim::mocap::BvhClip& clip) {
  const std::map<std::string, std::string> names = {{"hips", "Hips"},
                                                    {"neck", "Neck"},
                                                    {"head", "Head"},
                                                    {"right_shoulder", "RightArm"},
                                                    {"right_elbow", "RightForeArm"},
                                                    {"right_wrist", "RightHand"},
                                                    {"left_shoulder", "LeftArm"},
                                                    {"left_elbow", "LeftForeArm"},
                                                    {"left_wrist", "LeftHand"}};
  Eigen::Matrix3d y_to_z;  // (x, y, z) Y-up -> (x, -z, y) Z-up
  y_to_z << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  selfsim::mocap::BvhClip out;
  for (const auto& j : clip.joints()) {
    const Eigen::Vector3d offset = (j.parent ? Eigen::Matrix3d::Identity() : y_to_z) * j.offset * 0.01;
    std::optional<Eigen::Vector3d> end;
    if (j.end_site) end = *j.end_site * 0.01;
    (void)out.add_joint(names.at(j.name), j.parent, offset, j.channels, end);
  }
  std::string text = out.to_text();
  text = text.substr(0, text.find("Frames:"));
  std::ostringstream frames;
  frames.precision(12);
  frames << "Frames: " << clip.frame_count() << "\nFrame Time: " << clip.frame_time() << "\n";
  const auto& root = clip.joints()[0];
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    std::vector<double> v(clip.frame(f).begin(), clip.frame(f).end());
    // The root: positions, then Z X Y rotations (degrees).
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    const double d = M_PI / 180.0;
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(v[3] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4] * d, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(v[5] * d, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    const Eigen::Vector3d moved = y_to_z * p * 0.01;
    const Eigen::Vector3d zxy = (y_to_z * r).eulerAngles(2, 0, 1) / d;
    v[0] = moved.x(), v[1] = moved.y(), v[2] = moved.z(), v[3] = zxy[0], v[4] = zxy[1], v[5] = zxy[2];
    EXPECT_EQ(root.rotation_order(), "ZXY");
    for (std::size_t i = 0; i < v.size(); ++i) frames << (i ? " " : "") << v[i];
    frames << "\n";
  }
  return text + frames.str();
}

}  // namespace selfsim::cli_test
