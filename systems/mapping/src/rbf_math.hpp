// What the two radial-basis-function mappers share: the kernel matrix, the width taken
// from the data, the ridge, and the sum over centres that map() adds.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>

#include "selfsim/mapping/kernel.hpp"

namespace selfsim::mapping::detail {

// The mean distance from each centre (a column) to its nearest other one; 0 for one centre.
[[nodiscard]] double mean_nearest_spacing(const Eigen::MatrixXd& centres);

// Phi(i, k) = phi(|x_i - x_k|).
[[nodiscard]] Eigen::MatrixXd kernel_matrix(const KernelFunction& phi, const Eigen::MatrixXd& centres);

// lambda: the kernel's regularisation times Phi's mean diagonal, or the regularisation
// itself when that diagonal is 0 (thin plate).
[[nodiscard]] double ridge(const Kernel& kernel, const Eigen::MatrixXd& phi);

// Rippa's leave-one-out cost of an RBF fit: with M the fit's system matrix (its first
// `poses` rows and columns the regularised kernel matrix) and S = M^-1 rhs, leaving pose k
// out changes the fit's value at pose k by S_k / (M^-1)_kk. The sum of their squares over
// every pose and joint; +inf when M is singular or a pose cannot be left out (a tail that
// needs every pose).
[[nodiscard]] double leave_one_out_cost(const Eigen::MatrixXd& system, const Eigen::MatrixXd& rhs, Eigen::Index poses);

// The multiples of the poses' mean nearest spacing that a width of 0 chooses among.
inline constexpr double kWidthMultiples[] = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0};

// The width a kernel given width 0 gets: the multiple of `spacing` whose fit predicts each
// babbled pose best from the others (the lowest leave_one_out_cost), or `spacing` itself
// when no multiple gives a finite cost. `system_for(width)` is the fit's system matrix.
template <typename SystemFor>
double width_by_leave_one_out(double spacing, const Eigen::MatrixXd& rhs, Eigen::Index poses, SystemFor system_for) {
  double best_width = spacing;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double multiple : kWidthMultiples) {
    const double width = multiple * spacing;
    const double cost = leave_one_out_cost(system_for(width), rhs, poses);
    if (cost < best_cost) {
      best_cost = cost;
      best_width = width;
    }
  }
  return best_width;
}

// Throws selfsim::Error for a solution that is not finite.
void check_finite(const Eigen::MatrixXd& solution, const std::string& owner);

// Throws selfsim::Error naming `owner` unless centres (channels x N, N >= 1), weights
// (joints x N) and affine (joints x (channels + 1)) fit the layout and are finite: the
// state a mapping file restores.
void check_restored_state(const std::string& owner, std::size_t channels, std::size_t joints,
                          const Eigen::MatrixXd& centres, const Eigen::MatrixXd& weights,
                          const Eigen::MatrixXd& affine);

// joints += affine * [reading; 1], allocating nothing.
inline void add_affine_terms(const Eigen::MatrixXd& affine, const Eigen::Ref<const Eigen::VectorXd>& reading,
                             Eigen::Ref<Eigen::VectorXd> joints) {
  const Eigen::Index channels = reading.size();
  joints += affine.col(channels);
  for (Eigen::Index c = 0; c < channels; ++c) joints += reading[c] * affine.col(c);
}

// joints += sum_i weights.col(i) * phi(|reading - centres.col(i)|), allocating nothing.
inline void add_kernel_terms(const KernelFunction& phi, const Eigen::MatrixXd& centres, const Eigen::MatrixXd& weights,
                             const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) {
  for (Eigen::Index i = 0; i < centres.cols(); ++i) {
    const double value = phi.of_squared_distance((reading - centres.col(i)).squaredNorm());
    joints += value * weights.col(i);
  }
}

}  // namespace selfsim::mapping::detail
