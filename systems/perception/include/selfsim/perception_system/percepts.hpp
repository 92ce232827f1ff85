// The percept kinds every tree understands (each one small and testable alone):
//
//   visual, mocap, face, auditory   modality gates: 1 for data of that modality, else 0
//   modality {modality: NAME}        the same, modality named by a parameter
//   object_class {class: button}     the sensor's label equals the class: the datum's
//                                    confidence, else 0; extracts the class
//   colour {h: [340, 20], s: [0.5, 1], v: [0.3, 1], softness: 10}
//                                    HSV ranges (hue may wrap through 0); 1 inside,
//                                    falling linearly to 0 over `softness` degrees of hue
//                                    (and softness/360 of s and v) outside; extracts the
//                                    colour and, for the best colour seen, its name
//   lit {state: lit|unlit}           1 when the datum's lit flag is in that state; extracts it
//   position {min: [x,y,z], max: [x,y,z]}
//                                    1 when the datum has a position (inside the box, when
//                                    given); extracts it
//   hand {agent: human|robot}        a datum labelled "hand": extracts class, agent, position
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "selfsim/perception_system/percept.hpp"

namespace selfsim::perception_system {

class ModalityPercept final : public Percept {
 public:
  ModalityPercept(std::string name, Modality modality) : Percept(std::move(name)), modality_(modality) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;

 private:
  Modality modality_;
};

class ObjectClassPercept final : public Percept {
 public:
  ObjectClassPercept(std::string name, std::string object_class)
      : Percept(std::move(name)), class_(std::move(object_class)) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;

 private:
  std::string class_;
};

struct HsvRange {
  std::pair<double, double> h{0.0, 360.0};  // degrees; lo > hi wraps through 0 (red: [340, 20])
  std::pair<double, double> s{0.0, 1.0};
  std::pair<double, double> v{0.0, 1.0};
  double softness = 0.0;  // degrees of hue over which the match falls from 1 to 0
};

class ColourPercept final : public Percept {
 public:
  ColourPercept(std::string name, HsvRange range) : Percept(std::move(name)), range_(range) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;
  // The match of one colour against the range, without a datum.
  [[nodiscard]] double match(const Hsv& colour) const noexcept;

 private:
  HsvRange range_;
};

class LitPercept final : public Percept {
 public:
  LitPercept(std::string name, bool lit) : Percept(std::move(name)), lit_(lit) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;

 private:
  bool lit_;
};

class PositionPercept final : public Percept {
 public:
  PositionPercept(std::string name, std::optional<Eigen::AlignedBox3d> region)
      : Percept(std::move(name)), region_(std::move(region)) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;

 private:
  std::optional<Eigen::AlignedBox3d> region_;
};

class HandPercept final : public Percept {
 public:
  HandPercept(std::string name, std::string agent) : Percept(std::move(name)), agent_(std::move(agent)) {}
  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override;

 private:
  std::string agent_;
};

}  // namespace selfsim::perception_system
