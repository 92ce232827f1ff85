// `selfsim recognize FILE.bvh`: which of the robot's own movements a motion-capture file's
// person performs, chunk by chunk, as a run's segmenter.pause and matcher would say: the
// file is seen in the robot's body (BvhBody: retargeted, or through learned body maps),
// its hands and head cut at pauses, each chunk matched against the robot's movements from
// its pose graph. One line per chunk (`--json`: one object per line).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "bvh_body.hpp"
#include "commands.hpp"
#include "selfsim/matching/recognizer.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {

namespace {

nlohmann::json parameters_json(const motor_system::PoseParameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : p) j[k] = v;
  return j;
}

std::string parameters_text(const motor_system::PoseParameters& p) {
  std::string s;
  for (const auto& [k, v] : p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s=%.3f", s.empty() ? "" : " ", k.c_str(), v);
    s += buf;
  }
  return s.empty() ? s : " (" + s + ")";
}

}  // namespace

void add_recognize_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "recognize", "Say, chunk by chunk, which of the robot's own movements a BVH file's person performs");
  struct Options {
    std::string bvh, robot = "configs/robots/leo/leo.urdf", graph = "configs/robots/leo/posegraph.yaml",
                     matcher = "dtw";
    BvhBodyOptions body;
    double speed = 0.8;
    bool json = false, scores = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->bvh, "The BVH file")->required();
  cmd->add_option("--matcher", o->matcher, "dtw or movement_axis (the thesis's)")->capture_default_str();
  cmd->add_flag("--json", o->json,
                "One JSON object per chunk: start, end, movement (null: none), parameters, votes, margin, decided_at");
  cmd->add_flag("--scores", o->scores,
                "Also print each movement's score at the end of each chunk (m, lower is closer)");
  cmd->add_option("--robot", o->robot, "The robot's URDF")->capture_default_str();
  cmd->add_option("--graph", o->graph, "The robot's pose graph (its own movements)")->capture_default_str();
  cmd->add_option("--speed", o->speed, "The fraction of the velocity limits the robot's movements use")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1.0));
  add_bvh_body_options(*cmd, o->body);
  cmd->callback([o] {
    try {
      const mocap::BvhClip clip = mocap::BvhClip::load(o->bvh);
      const auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::load(o->robot));
      const auto graph = motor_system::PoseGraph::load(o->graph, *model);
      BvhBody body(clip, model, o->body);
      matching::OwnMovementOptions own;
      own.speed = o->speed;
      const segmentation::PauseOptions segmenter;
      own.segmenter = segmenter;
      auto movements = std::make_shared<const matching::OwnMovements>(matching::OwnMovements::build(graph, model, own));
      auto matcher = matching::make_matcher(o->matcher, movements, matching::MatcherOptions{});

      std::vector<segmentation::EffectorSample> samples;
      samples.reserve(clip.frame_count());
      mapping::OtherJointState joints;
      mapping::OtherEffectors effectors;
      for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        if (!body.frame(f, joints, effectors)) continue;
        segmentation::EffectorSample s;
        s.time = joints.time;
        s.points = {effectors.right_hand, effectors.left_hand, effectors.head};
        samples.push_back(s);
      }
      const auto verdicts = matching::recognize(samples, segmenter, *matcher);
      std::size_t recognised = 0;
      for (const auto& v : verdicts) {
        if (v.model) ++recognised;
        if (o->json) {
          nlohmann::json j{{"start", v.start},
                           {"end", v.end},
                           {"movement", v.model ? nlohmann::json(v.movement) : nlohmann::json(nullptr)},
                           {"parameters", parameters_json(v.parameters)},
                           {"votes", v.votes},
                           {"observations", v.observations},
                           {"margin", v.margin},
                           {"decided_at", v.decided_at},
                           {"fraction_seen", v.fraction_seen},
                           {"final", v.final_model ? nlohmann::json(v.final_movement) : nlohmann::json(nullptr)}};
          std::cout << j.dump() << "\n";
          continue;
        }
        char line[256];
        std::snprintf(line, sizeof line,
                      "%7.2f - %7.2f s  %-10s votes %4zu/%-4zu margin %.2f  decided at %.2f s (%3.0f%% seen)", v.start,
                      v.end, v.model ? v.movement.c_str() : "none", v.votes, v.observations, v.margin, v.decided_at,
                      100.0 * v.fraction_seen);
        std::cout << line << parameters_text(v.parameters);
        if (v.final_movement != v.movement) {
          std::cout << "  [whole chunk: " << (v.final_model ? v.final_movement : std::string("none")) << "]";
        }
        std::cout << "\n";
        if (o->scores) {
          std::cout << "     ";
          for (const auto& [name, score] : v.scores) {
            char s[64];
            std::snprintf(s, sizeof s, " %s %.3f", name.c_str(), score);
            std::cout << s;
          }
          std::cout << "\n";
        }
      }
      if (!o->json) {
        std::cout << o->bvh << ": " << verdicts.size() << " chunks, " << recognised << " recognised as "
                  << model->name() << "'s own movements by " << o->matcher << ", the file seen by " << body.describe()
                  << "\n";
      }
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
