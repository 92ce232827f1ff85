// TaskKnowledge: what the robot is told about a task's objects, written in a YAML file
// (configs/task/buttons.yaml): per colour that vision perceives (BeliefState::colour_name),
// the class to give the object and which other colour it locks. Vision labels every
// button "button"; the task knowledge says the red one is the lock of the blue one.
//
//   description: text                 (optional)
//   objects:
//     red:   {class: lock, locks: blue}
//     blue:  {class: button}          (or {class: button, locked_by: red}: either side is enough)
//     green: {class: button}
//     yellow: {class: door, name: door,
//              slides: {closed_at: [0.25, -0.26, 0.08], toward: [0, 1, 0], open_after: 0.06}}
//
// name is what the robot calls the object (default: its colour), also the name the guard
// and the virtual world use. slides: a sliding door, told where its panel's top face is when
// closed, the way it slides open and how far it must have slid to be open; the world view
// then says open when the believed door has slid that far from closed_at along toward.
//
// Colours and classes are names of letters, digits and underscores. A lock locks one
// object and an object has at most one lock; both ends of a relation must be listed.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim::belief_system {

// A sliding door's declared geometry (see the header comment).
struct SlidingKnowledge {
  Eigen::Vector3d closed_at = Eigen::Vector3d::Zero();  // the panel's top-face centre when closed (base frame)
  Eigen::Vector3d toward = Eigen::Vector3d::UnitY();    // unit, horizontal: the way it opens
  double open_after = 0.0;                              // m

  // How far a door believed at `position` has slid open (negative: past closed).
  [[nodiscard]] double slid(const Eigen::Vector3d& position) const { return (position - closed_at).dot(toward); }
};

struct ObjectKnowledge {
  std::string colour;                      // what vision perceives: "red"
  std::string object_class;                // the class to give the object: "lock"
  std::string locks;                       // the colour of the object it locks ("": none)
  std::string locked_by;                   // the colour of its lock ("": none); the inverse of locks
  std::string name;                        // what the robot calls it: the colour unless the file names it
  std::optional<SlidingKnowledge> slides;  // a sliding door
};

struct TaskKnowledge {
  std::string source;                    // the file it was read from
  std::string description;               // its description ("" if none)
  std::vector<ObjectKnowledge> objects;  // ascending colour; locks and locked_by filled on both ends

  // The knowledge of the object of this colour, or nullptr.
  [[nodiscard]] const ObjectKnowledge* find(std::string_view colour) const;
};

// Reads a task knowledge file; every problem at its file:line:column (selfsim::InputError):
// unknown keys (with the nearest known one), a missing class, a relation to a colour not
// listed (with the nearest listed one) or to itself, a lock of two objects, an object with
// two locks.
[[nodiscard]] TaskKnowledge load_task_knowledge(const std::filesystem::path& file);
[[nodiscard]] TaskKnowledge parse_task_knowledge(const std::string& yaml, const std::string& source_name);

}  // namespace selfsim::belief_system
