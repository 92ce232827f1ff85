#include "selfsim/mapping/rbf_residual_mapper.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <limits>
#include <vector>

#include "rbf_math.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

// One centre has no nearest other: its width is the default mapping's error there in
// reading units (the correction reaches about as far as the error it corrects), or one
// reading unit when the default is right there.
double single_centre_width(const DefaultMapping& defaults, const Eigen::MatrixXd& residual) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < residual.rows(); ++j) sum += std::abs(residual(j, 0) / defaults.gain_of(j));
  const double width = sum / static_cast<double>(residual.rows());
  return width > 1e-9 && std::isfinite(width) ? width : 1.0;
}

}  // namespace

double RbfResidualMapper::do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel& kernel) {
  const DefaultMapping defaults(layout);
  const Eigen::MatrixXd& x = poses.readings;
  const Eigen::Index n = x.cols();
  Eigen::MatrixXd residual = poses.joints;  // Y - D(X)
  Eigen::VectorXd prior(defaults.joints());
  for (Eigen::Index i = 0; i < n; ++i) {
    defaults.apply(x.col(i), prior);
    residual.col(i) -= prior;
  }

  // First the default mapping's error along each joint's own channel: a least-squares line
  // per joint (the suit's offset and gain there, as linear fits them; the mean offset when
  // the channel never moved), so that a few poses already calibrate each channel. The
  // Gaussian process below learns what remains: bends, cross-talk.
  const Eigen::Index joints = defaults.joints();
  Eigen::VectorXd slopes = Eigen::VectorXd::Zero(joints), intercepts(joints);
  for (Eigen::Index j = 0; j < joints; ++j) {
    const Eigen::VectorXd channel = x.row(defaults.channel_of(j)).transpose();
    const double mean_x = channel.mean(), mean_r = residual.row(j).mean();
    const double variance = (channel.array() - mean_x).square().sum();
    if (n > 1 && variance > 1e-12 * (1.0 + mean_x * mean_x) * static_cast<double>(n)) {
      slopes[j] = ((channel.array() - mean_x) * (residual.row(j).transpose().array() - mean_r)).sum() / variance;
    }
    intercepts[j] = mean_r - slopes[j] * mean_x;
    residual.row(j) -= (slopes[j] * channel.array() + intercepts[j]).matrix().transpose();
  }

  // The rest of the residual's model is a Gaussian process whose covariance is the kernel plus a
  // linear tail with a prior (weight `tail`, relative to the kernel): k(x, x') + s p(x)^T
  // p(x'), p(x) = [x; 1]. A tail of 0 leaves far poses at D; a large one lets the fit
  // correct D linearly everywhere, as rbf's tail does. Its weight is chosen, with the width
  // when that is 0, by the leave-one-out cost of the fit.
  Eigen::MatrixXd tail_basis(n, x.rows() + 1);  // P = [X^T 1]
  tail_basis << x.transpose(), Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd tail_gram = tail_basis * tail_basis.transpose();
  const auto tail_scale = [&](const Eigen::MatrixXd& kernel_matrix, double tail) {
    return tail * std::abs(kernel_matrix.diagonal().mean()) / tail_gram.diagonal().mean();
  };
  const auto system_for = [&](double width, double tail) {
    Kernel with_width = kernel;
    with_width.width = width;
    Eigen::MatrixXd system = detail::kernel_matrix(KernelFunction(with_width), x);
    const double scale = tail_scale(system, tail);
    system.diagonal().array() += detail::ridge(with_width, system);
    system += scale * tail_gram;
    return system;
  };

  Kernel resolved = kernel;
  double tail = 0.0;
  if (n > 1) {
    const Eigen::MatrixXd rhs = residual.transpose();
    const double spacing = detail::mean_nearest_spacing(x);
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<double> widths;
    if (kernel.width == 0.0) {
      for (double multiple : detail::kWidthMultiples) widths.push_back(multiple * spacing);
    } else {
      widths.push_back(kernel.width);
    }
    for (double width : widths) {
      for (double tail_weight : kTailWeights) {
        const double cost = detail::leave_one_out_cost(system_for(width, tail_weight), rhs, n);
        if (cost < best_cost) {
          best_cost = cost;
          resolved.width = width;
          tail = tail_weight;
        }
      }
    }
    if (resolved.width == 0.0) resolved.width = spacing;
  } else if (resolved.width == 0.0) {
    resolved.width = single_centre_width(defaults, residual);
  }
  const KernelFunction phi(resolved);
  const Eigen::MatrixXd system = system_for(resolved.width, tail);

  Eigen::MatrixXd solution;  // centres x joints
  // Gaussian and inverse multiquadric kernel matrices are positive definite: LDLT. The
  // others are not, and a thin plate's without a polynomial tail may be singular.
  const bool positive_definite =
      resolved.type == KernelType::gaussian || resolved.type == KernelType::inverse_multiquadric;
  if (positive_definite) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(system);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive()) solution = ldlt.solve(residual.transpose());
  }
  if (solution.size() == 0) {
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
    if (lu.rank() < n) {
      throw Error("the kernel matrix of " + describe(layout) + " is singular (" +
                  std::string(kernel_name(kernel.type)) +
                  " kernel): raise kernel.regularisation or choose another kernel");
    }
    solution = lu.solve(residual.transpose());
  }
  detail::check_finite(solution, describe(layout));

  default_ = defaults;
  phi_ = phi;
  centres_ = x;
  weights_ = solution.transpose();
  affine_ = (tail_scale(detail::kernel_matrix(phi, x), tail) * tail_basis.transpose() * solution).transpose();
  for (Eigen::Index j = 0; j < joints; ++j) {
    affine_(j, defaults.channel_of(j)) += slopes[j];
    affine_(j, x.rows()) += intercepts[j];
  }
  return resolved.width;
}

void RbfResidualMapper::do_map(const Eigen::Ref<const Eigen::VectorXd>& reading,
                               Eigen::Ref<Eigen::VectorXd> joints) const {
  default_.apply(reading, joints);
  detail::add_affine_terms(affine_, reading, joints);
  detail::add_kernel_terms(phi_, centres_, weights_, reading, joints);
}

void RbfResidualMapper::restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::MatrixXd& centres,
                                const Eigen::MatrixXd& weights, const Eigen::MatrixXd& affine, std::size_t samples) {
  layout.validate();
  kernel.validate(describe(layout));
  const KernelFunction phi(kernel);
  detail::check_restored_state(describe(layout), layout.channels.size(), layout.joints.size(), centres, weights,
                               affine);
  default_ = DefaultMapping(layout);
  phi_ = phi;
  centres_ = centres;
  weights_ = weights;
  affine_ = affine;
  set_trained(layout, kernel, samples);
}

}  // namespace selfsim::mapping
