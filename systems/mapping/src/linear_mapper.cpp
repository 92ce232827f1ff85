#include "selfsim/mapping/linear_mapper.hpp"

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

double LinearMapper::do_fit(const ZoneLayout& layout, const Poses& poses, const Kernel&) {
  const DefaultMapping defaults(layout);
  const Eigen::Index joints = defaults.joints();
  const Eigen::Index n = poses.readings.cols();
  std::vector<Eigen::Index> channel(static_cast<std::size_t>(joints));
  Eigen::VectorXd slopes(joints), intercepts(joints);
  for (Eigen::Index j = 0; j < joints; ++j) {
    const Eigen::Index c = defaults.channel_of(j);
    const auto x = poses.readings.row(c);
    const auto y = poses.joints.row(j);
    const double x_mean = x.mean();
    if (x.maxCoeff() - x.minCoeff() < 1e-9 * (1.0 + std::abs(x_mean))) {
      throw Error("zone '" + layout.zone + "': all " + std::to_string(n) + " babbled poses read channel '" +
                  layout.channels[static_cast<std::size_t>(c)] + "' the same, so joint '" +
                  layout.joints[static_cast<std::size_t>(j)] + "' cannot be fitted; babble poses that move it");
    }
    const double y_mean = y.mean();
    const auto dx = x.array() - x_mean;
    slopes[j] = (dx * (y.array() - y_mean)).sum() / dx.square().sum();
    intercepts[j] = y_mean - slopes[j] * x_mean;
    channel[static_cast<std::size_t>(j)] = c;
  }
  if (!slopes.allFinite() || !intercepts.allFinite()) {
    throw Error("the fit of " + describe(layout) + " gave numbers that are not finite");
  }
  channel_ = std::move(channel);
  slopes_ = std::move(slopes);
  intercepts_ = std::move(intercepts);
  return 0.0;
}

void LinearMapper::do_map(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const {
  for (Eigen::Index j = 0; j < slopes_.size(); ++j) {
    joints[j] = slopes_[j] * reading[channel_[static_cast<std::size_t>(j)]] + intercepts_[j];
  }
}

void LinearMapper::restore(const ZoneLayout& layout, const Kernel& kernel, const Eigen::VectorXd& slopes,
                           const Eigen::VectorXd& intercepts, std::size_t samples) {
  layout.validate();
  kernel.validate(describe(layout));
  const DefaultMapping defaults(layout);
  if (slopes.size() != defaults.joints() || intercepts.size() != defaults.joints()) {
    throw Error(describe(layout) + " needs one slope and one intercept per joint (" +
                std::to_string(defaults.joints()) + ")");
  }
  if (!slopes.allFinite() || !intercepts.allFinite()) {
    throw Error(describe(layout) + " was given slopes or intercepts that are not finite");
  }
  std::vector<Eigen::Index> channel;
  for (Eigen::Index j = 0; j < defaults.joints(); ++j) channel.push_back(defaults.channel_of(j));
  channel_ = std::move(channel);
  slopes_ = slopes;
  intercepts_ = intercepts;
  set_trained(layout, kernel, samples);
}

}  // namespace selfsim::mapping
