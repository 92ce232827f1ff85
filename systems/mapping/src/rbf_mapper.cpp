#include "selfsim/mapping/rbf_mapper.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "rbf_math.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

// How many dimensions the poses span: the rank of their centred readings X, from the
// singular values of X X^T (their squares: a square matrix, so no QR preconditioner,
// whose Eigen code GCC 12 warns about; the squared tolerance is still far above
// rounding).
Eigen::Index spanned_dimensions(const Eigen::MatrixXd& readings) {
  const Eigen::MatrixXd centred = readings.colwise() - readings.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::NoQRPreconditioner> svd(centred * centred.transpose());
  const auto& squares = svd.singularValues();
  if (squares.size() == 0 || squares[0] <= 0.0) return 0;
  constexpr double kTolerance = 1e-6;  // relative, on the singular values of X
  return (squares.array() > kTolerance * kTolerance * squares[0]).count();
}

}  // namespace

double RbfMapper::do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) {
  const Eigen::MatrixXd& x = poses.readings;
  const Eigen::Index channels = x.rows(), n = x.cols(), joints = poses.joints.rows();
  if (const Eigen::Index rank = spanned_dimensions(x); rank < channels) {
    throw Error("collinear training poses: the " + std::to_string(n) + " babbled poses of zone '" + layout.zone +
                "' span " + std::to_string(rank) + " of its " + std::to_string(channels) +
                " channels; mapper.rbf needs at least " + std::to_string(channels + 1) +
                " poses in general position (mapper.rbf_residual needs no such thing)");
  }
  // The saddle system [[Phi + lambda I, P], [P^T, 0]] [W; C] = [Y; 0], P = [X^T 1].
  const Eigen::Index size = n + channels + 1;
  const auto system_for = [&](double width) {
    Kernel with_width = kernel;
    with_width.width = width;
    Eigen::MatrixXd system = Eigen::MatrixXd::Zero(size, size);
    const Eigen::MatrixXd kernel_matrix = detail::kernel_matrix(KernelFunction(with_width), x);
    system.topLeftCorner(n, n) = kernel_matrix;
    system.topLeftCorner(n, n).diagonal().array() += detail::ridge(with_width, kernel_matrix);
    system.block(0, n, n, channels) = x.transpose();
    system.block(0, n + channels, n, 1).setOnes();
    system.block(n, 0, channels + 1, n) = system.block(0, n, n, channels + 1).transpose();
    return system;
  };
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, joints);
  rhs.topRows(n) = poses.joints.transpose();
  Kernel resolved = kernel;
  if (resolved.width == 0.0) {
    resolved.width = detail::width_by_leave_one_out(detail::mean_nearest_spacing(x), rhs, n, system_for);
  }
  const KernelFunction phi(resolved);
  const Eigen::MatrixXd system = system_for(resolved.width);

  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (lu.rank() < size) {
    throw Error("the kernel system of " + describe(layout) + " is singular (" + std::string(kernel_name(kernel.type)) +
                " kernel): raise kernel.regularisation or choose another kernel");
  }
  const Eigen::MatrixXd solution = lu.solve(rhs);
  detail::check_finite(solution, describe(layout));

  phi_ = phi;
  centres_ = x;
  weights_ = solution.topRows(n).transpose();
  affine_ = solution.bottomRows(channels + 1).transpose();
  return resolved.width;
}

void RbfMapper::do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const {
  joints.setZero();
  detail::add_affine_terms(affine_, reading, joints);
  detail::add_kernel_terms(phi_, centres_, weights_, reading, joints);
}

void RbfMapper::restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::MatrixXd& centres,
                        const Eigen::MatrixXd& weights, const Eigen::MatrixXd& affine, std::size_t samples) {
  layout.validate();
  kernel.validate(describe(layout));
  const KernelFunction phi(kernel);
  detail::check_restored_state(describe(layout), layout.channels.size(), layout.joints.size(), centres, weights,
                               affine);
  phi_ = phi;
  centres_ = centres;
  weights_ = weights;
  affine_ = affine;
  set_trained(layout, kernel, samples);
}

}  // namespace selfsim::mapping
