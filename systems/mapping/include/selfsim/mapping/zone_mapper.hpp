// ZoneMapper: one zone's learned body map, from the suit's reading of the person's body to
// the robot's joint angles (thesis 3.2), fitted to the poses the robot babbled while the
// person imitated it. Three kinds: "linear" (each joint an affine function of its default
// channel, the baseline), "rbf" (radial basis functions on the whole map with an affine
// tail) and "rbf_residual" (the default one-to-one mapping plus radial basis functions
// that learn its error, the thesis's choice). make_mapper makes one by kind.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/mapping/kernel.hpp"
#include "selfsim/mapping/zone_layout.hpp"

namespace selfsim::mapping {

struct FitReport {
  std::size_t used = 0;                // distinct poses the map was fitted to (its centres)
  std::size_t dropped_non_finite = 0;  // samples with a NaN or an infinity, left out
  std::size_t merged_duplicates = 0;   // samples whose reading repeated an earlier one
  double width_used = 0.0;             // the kernel width fitted with (0 for linear)
};

class ZoneMapper {
 public:
  virtual ~ZoneMapper();

  [[nodiscard]] virtual std::string_view kind() const = 0;
  // The fewest distinct babbled poses this kind can be fitted to for `layout`.
  [[nodiscard]] virtual std::size_t min_poses(const ZoneLayout& layout) const = 0;

  // Fits the map to `samples` (validating the layout, the kernel and every sample first).
  // Samples holding a non-finite value are dropped, samples whose readings coincide
  // (closer than 1e-9) become one pose with their joint angles averaged. Throws
  // selfsim::Error, a sentence naming the zone, for a sample of the wrong size, too few
  // poses, poses the kind cannot be fitted to, or a singular system; the mapper is then
  // left as it was.
  FitReport fit(const ZoneLayout& layout, const std::vector<TrainingSample>& samples, const Kernel& kernel = {});

  // joints = the map at `reading`. The mapper is trained, reading has one value per
  // channel and joints one per joint; nothing is checked and nothing allocated (the
  // per-frame path). Safe to call from several threads at once.
  void map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const {
    do_map(reading, joints);
  }
  // map() after checking that the mapper is trained and the sizes match (selfsim::Error).
  void map_checked(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const;

  [[nodiscard]] const ZoneLayout& layout() const { return layout_; }
  // The kernel the map was fitted with, its width resolved when it was 0 (for linear, as
  // given: it uses none).
  [[nodiscard]] const Kernel& kernel() const { return kernel_; }
  [[nodiscard]] bool trained() const { return trained_; }
  [[nodiscard]] std::size_t samples() const { return samples_; }  // distinct poses fitted to

 protected:
  ZoneMapper() = default;
  ZoneMapper(const ZoneMapper&) = default;
  ZoneMapper& operator=(const ZoneMapper&) = default;

  // Distinct, finite babbled poses, one column each, at least min_poses(layout).
  struct Poses {
    Eigen::MatrixXd readings;  // channels x poses
    Eigen::MatrixXd joints;    // joints x poses
  };
  // Fits the model and returns the kernel width it used (0 when it uses none). Throws
  // selfsim::Error without changing the model.
  virtual double do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) = 0;
  virtual void do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const = 0;

  // What a fit or a restore leaves besides the model.
  void set_trained(ZoneLayout layout, Kernel kernel, std::size_t samples);
  // "mapper.KIND for zone 'ZONE'", for sentences.
  [[nodiscard]] std::string describe(const ZoneLayout& layout) const;

 private:
  ZoneLayout layout_;
  Kernel kernel_;
  std::size_t samples_ = 0;
  bool trained_ = false;
};

[[nodiscard]] const std::vector<std::string>& mapper_kinds();  // linear, rbf, rbf_residual
// An untrained mapper of `kind`; throws selfsim::Error listing the kinds for another name.
[[nodiscard]] std::unique_ptr<ZoneMapper> make_mapper(std::string_view kind);

}  // namespace selfsim::mapping
