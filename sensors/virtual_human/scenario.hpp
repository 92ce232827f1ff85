// A scenario: what the virtual human does, step by step, read from a YAML file under
// configs/scenarios/. Every step keeps where it was written, so a step naming an object
// the world does not have, or an expression the face does not know, is refused at its
// file:line:column. The format is documented in configs/scenarios/README.md.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::virtual_human {

enum class StepKind { Press, PressAir, Slide, Wave, Point, Pause, Face, Imitate };
[[nodiscard]] const char* to_string(StepKind kind);

struct ScenarioStep {
  StepKind kind = StepKind::Pause;
  std::string object;                               // press, point: the button's id; slide: the door's
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // press_air: where the fingers push (base frame, m)
  double slip = 0.0;               // press: the hand slides off the cap by this much (m) instead of pushing it down;
                                   // slide: the hand rides up over the panel after pushing it this far (m)
  double hold = 0.0;               // press, point, slide: how long the hand stays (s); 0 picks a natural time
  double distance = 0.10;          // slide: how far the hand pushes the door's panel (m)
  int cycles = 3;                  // wave
  double seconds = 1.0;            // pause, face, imitate
  std::string expression;          // face
  double intensity = 1.0;          // face, in [0, 1]
  double delay = 0.4;              // imitate: the person's reaction time (s)
  double distraction_rate = 0.05;  // imitate: movements that imitate nothing, per second
  SourceLocation where;
};

struct Scenario {
  std::string file;
  std::string description;
  std::filesystem::path world;  // the world file the scenario is written for ("" if it names none)
  std::vector<ScenarioStep> steps;
  int repeat = 1;

  // Throws InputError listing every problem with its file:line:column.
  [[nodiscard]] static Scenario load(const std::filesystem::path& file);
  [[nodiscard]] static Scenario parse(const std::string& text, const std::string& source,
                                      const std::filesystem::path& folder);

  [[nodiscard]] bool needs_robot() const;  // it has an imitate step
  // Refuses (InputError, every problem at its step) objects the world does not have and
  // expressions the face does not know, naming the nearest known name.
  void check_names(const std::vector<std::string>& objects, const std::vector<std::string>& expressions) const;
};

}  // namespace selfsim::virtual_human
