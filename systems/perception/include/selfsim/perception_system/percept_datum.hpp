// The sensor-neutral data of the Perception System (thesis 1.4.1). A sensor posts one
// PerceptDatum per thing it saw this tick (as events on its channel, "percepts" by
// default); the percept tree turns each valid datum into one PerceptCollection (the
// evaluations of every percept that saw it, plus the values they extracted), which the
// Belief System merges into beliefs. Plain value types, shared by every plugin.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim::perception_system {

enum class Modality { Visual, Mocap, Face, Auditory, Other };

// "visual", "mocap", "face", "auditory", "other".
[[nodiscard]] const char* to_string(Modality modality) noexcept;
[[nodiscard]] std::optional<Modality> modality_from_string(std::string_view name) noexcept;

// A colour: hue in degrees [0, 360), saturation and value in [0, 1].
struct Hsv {
  double h = 0.0;
  double s = 0.0;
  double v = 0.0;
  friend bool operator==(const Hsv&, const Hsv&) = default;
};

// One reading of one thing by one sensor. Fields a sensor does not measure stay empty.
struct PerceptDatum {
  Modality modality = Modality::Visual;
  std::string sensor;                       // the producing component's name
  double t = 0.0;                           // seconds of the run's clock when it was sensed
  std::optional<Eigen::Vector3d> position;  // metres, world frame
  std::optional<Hsv> colour;
  std::optional<bool> lit;
  std::string object_class;                           // the sensor's label, e.g. "button"; empty when unknown
  std::string id_hint;                                // a sensor-side track id, e.g. "button_1"; empty when none
  double confidence = 1.0;                            // [0, 1]
  std::map<std::string, double, std::less<>> values;  // anything else, by name
};

// What one percept said about one datum.
struct PerceptEvaluation {
  std::string percept;  // the node's name in the tree
  double match = 0.0;   // [0, 1]
};

// The evaluations of one datum (thesis: "these evaluations are collected into one
// structure"), with the values percepts extracted from it.
struct PerceptCollection {
  std::string sensor;
  Modality modality = Modality::Visual;
  double t = 0.0;
  std::vector<PerceptEvaluation> evaluations;  // in tree order, each percept that saw the datum

  // Extracted values (set by the percepts that matched).
  std::optional<Eigen::Vector3d> position;
  std::string object_class;  // set by a class or hand percept
  std::optional<Hsv> colour;
  std::string colour_name;  // the name of the best-matching colour percept
  double colour_match = 0.0;
  std::optional<bool> lit;
  std::string agent;  // set by a hand percept: "human" or "robot"
  std::string id_hint;
  double confidence = 1.0;
  std::map<std::string, double, std::less<>> values;

  // The match of the named percept, or 0 if it did not see the datum.
  [[nodiscard]] double match(std::string_view percept) const noexcept;
  // The best match of any percept in the collection (0 when empty).
  [[nodiscard]] double best_match() const noexcept;
};

// Counters of the percept tree, published with each tick (channel COLLECTIONS.stats).
struct PerceptionStats {
  std::uint64_t accepted = 0;  // data pushed through the tree
  std::uint64_t dropped = 0;   // data refused (NaN/Inf or out of range), never passed on
  std::map<std::string, std::uint64_t, std::less<>> dropped_by_reason;  // "position not finite": 3
  std::map<std::string, std::uint64_t, std::less<>> dropped_by_sensor;
  std::vector<std::string> stale_sensors;  // sorted
};

}  // namespace selfsim::perception_system
