// FaceImitation: how the virtual human's face answers the robot's face, as people do
// (thesis 3.1.4-3.1.5): region by region (each eye with its brow, the mouth), each region
// after its own reaction delay, a region's movement imitated only with that region's
// probability (and now and then only the mouth of a movement), and now and then a region
// moving on its own, imitating nothing (a distraction). It learns what the robot's face
// does the way the body's imitation does: from the robot's joints as it perceives them,
// through links from a robot joint to the expression a person shows for it (a raised
// inner brow for Leo's `right_brow_inner`), each link's gain varied between people. What
// it gives is a target for the face's expression weights (FaceModel::set_weights) and the
// ground truth of what it is doing. Seeded: the same seed, the same person.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace selfsim::virtual_human {

// One robot joint the face imitates: its value (rad or m) times `gain` is the weight of
// the expression `raises` when positive, its value times -`lower_gain` the weight of
// `lowers` when negative ("": nothing shown that way; at least one of the two is named).
struct FaceImitationLink {
  std::string robot_joint;
  std::string region;  // right_eye_brow, left_eye_brow, mouth
  std::string raises;
  std::string lowers;
  double gain = 1.0;        // expression weight per joint unit (> 0)
  double lower_gain = 0.0;  // the same for negative values (0: gain)
};

struct FaceImitationOptions {
  std::vector<FaceImitationLink> links;
  std::map<std::string, double> probability;  // per region: the chance a movement of it is imitated
  double default_probability = 0.7;           // for a region `probability` leaves out
  double mouth_only = 0.2;                    // the chance the person imitates only the mouth of a movement
  double delay_min = 0.3, delay_max = 1.5;    // each region's reaction delay, drawn once per person (s)
  double gain_spread = 0.2;                   // each link's gain varies between people by this much (relative)
  double distraction_rate = 0.03;             // per second: a region moves without imitating anything
  double show_threshold = 0.1;                // expression weight: a smaller robot movement goes unseen
  double follow_hz = 1.2;                     // the face follows its target critically damped at this rate
};

struct FaceImitationEvent {
  std::string type;  // human_face_imitation_changed, human_face_distraction
  nlohmann::json payload;
};

class FaceImitation {
 public:
  // Throws selfsim::Error naming a link's unknown robot joint or expression (with the
  // nearest known name), a gain that is not positive, or a bad option.
  FaceImitation(FaceImitationOptions options, const std::vector<std::string>& robot_joints,
                const std::vector<std::string>& expressions, std::uint64_t seed);

  // An imitate step begins at t: nothing seen yet, the face at rest.
  void reset(double t);
  // The robot's joints (one per robot joint given at construction) at t, t increasing.
  void step(double t, const Eigen::VectorXd& robot);

  // Whether the face moved in the last step, and where it is: every region's expressions
  // with a weight above 0 (the rest at 0), to show at once (FaceModel::set_weights with no
  // blend). The face follows what the person means to show (the delayed robot, a
  // distraction) as a person's tracking does: critically damped, settling in about half
  // a second.
  [[nodiscard]] bool changed() const { return changed_; }
  [[nodiscard]] const std::vector<std::pair<std::string, double>>& target() const { return target_; }

  // Ground truth: the regions following the robot now (sorted), and the region moving
  // without imitating ("": none).
  [[nodiscard]] const std::vector<std::string>& imitated_regions() const { return imitated_; }
  [[nodiscard]] const std::string& distraction() const { return distraction_region_; }
  // This person's reaction delay for a region (s); 0 for a region it has no links of.
  [[nodiscard]] double delay(const std::string& region) const;
  [[nodiscard]] std::vector<std::string> regions() const;
  [[nodiscard]] std::vector<FaceImitationEvent> take_events() { return std::exchange(events_, {}); }

 private:
  struct Region {
    std::string name;
    std::vector<std::string> expressions;  // the region's expressions, each once
    std::vector<std::size_t> links;        // into options_.links
    std::vector<Eigen::Index> joints;      // each link's robot joint
    double probability = 0.7;
    double delay = 0.5;
    std::deque<std::pair<double, Eigen::VectorXd>> seen;  // the robot's region, as expression weights
    Eigen::VectorXd anchor;                               // where the robot's region last rested
    bool robot_moving = false;
    double robot_still_since = 0.0;
    double decide_at = -1.0;  // when the person acts on the robot's latest movement
    bool will_imitate = false;
    bool following = false;
    Eigen::VectorXd target;  // the person's region, as expression weights
  };
  [[nodiscard]] Eigen::VectorXd region_weights(const Region& region, const Eigen::VectorXd& robot) const;
  void watch_robot(Region& region, double t, const Eigen::VectorXd& weights);
  void maybe_distract(double t, double dt);
  void compose_target(double dt);

  FaceImitationOptions options_;
  std::mt19937_64 random_;
  std::vector<double> gains_;  // per link, this person's factor on its gains
  std::vector<Region> regions_;
  double last_t_ = 0.0;
  bool started_ = false;
  double mouth_only_decided_at_ = -1e9;
  bool mouth_only_now_ = false;
  std::string distraction_region_;
  double distraction_end_ = -1.0;
  std::vector<std::pair<std::string, double>> distraction_weights_;
  std::vector<std::pair<std::string, double>> target_;
  std::map<std::string, std::pair<double, double>> shown_;  // per expression: weight and its rate
  bool changed_ = false;
  std::vector<std::string> imitated_;
  std::vector<FaceImitationEvent> events_;
};

}  // namespace selfsim::virtual_human
