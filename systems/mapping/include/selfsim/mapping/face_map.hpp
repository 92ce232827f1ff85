// Face map files and the face mapper (thesis 3.1.5-3.1.6). A FaceRegionMap is one facial
// region's learned map: the robot and region it was trained for, the face tracker's points
// it reads (normalised by normalised_face_points), the robot's joints it gives and its
// FaceNetwork. It is saved as YAML (format in systems/mapping/README.md, 17 significant
// digits, so a loaded map maps every frame exactly as the saved one did). FaceMapper maps
// every FaceFrame through each region's map onto the robot's joints; a frame that lacks
// one of a region's points, or holds a NaN, leaves that region unmapped and is counted.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "selfsim/mapping/face_network.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::mapping {

struct FaceRegionMap {
  std::string robot;
  std::string region;               // right_eye_brow, left_eye_brow, mouth
  std::vector<std::string> points;  // the tracker's points read, (x, y) each, in input order
  std::vector<std::string> joints;  // the robot's joints given, in output order
  std::size_t samples = 0;          // the samples it was fitted to
  double training_rms = 0.0;        // its error on them (the joints' units)
  FaceNetwork network;
};

// What the loader checks a face map file against; an empty field accepts anything.
struct FaceMapExpectation {
  std::string robot;
  std::string region;
};

// Writes a trained map (atomically: a temporary file beside `file`, then a rename).
// Throws selfsim::Error naming the file when it cannot, or when the map is not trained.
void save_face_map(const FaceRegionMap& map, const std::filesystem::path& file);
[[nodiscard]] std::string face_map_to_yaml(const FaceRegionMap& map);
// Reads a face map file. Throws selfsim::InputError holding every problem of the file,
// one a line, each at its file:line:column (a map for another robot or region among them).
[[nodiscard]] FaceRegionMap load_face_map(const std::filesystem::path& file, const FaceMapExpectation& expect = {});
[[nodiscard]] FaceRegionMap parse_face_map(const std::string& yaml, const std::string& source_name,
                                           const FaceMapExpectation& expect = {});

// One region's mapping so far.
struct FaceRegionStatus {
  std::string region;
  std::size_t mapped = 0;
  std::size_t dropped = 0;   // frames that lacked one of its points or held a NaN
  std::string last_problem;  // why the last one was dropped
};

class FaceMapper {
 public:
  // Every map's joints must be the model's degrees of freedom, each region mapped once,
  // each map for this model's robot. Throws selfsim::Error naming the map otherwise.
  FaceMapper(const robot::RobotModel& model, std::vector<FaceRegionMap> maps);

  // Maps the frame's regions into `out` (sized to the model's degrees of freedom on the
  // first call; joints no region maps keep their last value, rest 0). Returns whether at
  // least one region was mapped; skipped() lists the regions that were not.
  bool map(const mocap::FaceFrame& frame, OtherJointState& out);

  [[nodiscard]] const std::vector<std::size_t>& skipped() const { return skipped_; }
  [[nodiscard]] const std::vector<FaceRegionStatus>& status() const { return status_; }
  [[nodiscard]] const std::vector<FaceRegionMap>& maps() const { return maps_; }
  // The model's degree-of-freedom index of each joint of map r.
  [[nodiscard]] const std::vector<Eigen::Index>& dofs(std::size_t r) const { return dofs_[r]; }

 private:
  std::vector<FaceRegionMap> maps_;
  std::vector<std::vector<Eigen::Index>> dofs_;
  std::vector<FaceRegionStatus> status_;
  std::vector<std::size_t> skipped_;
  std::size_t dof_count_ = 0;
  std::uint64_t frames_ = 0;
  Eigen::VectorXd scratch_;
};

}  // namespace selfsim::mapping
