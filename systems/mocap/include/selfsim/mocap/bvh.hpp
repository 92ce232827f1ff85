// BVH motion capture: the Biovision Hierarchy format that motion-capture software
// writes and streams. A BvhClip is a skeleton (joints with offsets and per-joint channel
// lists, any rotation order) and its frames. Parsing names the line of every problem:
// a wrong channel count, an unknown channel name, a missing MOTION section, a truncated
// frame, a value that is not a number.
//
// Conventions. Rotations are in degrees in the file; a joint's channels apply in the
// order listed, so "Zrotation Xrotation Yrotation" means R = Rz * Rx * Ry (the usual
// BVH reading). BVH carries no unit: `units_to_metres` converts offsets and positions
// when a caller knows them (centimetres are the common choice).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::mocap {

class BvhError : public InputError {
 public:
  using InputError::InputError;
};

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

[[nodiscard]] const char* to_string(BvhChannel channel);
[[nodiscard]] std::optional<BvhChannel> channel_from_string(std::string_view name);
[[nodiscard]] constexpr bool is_rotation(BvhChannel c) {
  return c == BvhChannel::Xrotation || c == BvhChannel::Yrotation || c == BvhChannel::Zrotation;
}

// What read_frame() found in a frame line.
enum class FrameCheck { Ok, WrongCount, NonNumber };

struct BvhJoint {
  std::string name;
  std::optional<std::size_t> parent;  // index into BvhClip::joints(); none for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;            // where this joint's values start in a frame
  std::optional<Eigen::Vector3d> end_site;  // the End Site offset, if the joint has one
  int line = 0;                             // where the joint is declared

  // The rotation channels' axes in order, e.g. "ZXY"; empty if the joint has none.
  [[nodiscard]] std::string rotation_order() const;
};

class BvhClip {
 public:
  // Throws BvhError with the file and line of the problem.
  [[nodiscard]] static BvhClip load(const std::filesystem::path& file);
  [[nodiscard]] static BvhClip parse(std::string_view text, const std::string& source);
  // Only the HIERARCHY and the MOTION header (Frames, Frame Time), as a stream sends
  // them before its frames; frames are then added with add_frame().
  [[nodiscard]] static BvhClip parse_header(std::string_view text, const std::string& source);

  [[nodiscard]] const std::vector<BvhJoint>& joints() const { return joints_; }
  [[nodiscard]] std::optional<std::size_t> find_joint(std::string_view name) const;
  [[nodiscard]] std::size_t channel_count() const { return channel_count_; }
  [[nodiscard]] std::size_t frame_count() const { return channel_count_ ? values_.size() / channel_count_ : 0; }
  [[nodiscard]] double frame_time() const { return frame_time_; }  // seconds
  [[nodiscard]] double frame_rate() const { return frame_time_ > 0 ? 1.0 / frame_time_ : 0.0; }
  [[nodiscard]] double duration() const { return static_cast<double>(frame_count()) * frame_time_; }
  [[nodiscard]] std::span<const double> frame(std::size_t index) const;
  [[nodiscard]] const std::string& source() const { return source_; }

  // Parses one frame line's values (exactly channel_count() finite numbers). Throws
  // BvhError naming `where` and what is wrong, and keeps nothing on error.
  [[nodiscard]] std::vector<double> parse_frame(std::string_view line, const SourceLocation& where) const;
  // The same without throwing (for streams that count and skip bad lines): fills
  // `values` and says what was wrong; `bad_token` gets the first non-number.
  [[nodiscard]] FrameCheck read_frame(std::string_view line, std::vector<double>& values,
                                      std::string* bad_token = nullptr) const;
  void add_frame(std::span<const double> values);

  // A joint's transform relative to its parent in one frame: its offset, with each position
  // channel replacing that coordinate of the offset (as Blender, three.js and the
  // exporters that write positions on every joint read them), then its rotations.
  [[nodiscard]] Eigen::Isometry3d local_transform(std::size_t frame, std::size_t joint) const;
  // Every joint's transform in the file's world frame for one frame.
  [[nodiscard]] std::vector<Eigen::Isometry3d> global_transforms(std::size_t frame) const;
  // The same for a frame's values given directly (channel_count() of them), e.g. a live
  // reading that is not in the clip.
  [[nodiscard]] Eigen::Isometry3d local_transform(std::span<const double> values, std::size_t joint) const;
  [[nodiscard]] std::vector<Eigen::Isometry3d> global_transforms(std::span<const double> values) const;
  // Axis-aligned bounds of the first root joint's position over all frames.
  [[nodiscard]] std::pair<Eigen::Vector3d, Eigen::Vector3d> root_path_bounds() const;

  // The clip as BVH text (HIERARCHY and MOTION), which parse() reads back exactly.
  [[nodiscard]] std::string to_text() const;

  // Building a clip in code (for recorders): joints in order, each parent before its children.
  BvhClip() = default;
  std::size_t add_joint(std::string name, std::optional<std::size_t> parent, const Eigen::Vector3d& offset,
                        std::vector<BvhChannel> channels, std::optional<Eigen::Vector3d> end_site = std::nullopt);
  void set_frame_time(double seconds) { frame_time_ = seconds; }

 private:
  std::string source_;
  std::vector<BvhJoint> joints_;
  std::size_t channel_count_ = 0;
  double frame_time_ = 0.0;
  std::vector<double> values_;  // frame-major
};

// Metres per file unit for a unit name: "m", "cm", "mm", "inch" / "in"; throws
// selfsim::Error naming the unknown unit.
[[nodiscard]] double units_to_metres(std::string_view unit);

}  // namespace selfsim::mocap
