// A camera's calibration as the vision chain uses it: the intrinsics (camera matrix and
// distortion, OpenCV's model) for one image size, and the camera's pose in the robot's
// base frame, read from an OpenCV FileStorage YAML file. It projects base-frame points
// to pixels and back-projects pixels onto a horizontal plane (the table top z = 0, or a
// given height), which is how a blob's centroid becomes a position.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace selfsim::vision {

struct Calibration {
  std::string source;  // the file it was read from ("" when built in code)
  int width = 0;
  int height = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Mat distortion = cv::Mat::zeros(1, 5, CV_64F);                   // k1 k2 p1 p2 [k3 ...]
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();  // camera axes: x right, y down, z forward

  // The pixel a base-frame point appears at, or nothing when it is not in front of the camera.
  [[nodiscard]] std::optional<cv::Point2d> project(const Eigen::Vector3d& base_point) const;
  // The base-frame point on the plane z = plane_z seen at `pixel`, or nothing when the ray
  // misses the plane (parallel, or the plane is behind the camera).
  [[nodiscard]] std::optional<Eigen::Vector3d> on_plane(const cv::Point2d& pixel, double plane_z) const;
  // The distance along the optical axis to a base-frame point (m).
  [[nodiscard]] double depth(const Eigen::Vector3d& base_point) const;
};

// Reads a calibration file: image_width, image_height, camera_matrix (3x3),
// distortion_coefficients (1xN or Nx1, N in 4, 5, 8, 12, 14) and base_from_camera (a 4x4
// rigid transform), or instead rvec and tvec (the camera's pose in the base frame as a
// Rodrigues vector and a translation). Throws selfsim::InputError naming the file and the
// key for a missing file, a file that does not parse, a missing or malformed entry.
[[nodiscard]] Calibration load_calibration(const std::string& path);

// Writes `calibration` in the format load_calibration reads (base_from_camera as 4x4).
void save_calibration(const Calibration& calibration, const std::string& path);

}  // namespace selfsim::vision
