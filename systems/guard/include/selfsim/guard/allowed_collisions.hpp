// The allowed-collision set: link pairs the guard never checks against each other.
//
// Three sources, as a setup assistant (MoveIt's) would gather them:
//  - adjacent: links joined by a joint, also through links with no collision geometry
//    (torso - shoulder sphere when the shoulder-pitch link between them has none);
//  - computed: pairs in contact at the neutral pose ("default"), in contact in every
//    random sample ("always"), or never within the margin over many random samples
//    ("never"); computed once per model and stored beside it (leo.allowed.yaml), see
//    `selfsim guard allowed`;
//  - named in the config or an SRDF's <disable_collisions>.
//
// Pairs are unordered and keyed by link name.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::robot {
class RobotModel;
}

namespace selfsim::guard {

class AllowedCollisions {
 public:
  // Adds the unordered pair (a, b) with a reason ("adjacent", "never", "srdf", ...). A pair
  // added twice keeps its first reason. a == b is ignored.
  void add(std::string_view a, std::string_view b, std::string_view reason);
  // Every pair of `other`.
  void merge(const AllowedCollisions& other);
  [[nodiscard]] bool contains(std::string_view a, std::string_view b) const;
  // The reason given for the pair, or "" if it is not allowed.
  [[nodiscard]] std::string reason(std::string_view a, std::string_view b) const;
  [[nodiscard]] std::size_t size() const { return pairs_.size(); }
  // (a, b, reason) with a < b, sorted.
  [[nodiscard]] std::vector<std::tuple<std::string, std::string, std::string>> pairs() const;

  // Throws InputError naming `source` if a pair names a link the model does not have.
  void check_links(const robot::RobotModel& model, const std::string& source) const;

 private:
  std::map<std::pair<std::string, std::string>, std::string, std::less<>> pairs_;
};

// Links joined by a joint, looking through links without collision geometry: two links
// with geometry are adjacent when the tree path between them passes only through links
// without geometry and contains at least one joint.
[[nodiscard]] AllowedCollisions adjacent_pairs(const robot::RobotModel& model);

struct ComputeAllowedOptions {
  std::size_t samples = 10000;  // random configurations, uniform within the limits
  std::uint64_t seed = 1;
  double margin = 0.005;  // a pair "collides" in a sample when closer than this
};

// Adjacent pairs plus the sampled ones ("default", "always", "never"), as described above.
[[nodiscard]] AllowedCollisions compute_allowed_collisions(const robot::RobotModel& model,
                                                           const ComputeAllowedOptions& options = {});

// A stable hash of the model's URDF file (FNV-1a, 64 bits, hex), stored in the allowed
// file to notice a stale one.
[[nodiscard]] std::string model_hash(const robot::RobotModel& model);

// The YAML file beside a model: robot, model_hash, samples, seed, margin, and
// pairs: [[a, b, reason], ...]. save throws Error if it cannot write.
void save_allowed_collisions(const AllowedCollisions& allowed, const robot::RobotModel& model,
                             const ComputeAllowedOptions& options, const std::filesystem::path& file);

struct AllowedFile {
  AllowedCollisions allowed;
  std::string robot;
  std::string model_hash;
};
// Throws InputError naming the file, line and column on a malformed file.
[[nodiscard]] AllowedFile load_allowed_collisions(const std::filesystem::path& file);

// `URDF_DIR/STEM.allowed.yaml` for a model loaded from URDF_DIR/STEM.urdf.
[[nodiscard]] std::filesystem::path default_allowed_file(const std::filesystem::path& urdf_file);

}  // namespace selfsim::guard
