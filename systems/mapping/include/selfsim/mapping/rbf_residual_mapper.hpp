// RbfResidualMapper, the thesis's body map: the zone's default one-to-one mapping D plus
// radial basis functions that learn its error at the babbled poses,
// y(x) = D(x) + A [x; 1] + sum_i w_i phi(|x - x_i|). A holds first each joint's
// least-squares line along its own channel (the suit's offset and gain there; the mean
// offset for one pose), then the rest of the error: a Gaussian process with a linear part
// that has a prior (not an interpolant with a free tail), so it can be fitted to any
// number of poses (one will do), and with few poses or a prior that says so it stays near
// the corrected D far from them. The prior's weight (0 to 10 times the
// kernel's) and, for a kernel width of 0, the width are chosen by the fit's leave-one-out
// error over the babbled poses.
#pragma once

#include "selfsim/mapping/zone_mapper.hpp"

namespace selfsim::mapping {

class RbfResidualMapper final : public ZoneMapper {
 public:
  [[nodiscard]] std::string_view kind() const override { return "rbf_residual"; }
  [[nodiscard]] std::size_t min_poses(const ZoneLayout&) const override { return 1; }

  [[nodiscard]] const Eigen::MatrixXd& centres() const { return centres_; }  // channels x centres
  [[nodiscard]] const Eigen::MatrixXd& weights() const { return weights_; }  // joints x centres
  [[nodiscard]] const Eigen::MatrixXd& affine() const { return affine_; }    // joints x (channels + 1)

  // The weights of the affine correction's prior that a fit chooses among.
  static constexpr double kTailWeights[] = {0.0, 0.01, 0.1, 1.0, 10.0};

  // The state of a fitted mapper, as a mapping file holds it (kernel width positive).
  // Throws selfsim::Error when the layout is invalid or the sizes or numbers do not fit.
  void restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::MatrixXd& centres,
               const Eigen::MatrixXd& weights, const Eigen::MatrixXd& affine, std::size_t samples);

 private:
  double do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) override;
  void do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const override;

  DefaultMapping default_;
  KernelFunction phi_;
  Eigen::MatrixXd centres_;
  Eigen::MatrixXd weights_;
  Eigen::MatrixXd affine_;
};

}  // namespace selfsim::mapping
