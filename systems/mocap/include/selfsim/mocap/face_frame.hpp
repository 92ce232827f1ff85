// One reading of a face tracker: 2D facial feature points in the image (brows, eye
// corners, lids, mouth corners, lips) and the head's pose in the image plane as a face
// tracker sees it (translation, scale, in-plane rotation). The virtual human publishes it;
// a real face tracker's driver would publish the same, so the facial mapping works on
// either. Point names are shared between frames of one source.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim::mocap {

struct FaceFrame {
  double t = 0.0;                                              // the run's clock, seconds
  std::string source;                                          // the component that produced it
  std::shared_ptr<const std::vector<std::string>> names;       // one per point, e.g. "left_brow_inner"
  std::vector<Eigen::Vector2d> points;                         // image pixels (u right, v down)
  Eigen::Vector2d head_translation = Eigen::Vector2d::Zero();  // the face's centre in the image (px)
  double head_scale = 1.0;  // the face's size relative to its size at the reference distance
  double head_roll = 0.0;   // in-plane rotation of the face, radians (counter-clockwise in the image)

  [[nodiscard]] std::optional<std::size_t> index_of(std::string_view name) const {
    if (!names) return std::nullopt;
    for (std::size_t i = 0; i < names->size(); ++i) {
      if ((*names)[i] == name) return i;
    }
    return std::nullopt;
  }
};

}  // namespace selfsim::mocap
