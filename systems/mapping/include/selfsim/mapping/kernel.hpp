// The radial basis functions of the learned body maps: which function of the distance
// between two suit readings, how wide, and how much ridge regularisation the fit adds.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim::mapping {

enum class KernelType { gaussian, multiquadric, inverse_multiquadric, thin_plate };

// "gaussian", "multiquadric", "inverse_multiquadric", "thin_plate".
[[nodiscard]] std::string_view kernel_name(KernelType type);
[[nodiscard]] const std::vector<std::string>& kernel_names();
// Throws selfsim::Error listing the kernels (and the nearest one) for an unknown name.
[[nodiscard]] KernelType parse_kernel_type(std::string_view name);

struct Kernel {
  KernelType type = KernelType::gaussian;
  // The distance, in reading units, at which the kernel has changed by about e. 0: from
  // the data, the mean distance from each centre to its nearest other centre.
  double width = 0.0;
  // Ridge added to the kernel matrix's diagonal, relative to its mean diagonal (absolute
  // when that is 0, as for thin_plate). 0 interpolates the babbled poses exactly.
  double regularisation = 1e-3;

  // Throws selfsim::Error naming `owner` when width or regularisation is negative or not
  // finite.
  void validate(std::string_view owner) const;
};

// phi(r) of a kernel whose width is known (positive), evaluated from squared distances
// so that the Gaussian needs no square root. With q = r / width:
//   gaussian exp(-q^2)   multiquadric sqrt(1 + q^2)   inverse_multiquadric 1 / sqrt(1 + q^2)
//   thin_plate q^2 log q (0 at q = 0)
class KernelFunction {
 public:
  KernelFunction() = default;
  explicit KernelFunction(const Kernel& kernel);  // throws selfsim::Error unless width > 0

  [[nodiscard]] double of_squared_distance(double r2) const {
    const double q2 = r2 * inverse_width2_;
    switch (type_) {
      case KernelType::gaussian:
        return std::exp(-q2);
      case KernelType::multiquadric:
        return std::sqrt(1.0 + q2);
      case KernelType::inverse_multiquadric:
        return 1.0 / std::sqrt(1.0 + q2);
      case KernelType::thin_plate:
        return q2 > 0.0 ? 0.5 * q2 * std::log(q2) : 0.0;
    }
    return 0.0;
  }

 private:
  KernelType type_ = KernelType::gaussian;
  double inverse_width2_ = 1.0;
};

// phi(r) for `kernel`; its width must be positive (throws selfsim::Error otherwise).
[[nodiscard]] double kernel_value(const Kernel& kernel, double r);

}  // namespace selfsim::mapping
