#include "selfsim/mapping/zone_mapper.hpp"

#include <algorithm>

#include "selfsim/mapping/linear_mapper.hpp"
#include "selfsim/mapping/rbf_mapper.hpp"
#include "selfsim/mapping/rbf_residual_mapper.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::mapping {

namespace {

// Readings this close are one pose: a kernel matrix with two equal rows is singular.
constexpr double kSamePose = 1e-9;

}  // namespace

ZoneMapper::~ZoneMapper() = default;

std::string ZoneMapper::describe(const ZoneLayout& layout) const {
  return "mapper." + std::string(kind()) + " for zone '" + layout.zone + "'";
}

void ZoneMapper::set_trained(ZoneLayout layout, Kernel kernel, std::size_t samples) {
  layout_ = std::move(layout);
  kernel_ = kernel;
  samples_ = samples;
  trained_ = true;
}

FitReport ZoneMapper::fit(const ZoneLayout& layout, const std::vector<TrainingSample>& samples, const Kernel& kernel) {
  layout.validate();
  kernel.validate(describe(layout));
  const auto channels = static_cast<Eigen::Index>(layout.channels.size());
  const auto joints = static_cast<Eigen::Index>(layout.joints.size());

  FitReport report;
  std::vector<std::size_t> finite;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TrainingSample& s = samples[i];
    if (s.reading.size() != channels || s.joints.size() != joints) {
      throw Error("babbled pose " + std::to_string(i) + " of zone '" + layout.zone + "' has " +
                  std::to_string(s.reading.size()) + " readings and " + std::to_string(s.joints.size()) +
                  " joint angles; the zone has " + std::to_string(channels) + " channels and " +
                  std::to_string(joints) + " joints");
    }
    if (s.reading.allFinite() && s.joints.allFinite()) {
      finite.push_back(i);
    } else {
      ++report.dropped_non_finite;
    }
  }

  std::vector<std::vector<std::size_t>> groups;  // samples with one reading, the first naming it
  for (std::size_t i : finite) {
    auto same = std::find_if(groups.begin(), groups.end(), [&](const std::vector<std::size_t>& g) {
      return (samples[g.front()].reading - samples[i].reading).norm() < kSamePose;
    });
    if (same != groups.end()) {
      same->push_back(i);
      ++report.merged_duplicates;
    } else {
      groups.push_back({i});
    }
  }

  const std::size_t needed = min_poses(layout);
  if (groups.size() < needed) {
    std::string why = std::to_string(report.dropped_non_finite) + " dropped as non-finite";
    if (report.merged_duplicates > 0) why += ", " + std::to_string(report.merged_duplicates) + " merged as duplicates";
    throw Error(describe(layout) + " needs at least " + std::to_string(needed) +
                (needed == 1 ? " babbled pose, got " : " babbled poses, got ") + std::to_string(groups.size()) + " (" +
                why + ")");
  }

  Poses poses;
  poses.readings.resize(channels, static_cast<Eigen::Index>(groups.size()));
  poses.joints.setZero(joints, static_cast<Eigen::Index>(groups.size()));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto col = static_cast<Eigen::Index>(g);
    poses.readings.col(col) = samples[groups[g].front()].reading;
    for (std::size_t i : groups[g]) poses.joints.col(col) += samples[i].joints;
    poses.joints.col(col) /= static_cast<double>(groups[g].size());
  }

  report.used = groups.size();
  report.width_used = do_fit(layout, poses, kernel);
  Kernel used = kernel;
  if (report.width_used > 0.0) used.width = report.width_used;
  set_trained(layout, used, report.used);
  return report;
}

void ZoneMapper::map_checked(const Eigen::Ref<const Eigen::VectorXd>& reading,
                             Eigen::Ref<Eigen::VectorXd> joints) const {
  if (!trained_) throw Error("mapper." + std::string(kind()) + " is not trained: fit it or load a mapping file");
  if (reading.size() != static_cast<Eigen::Index>(layout_.channels.size()) ||
      joints.size() != static_cast<Eigen::Index>(layout_.joints.size())) {
    throw Error(describe(layout_) + " maps " + std::to_string(layout_.channels.size()) + " readings onto " +
                std::to_string(layout_.joints.size()) + " joints, not " + std::to_string(reading.size()) + " onto " +
                std::to_string(joints.size()));
  }
  map(reading, joints);
}

const std::vector<std::string>& mapper_kinds() {
  static const std::vector<std::string> kinds = {"linear", "rbf", "rbf_residual"};
  return kinds;
}

std::unique_ptr<ZoneMapper> make_mapper(std::string_view kind) {
  if (kind == "linear") return std::make_unique<LinearMapper>();
  if (kind == "rbf") return std::make_unique<RbfMapper>();
  if (kind == "rbf_residual") return std::make_unique<RbfResidualMapper>();
  std::string sentence = "unknown mapper kind '" + std::string(kind) + "'";
  if (auto near = nearest_name(kind, mapper_kinds())) sentence += " (did you mean '" + *near + "'?)";
  throw Error(sentence + "; the kinds are linear, rbf, rbf_residual");
}

}  // namespace selfsim::mapping
