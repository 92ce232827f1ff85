// A percept collection as a sensor would post it, for the Belief System's tests.
#pragma once

#include <Eigen/Core>
#include <string>

#include "selfsim/perception_system/percept_datum.hpp"

namespace selfsim::belief_system::testing {

inline perception_system::PerceptCollection seen(double t, const std::string& cls, Eigen::Vector3d p,
                                                 std::string sensor = "camera") {
  perception_system::PerceptCollection c;
  c.sensor = std::move(sensor);
  c.t = t;
  c.object_class = cls;
  c.position = p;
  c.evaluations = {{"visual", 1.0}, {cls, 1.0}};
  return c;
}

}  // namespace selfsim::belief_system::testing
