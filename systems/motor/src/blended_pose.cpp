#include "selfsim/motor_system/blended_pose.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "selfsim/motor_system/error.hpp"

namespace selfsim::motor_system {

BlendedPose::BlendedPose(std::string name, std::vector<ParameterRange> ranges, std::vector<BlendExample> examples)
    : name_(std::move(name)), ranges_(std::move(ranges)), examples_(std::move(examples)) {
  const auto d = static_cast<Eigen::Index>(ranges_.size());
  const auto n = static_cast<Eigen::Index>(examples_.size());
  if (d == 0) throw MotorError("blended pose '" + name_ + "' declares no parameters");
  if (n == 0) throw MotorError("blended pose '" + name_ + "' has no examples");
  offset_.resize(d);
  scale_.resize(d);
  for (Eigen::Index k = 0; k < d; ++k) {
    const auto& r = ranges_[static_cast<std::size_t>(k)];
    if (!(r.upper > r.lower)) {
      throw MotorError("blended pose '" + name_ + "': the range of parameter '" + r.name + "' is empty");
    }
    offset_[k] = r.lower;
    scale_[k] = 1.0 / (r.upper - r.lower);
  }
  const Eigen::Index dof = examples_.front().configuration.size();
  centres_.resize(d, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& e = examples_[static_cast<std::size_t>(i)];
    if (e.parameters.size() != d) {
      throw MotorError("blended pose '" + name_ + "': example " + std::to_string(i + 1) + " gives " +
                       std::to_string(e.parameters.size()) + " parameter values, the pose has " + std::to_string(d));
    }
    if (e.configuration.size() != dof) {
      throw MotorError("blended pose '" + name_ + "': example " + std::to_string(i + 1) + " has the wrong size");
    }
    centres_.col(i) = (e.parameters - offset_).cwiseProduct(scale_);
    for (Eigen::Index j = 0; j < i; ++j) {
      if ((centres_.col(i) - centres_.col(j)).norm() < 1e-9) {
        throw MotorError("blended pose '" + name_ + "': examples " + std::to_string(j + 1) + " and " +
                         std::to_string(i + 1) + " are at the same parameters");
      }
    }
  }
  if (n < d + 1) {
    throw MotorError("blended pose '" + name_ + "' has " + std::to_string(n) + " examples; " + std::to_string(d) +
                     " parameters need at least " + std::to_string(d + 1));
  }
  // The interpolation system [Phi P; P^T 0] [w; c] = [f; 0].
  const Eigen::Index m = n + d + 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = std::pow((centres_.col(i) - centres_.col(j)).norm(), 3);
    for (Eigen::Index k = 0; k < d; ++k) a(i, n + k) = a(n + k, i) = centres_(k, i);
    a(i, n + d) = a(n + d, i) = 1.0;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (lu.rank() < m) {
    throw MotorError("blended pose '" + name_ +
                     "': the examples' parameters lie on a line or plane of lower "
                     "dimension than the parameters, so they cannot blend over all of them");
  }
  // weights(p) = first n rows of A^-1 applied to [phi(p); p; 1] (A is symmetric).
  const Eigen::MatrixXd inverse = lu.inverse();
  cardinal_ = inverse.topRows(n);
  Eigen::MatrixXd q(dof, n);
  for (Eigen::Index i = 0; i < n; ++i) q.col(i) = examples_[static_cast<std::size_t>(i)].configuration;
  blend_ = q * cardinal_;
  scratch_.resize(m);
}

std::string BlendedPose::check(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  if (p.size() != static_cast<Eigen::Index>(ranges_.size())) {
    return name_ + ": " + std::to_string(p.size()) + " parameter values given, it takes " +
           std::to_string(ranges_.size());
  }
  for (std::size_t k = 0; k < ranges_.size(); ++k) {
    const double v = p[static_cast<Eigen::Index>(k)];
    const auto& r = ranges_[k];
    if (!std::isfinite(v) || v < r.lower || v > r.upper) {
      std::ostringstream out;
      out << name_ << ": parameter " << r.name << " = " << v << " is outside [" << r.lower << ", " << r.upper << "]";
      return out.str();
    }
  }
  return {};
}

void BlendedPose::basis(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> b) const {
  const Eigen::Index n = centres_.cols();
  const Eigen::Index d = centres_.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (Eigen::Index k = 0; k < d; ++k) {
      const double diff = (p[k] - offset_[k]) * scale_[k] - centres_(k, i);
      r2 += diff * diff;
    }
    const double r = std::sqrt(r2);
    b[i] = r2 * r;
  }
  for (Eigen::Index k = 0; k < d; ++k) b[n + k] = (p[k] - offset_[k]) * scale_[k];
  b[n + d] = 1.0;
}

Eigen::VectorXd BlendedPose::weights(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  basis(p, scratch_);
  return cardinal_ * scratch_;
}

void BlendedPose::evaluate(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> out) const {
  basis(p, scratch_);
  out.noalias() = blend_ * scratch_;
}

}  // namespace selfsim::motor_system
