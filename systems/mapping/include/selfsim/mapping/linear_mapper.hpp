// LinearMapper, the baseline body map: each joint an affine function of its default
// channel alone, joint_j = slope_j * reading_c(j) + intercept_j, fitted by least squares.
// It calibrates the suit's offset and gain per channel but learns no bend and no
// cross-talk between channels.
#pragma once

#include "selfsim/mapping/zone_mapper.hpp"

namespace selfsim::mapping {

class LinearMapper final : public ZoneMapper {
 public:
  [[nodiscard]] std::string_view kind() const override { return "linear"; }
  [[nodiscard]] std::size_t min_poses(const ZoneLayout&) const override { return 2; }

  [[nodiscard]] const Eigen::VectorXd& slopes() const { return slopes_; }          // per joint
  [[nodiscard]] const Eigen::VectorXd& intercepts() const { return intercepts_; }  // per joint, radians

  // The state of a fitted mapper, as a mapping file holds it. Throws selfsim::Error when
  // the layout is invalid or the sizes or numbers do not fit it.
  void restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::VectorXd& slopes,
               const Eigen::VectorXd& intercepts, std::size_t samples);

 private:
  double do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) override;
  void do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const override;

  std::vector<Eigen::Index> channel_;  // per joint, its default channel's index
  Eigen::VectorXd slopes_;
  Eigen::VectorXd intercepts_;
};

}  // namespace selfsim::mapping
