// Reading, writing and using a camera calibration (see calibration.hpp).
#include "selfsim/vision/calibration.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "selfsim/util/error.hpp"

namespace selfsim::vision {

namespace {

InputError bad(const std::string& path, const std::string& message) {
  return InputError(SourceLocation{path, 0, 0}, message);
}

bool all_finite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e12, 1e12); }

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw bad(path, "calibration has no '" + key + "'");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw bad(path,
              "calibration entry '" + key + "' is not an OpenCV matrix (!!opencv-matrix with rows, cols, dt, data)");
  }
  if (m.empty())
    throw bad(path,
              "calibration entry '" + key + "' is not an OpenCV matrix (!!opencv-matrix with rows, cols, dt, data)");
  m.convertTo(m, CV_64F);
  if (!all_finite(m)) throw bad(path, "calibration entry '" + key + "' has a value that is not a finite number");
  return m;
}

int read_size(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw bad(path, "calibration has no '" + key + "'");
  if (!node.isInt()) throw bad(path, "calibration entry '" + key + "' must be a whole number of pixels");
  const int value = static_cast<int>(node);
  if (value <= 0 || value > 100000)
    throw bad(path, "calibration entry '" + key + "' must be between 1 and 100000 pixels");
  return value;
}

}  // namespace

std::optional<cv::Point2d> Calibration::project(const Eigen::Vector3d& base_point) const {
  const Eigen::Vector3d c = base_from_camera.inverse() * base_point;
  if (!(c.z() > 1e-9)) return std::nullopt;
  const std::vector<cv::Point3d> object{cv::Point3d(c.x(), c.y(), c.z())};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix, distortion, image);
  return image.front();
}

std::optional<Eigen::Vector3d> Calibration::on_plane(const cv::Point2d& pixel, double plane_z) const {
  const std::vector<cv::Point2d> distorted{pixel};
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(distorted, normalised, camera_matrix, distortion);
  const Eigen::Vector3d ray_camera(normalised.front().x, normalised.front().y, 1.0);
  const Eigen::Vector3d origin = base_from_camera.translation();
  const Eigen::Vector3d ray = base_from_camera.linear() * ray_camera;
  if (std::abs(ray.z()) < 1e-12) return std::nullopt;
  const double s = (plane_z - origin.z()) / ray.z();
  if (!(s > 0.0) || !std::isfinite(s)) return std::nullopt;
  return origin + s * ray;
}

double Calibration::depth(const Eigen::Vector3d& base_point) const {
  return (base_from_camera.inverse() * base_point).z();
}

Calibration load_calibration(const std::string& path) {
  if (path.empty()) throw Error("no calibration file given");
  if (!std::filesystem::is_regular_file(path)) throw bad(path, "calibration file does not exist or is not a file");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw bad(path, "calibration file cannot be opened");
  } catch (const cv::Exception& e) {
    throw bad(path, "calibration file is not valid OpenCV YAML: " + std::string(e.err));
  }
  Calibration c;
  c.source = path;
  try {
    c.width = read_size(fs, path, "image_width");
    c.height = read_size(fs, path, "image_height");
    const cv::Mat k = read_matrix(fs, path, "camera_matrix");
    if (k.rows != 3 || k.cols != 3) throw bad(path, "calibration entry 'camera_matrix' must be 3x3");
    c.camera_matrix = cv::Matx33d(k);
    if (!(c.camera_matrix(0, 0) > 0.0) || !(c.camera_matrix(1, 1) > 0.0)) {
      throw bad(path, "calibration entry 'camera_matrix' must have positive focal lengths fx and fy");
    }
    const cv::Mat d = read_matrix(fs, path, "distortion_coefficients");
    const int n = static_cast<int>(d.total());
    if ((d.rows != 1 && d.cols != 1) || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)) {
      throw bad(path, "calibration entry 'distortion_coefficients' must be a row of 4, 5, 8, 12 or 14 numbers");
    }
    c.distortion = d.reshape(1, 1).clone();
    if (!fs["base_from_camera"].empty()) {
      const cv::Mat t = read_matrix(fs, path, "base_from_camera");
      if (t.rows != 4 || t.cols != 4) throw bad(path, "calibration entry 'base_from_camera' must be 4x4");
      Eigen::Matrix4d m;
      cv::cv2eigen(t, m);
      const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
      if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0.0 ||
          m.row(3).cwiseAbs().sum() - 1.0 > 1e-9 || std::abs(m(3, 3) - 1.0) > 1e-9) {
        throw bad(path, "calibration entry 'base_from_camera' is not a rigid transform (rotation and translation)");
      }
      c.base_from_camera.linear() = r;
      c.base_from_camera.translation() = m.topRightCorner<3, 1>();
    } else if (!fs["rvec"].empty() || !fs["tvec"].empty()) {
      const cv::Mat rvec = read_matrix(fs, path, "rvec");
      const cv::Mat tvec = read_matrix(fs, path, "tvec");
      if (rvec.total() != 3 || tvec.total() != 3)
        throw bad(path, "calibration entries 'rvec' and 'tvec' must have 3 numbers each");
      cv::Mat r;
      cv::Rodrigues(rvec.reshape(1, 3), r);
      Eigen::Matrix3d re;
      cv::cv2eigen(r, re);
      c.base_from_camera.linear() = re;
      c.base_from_camera.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    } else {
      throw bad(path, "calibration has no camera pose: give 'base_from_camera' (4x4) or 'rvec' and 'tvec'");
    }
  } catch (const cv::Exception& e) {
    throw bad(path, "calibration file is malformed: " + std::string(e.err));
  }
  return c;
}

void save_calibration(const Calibration& calibration, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw Error("calibration file '" + path + "' cannot be written");
  fs << "image_width" << calibration.width << "image_height" << calibration.height;
  fs << "camera_matrix" << cv::Mat(calibration.camera_matrix);
  fs << "distortion_coefficients" << calibration.distortion;
  cv::Mat t;
  const Eigen::Matrix4d m = calibration.base_from_camera.matrix();
  cv::eigen2cv(m, t);
  fs << "base_from_camera" << t;
}

}  // namespace selfsim::vision
