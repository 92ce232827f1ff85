// Reading an expression (thesis 3.1.6): the mapped face, in the robot's own face joints,
// as the blend of the robot's own expressions closest to it: non-negative weights that sum
// to 1 (least squares in joint space), so a face the robot never made reads as "mostly
// smile, a little surprise", and its largest weight names it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace selfsim::mapping {

struct Expression {
  std::string name;
  Eigen::VectorXd joints;  // the robot's face joints in this expression
};

struct ExpressionBlend {
  std::vector<std::pair<std::string, double>> weights;  // every expression, largest weight first
  double rms = 0.0;  // the blend's joint error against the face (rad or m, as the joints)

  [[nodiscard]] const std::string& strongest() const { return weights.front().first; }
};

// Throws selfsim::Error for no expressions, joint vectors of different sizes, or NaNs.
[[nodiscard]] ExpressionBlend blend_expressions(const std::vector<Expression>& expressions,
                                                const Eigen::Ref<const Eigen::VectorXd>& face);

// Non-negative least squares (Lawson and Hanson): argmin |A x - b| subject to x >= 0.
[[nodiscard]] Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

}  // namespace selfsim::mapping
