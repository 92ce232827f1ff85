#include "rbf_math.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping::detail {

double mean_nearest_spacing(const Eigen::MatrixXd& centres) {
  const Eigen::Index n = centres.cols();
  if (n < 2) return 0.0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < n; ++k) {
      if (k != i) nearest = std::min(nearest, (centres.col(i) - centres.col(k)).squaredNorm());
    }
    sum += std::sqrt(nearest);
  }
  return sum / static_cast<double>(n);
}

Eigen::MatrixXd kernel_matrix(const KernelFunction& phi, const Eigen::MatrixXd& centres) {
  const Eigen::Index n = centres.cols();
  Eigen::MatrixXd matrix(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k <= i; ++k) {
      matrix(i, k) = matrix(k, i) = phi.of_squared_distance((centres.col(i) - centres.col(k)).squaredNorm());
    }
  }
  return matrix;
}

double ridge(const Kernel& kernel, const Eigen::MatrixXd& phi) {
  const double mean_diagonal = phi.diagonal().mean();
  return mean_diagonal != 0.0 ? kernel.regularisation * std::abs(mean_diagonal) : kernel.regularisation;
}

double leave_one_out_cost(const Eigen::MatrixXd& system, const Eigen::MatrixXd& rhs, Eigen::Index poses) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (lu.rank() < system.rows()) return kInfinity;
  const Eigen::MatrixXd inverse = lu.inverse();
  const Eigen::MatrixXd solution = inverse * rhs;
  double cost = 0.0;
  for (Eigen::Index k = 0; k < poses; ++k) {
    const double diagonal = inverse(k, k);
    if (!(std::abs(diagonal) > 1e-12 * inverse.cwiseAbs().maxCoeff())) return kInfinity;
    cost += (solution.row(k) / diagonal).squaredNorm();
  }
  return std::isfinite(cost) ? cost : kInfinity;
}

void check_restored_state(const std::string& owner, std::size_t channels, std::size_t joints,
                          const Eigen::MatrixXd& centres, const Eigen::MatrixXd& weights,
                          const Eigen::MatrixXd& affine) {
  const auto c = static_cast<Eigen::Index>(channels), j = static_cast<Eigen::Index>(joints);
  if (centres.rows() != c || centres.cols() < 1 || weights.rows() != j || weights.cols() != centres.cols() ||
      affine.rows() != j || affine.cols() != c + 1) {
    throw Error(owner + " needs centres of " + std::to_string(channels) + " readings, " + std::to_string(joints) +
                " weights per centre and " + std::to_string(channels + 1) + " affine terms per joint");
  }
  if (!centres.allFinite() || !weights.allFinite() || !affine.allFinite()) {
    throw Error(owner + " was given numbers that are not finite");
  }
}

void check_finite(const Eigen::MatrixXd& solution, const std::string& owner) {
  if (!solution.allFinite()) {
    throw Error("the fit of " + owner +
                " gave numbers that are not finite: the babbled poses are too close together for its kernel; raise "
                "kernel.regularisation or kernel.width");
  }
}

}  // namespace selfsim::mapping::detail
