// HumanTruth: what the virtual human is really doing, from its script: which motion,
// on which object, when it started and is planned to end, whether a press slipped. The
// virtual human publishes it on its truth channel (`human.truth` by default) for tests
// and benchmarks that score the robot's recognition. The robot's own systems must never
// read it: they see the person only through the suit, the face tracker and the cameras.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace selfsim::world {

struct HumanTruth {
  double t = 0.0;
  std::string source;
  std::string motion = "rest";  // rest, press, press_air, wave, point, pause, face, imitate
  std::string object;           // press, point: the button's id
  int step = -1;                // the scenario's step (0-based); -1 before the first step
  int repetition = 0;           // which pass through the scenario
  bool moving = false;          // inside the motion itself, not the pauses around it
  double motion_start = 0.0;    // when the motion starts and is planned to end (s)
  double motion_end = 0.0;
  bool slipped = false;                            // press: the hand slid off instead of pushing the cap down
  bool contact = false;                            // press: the hand is at the object (end of the descent to the lift)
  std::string expression;                          // face: the expression shown
  std::vector<std::string> imitated_zones;         // imitate: the zones the person follows now
  bool distraction = false;                        // imitate: a movement that imitates nothing
  std::vector<std::string> imitated_face_regions;  // imitate: the face regions following the robot's face now
  std::string face_distraction;                    // imitate: the face region moving on its own ("": none)
  bool finished = false;                           // the scenario is over
  Eigen::Vector3d hand = Eigen::Vector3d::Zero();  // the palm's centre (base frame, m)
};

}  // namespace selfsim::world
