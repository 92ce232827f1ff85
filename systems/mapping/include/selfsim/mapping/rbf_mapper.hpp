// RbfMapper: radial basis functions on the whole body map, with an affine tail on all
// channels: y(x) = A x + b + sum_i w_i phi(|x - x_i|), interpolating the babbled poses
// (up to the kernel's regularisation). It learns cross-talk between channels, but it needs
// at least channels + 1 poses in general position, and far from them it extrapolates the
// affine tail rather than the default mapping.
#pragma once

#include "selfsim/mapping/zone_mapper.hpp"

namespace selfsim::mapping {

class RbfMapper final : public ZoneMapper {
 public:
  [[nodiscard]] std::string_view kind() const override { return "rbf"; }
  [[nodiscard]] std::size_t min_poses(const ZoneLayout& layout) const override { return layout.channels.size() + 1; }

  [[nodiscard]] const Eigen::MatrixXd& centres() const { return centres_; }  // channels x centres
  [[nodiscard]] const Eigen::MatrixXd& weights() const { return weights_; }  // joints x centres
  // joints x (channels + 1): per joint, a slope per channel, then the intercept.
  [[nodiscard]] const Eigen::MatrixXd& affine() const { return affine_; }

  // The state of a fitted mapper, as a mapping file holds it (kernel width positive).
  // Throws selfsim::Error when the layout is invalid or the sizes or numbers do not fit.
  void restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::MatrixXd& centres,
               const Eigen::MatrixXd& weights, const Eigen::MatrixXd& affine, std::size_t samples);

 private:
  double do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) override;
  void do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const override;

  KernelFunction phi_;
  Eigen::MatrixXd centres_;
  Eigen::MatrixXd weights_;
  Eigen::MatrixXd affine_;
};

}  // namespace selfsim::mapping
