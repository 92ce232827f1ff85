// BlendedPose: one node of the pose graph that holds several example configurations and
// mixes them by parameters (thesis 1.4.4: a push anywhere on the table from a few example
// pushes). The weights are the cardinal functions of a polyharmonic radial-basis
// interpolant (phi(r) = r^3) with a linear polynomial term, over the parameters scaled to
// their ranges: the blend reproduces every example exactly, reproduces any configuration
// that varies linearly with the parameters, and the weights sum to one.
//
// Parameters outside their declared ranges are refused (check()), never extrapolated
// silently.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace selfsim::motor_system {

struct ParameterRange {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
};

struct BlendExample {
  Eigen::VectorXd parameters;     // one value per parameter, in declaration order
  Eigen::VectorXd configuration;  // a full joint configuration
};

class BlendedPose {
 public:
  // Throws MotorError (naming the pose) for no examples, an example with the wrong number
  // of parameters, two examples at the same parameters, examples that do not determine
  // the linear term (fewer than d + 1 in general position), or an empty range.
  BlendedPose(std::string name, std::vector<ParameterRange> ranges, std::vector<BlendExample> examples);

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::vector<ParameterRange>& ranges() const noexcept { return ranges_; }
  [[nodiscard]] std::size_t parameter_count() const noexcept { return ranges_.size(); }
  [[nodiscard]] const std::vector<BlendExample>& examples() const noexcept { return examples_; }

  // "" when p is within the ranges, else the sentence saying which parameter is out
  // ("push_hover: parameter x = 0.9 is outside [0.22, 0.44]").
  [[nodiscard]] std::string check(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  // The blend weight of each example at p (they sum to 1).
  [[nodiscard]] Eigen::VectorXd weights(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  // The blended configuration at p into `out` (sized to the dof). No allocation.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  void basis(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> b) const;

  std::string name_;
  std::vector<ParameterRange> ranges_;
  std::vector<BlendExample> examples_;
  Eigen::VectorXd offset_, scale_;   // normalisation of the parameters to [0, 1]
  Eigen::MatrixXd centres_;          // d x n, normalised
  Eigen::MatrixXd cardinal_;         // n x (n + d + 1): weights = cardinal_ * basis(p)
  Eigen::MatrixXd blend_;            // dof x (n + d + 1): configuration = blend_ * basis(p)
  mutable Eigen::VectorXd scratch_;  // the basis vector (not thread-safe)
};

}  // namespace selfsim::motor_system
