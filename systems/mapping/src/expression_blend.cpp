#include "selfsim/mapping/expression_blend.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tolerance = 1e-12 * (1.0 + a.cwiseAbs().maxCoeff()) * (1.0 + b.cwiseAbs().maxCoeff());
  const auto solve_passive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
    }
    Eigen::MatrixXd sub(a.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = a.col(cols[k]);
    const Eigen::VectorXd s = sub.colPivHouseholderQr().solve(b);
    z.setZero(n);
    for (std::size_t k = 0; k < cols.size(); ++k) z[cols[k]] = s[static_cast<Eigen::Index>(k)];
  };
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    const Eigen::VectorXd gradient = a.transpose() * (b - a * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[static_cast<std::size_t>(j)] && gradient[j] > tolerance &&
          (best < 0 || gradient[j] > gradient[best])) {
        best = j;
      }
    }
    if (best < 0) break;
    passive[static_cast<std::size_t>(best)] = true;
    Eigen::VectorXd z;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      solve_passive(z);
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j) feasible = feasible && (!passive[static_cast<std::size_t>(j)] || z[j] > 0.0);
      if (feasible) break;
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) alpha = std::min(alpha, x[j] / (x[j] - z[j]));
      }
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-15) {
          passive[static_cast<std::size_t>(j)] = false;
          x[j] = 0.0;
        }
      }
    }
    x = z.cwiseMax(0.0);
  }
  return x;
}

ExpressionBlend blend_expressions(const std::vector<Expression>& expressions,
                                  const Eigen::Ref<const Eigen::VectorXd>& face) {
  if (expressions.empty()) throw Error("reading an expression needs at least one of the robot's expressions");
  const Eigen::Index joints = face.size();
  for (const auto& e : expressions) {
    if (e.joints.size() != joints) {
      throw Error("expression '" + e.name + "' has " + std::to_string(e.joints.size()) + " joints; the face has " +
                  std::to_string(joints));
    }
    if (!e.joints.allFinite()) throw Error("expression '" + e.name + "' holds a NaN or an infinity");
  }
  if (!face.allFinite()) throw Error("the face to read holds a NaN or an infinity");
  const auto k = static_cast<Eigen::Index>(expressions.size());
  // The weights' sum held at 1 by a heavily weighted row of ones (scaled to the joints).
  Eigen::MatrixXd a(joints + 1, k);
  double scale = 1e-9;
  for (Eigen::Index j = 0; j < k; ++j) {
    a.col(j).head(joints) = expressions[static_cast<std::size_t>(j)].joints;
    scale = std::max(scale, expressions[static_cast<std::size_t>(j)].joints.cwiseAbs().maxCoeff());
  }
  const double rho = 1e3 * scale;
  a.row(joints).setConstant(rho);
  Eigen::VectorXd b(joints + 1);
  b << face, rho;
  Eigen::VectorXd w = non_negative_least_squares(a, b);
  const double sum = w.sum();
  w = sum > 0 ? Eigen::VectorXd(w / sum) : Eigen::VectorXd::Constant(k, 1.0 / static_cast<double>(k));
  ExpressionBlend out;
  Eigen::VectorXd blended = Eigen::VectorXd::Zero(joints);
  for (Eigen::Index j = 0; j < k; ++j) {
    out.weights.emplace_back(expressions[static_cast<std::size_t>(j)].name, w[j]);
    blended += w[j] * expressions[static_cast<std::size_t>(j)].joints;
  }
  std::stable_sort(out.weights.begin(), out.weights.end(),
                   [](const auto& l, const auto& r) { return l.second > r.second; });
  out.rms = joints > 0 ? std::sqrt((blended - face).squaredNorm() / static_cast<double>(joints)) : 0.0;
  return out;
}

}  // namespace selfsim::mapping
