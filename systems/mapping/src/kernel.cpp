#include "selfsim/mapping/kernel.hpp"

#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::mapping {

const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = {"gaussian", "multiquadric", "inverse_multiquadric", "thin_plate"};
  return names;
}

std::string_view kernel_name(KernelType type) { return kernel_names()[static_cast<std::size_t>(type)]; }

KernelType parse_kernel_type(std::string_view name) {
  const auto& names = kernel_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<KernelType>(i);
  }
  std::string sentence = "unknown kernel '" + std::string(name) + "'";
  if (auto near = nearest_name(name, names)) sentence += " (did you mean '" + *near + "'?)";
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error(sentence + "; the kernels are " + list);
}

void Kernel::validate(std::string_view owner) const {
  if (!std::isfinite(width) || width < 0.0) {
    throw Error("the kernel width of " + std::string(owner) + " must be a finite number at least 0 (0: from the data)");
  }
  if (!std::isfinite(regularisation) || regularisation < 0.0) {
    throw Error("the kernel regularisation of " + std::string(owner) + " must be a finite number at least 0");
  }
}

KernelFunction::KernelFunction(const Kernel& kernel) : type_(kernel.type) {
  if (!(kernel.width > 0.0) || !std::isfinite(kernel.width)) {
    throw Error("a " + std::string(kernel_name(kernel.type)) + " kernel needs a positive width to be evaluated");
  }
  inverse_width2_ = 1.0 / (kernel.width * kernel.width);
}

double kernel_value(const Kernel& kernel, double r) { return KernelFunction(kernel).of_squared_distance(r * r); }

}  // namespace selfsim::mapping
