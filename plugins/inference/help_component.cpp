// infer.help (stage infer): actions in reverse (thesis chapter 5). It follows the person's
// motion chunks (`motion`, from segmenter.pause) and the matcher's decisions
// (`recognition`, from matcher.dtw or matcher.movement_axis); each recognised motion is a
// trial that inference::Inference judges against the run's repertoire in the run's
// WorldView (the Belief System's, with its history), and helps through the run's
// Executive and MotionPort, so every help motion passes the guard. Each step is an event
// (action_candidates, action_inferred, goal_evaluated, help_decided, help_retry,
// help_finished) and, with `transcript`, a line on standard output. With `pictures` it
// draws each trial (TrialPicture) into a folder when its help is decided, and with `video`
// the whole run, from the same events, the matcher's scores and the world view's history.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <string>
#include <vector>

#include "trial_picture.hpp"

#include "selfsim/inference/inference.hpp"
#include "selfsim/log.hpp"
#include "selfsim/matching/recognizer.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentable_actions/service.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class HelpComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    const selfsim::inference::InferenceOptions d;
    return {
        ParamSpec::String("motion", "human.motion", "Channel of the person's motion chunks (segmenter.pause)"),
        ParamSpec::String("recognition", "human.recognition", "Channel of the matcher's decisions (ChunkVerdict)"),
        ParamSpec::Double("settle_s", d.settle_s, "After the motion ends, the person must be still this long (s)")
            .range(0.0, 60.0),
        ParamSpec::Double("same_attempt_s", d.same_attempt_s,
                          "A chunk starting this soon after a trial's end, fitting the same action on the same "
                          "objects, continues that trial (s)")
            .range(0.0, 10.0),
        ParamSpec::Double("hold_off_s", d.hold_off_s,
                          "After achieving preconditions, the robot leaves the rest to the person this long (s)")
            .range(0.0, 600.0),
        ParamSpec::Double("retry_s", d.retry_s, "After a failed (refused) help, wait this long before retrying (s)")
            .range(0.0, 60.0),
        ParamSpec::Int("retries", d.retries, "Tries of a failed help after the first").range(0, 10),
        ParamSpec::String("acknowledge_motion", d.acknowledge_motion,
                          "The robot's movement acknowledging a success (\"\": none)"),
        ParamSpec::String("point_motion", d.point_motion,
                          "The robot's movement pointing at what it cannot reach (\"\": none)"),
        ParamSpec::Vec3("robot_base", d.robot.base, "Where the robot reaches from, in its base frame (m)"),
        ParamSpec::Double("robot_reach", d.robot.reach, "Objects farther than this from robot_base it points at (m)")
            .range(0.0, 100.0),
        ParamSpec::Bool("transcript", true, "Print each step of inference and help on standard output"),
        ParamSpec::Path("pictures", "",
                        "A folder to draw each trial into (trial_N.png) when its help is decided (\"\": none)"),
        ParamSpec::Path("video", "",
                        "A video file (.avi, Motion JPEG) of Leo's internal state over the run (\"\": none)"),
        ParamSpec::Double("video_fps", 10.0, "Frames per second of run time in the video").range(1.0, 100.0),
    };
  }

  explicit HelpComponent(const ComponentArgs& args)
      : motion_channel_(args.params.get_string("motion")),
        recognition_channel_(args.params.get_string("recognition")),
        transcript_(args.params.get_bool("transcript")),
        pictures_(args.params.get_string("pictures")),
        video_path_(args.params.get_string("video")),
        video_fps_(args.params.get_double("video_fps")) {
    options_.settle_s = args.params.get_double("settle_s");
    options_.hold_off_s = args.params.get_double("hold_off_s");
    options_.same_attempt_s = args.params.get_double("same_attempt_s");
    options_.retry_s = args.params.get_double("retry_s");
    options_.retries = static_cast<int>(args.params.get_int("retries"));
    options_.acknowledge_motion = args.params.get_string("acknowledge_motion");
    options_.point_motion = args.params.get_string("point_motion");
    options_.robot.base = args.params.get_vec3("robot_base");
    options_.robot.reach = args.params.get_double("robot_reach");
  }

  void configure(selfsim::Setup& setup) override {
    chunks_ = setup.consume<selfsim::segmentation::MotionChunk>(motion_channel_);
    verdicts_ = setup.consume<selfsim::matching::ChunkVerdict>(recognition_channel_);
    world_ = setup.require<sa::WorldView>();
    motions_ = setup.require<sa::MotionPort>();
    system_ = setup.services().get<sa::ActionSystemService>();
  }

  void start() override {
    executive_ = &system_->bind(world_.get(), motions_.get());
    world_view_ = world_.get();
    motion_port_ = motions_.get();
    inference_ =
        std::make_unique<selfsim::inference::Inference>(system_->repertoire_ptr(), system_->contexts(), options_);
    if (!pictures_.empty()) {
      std::error_code error;
      std::filesystem::create_directories(pictures_, error);
      if (error)
        throw selfsim::Error("infer.help: cannot make the pictures folder " + pictures_ + ": " + error.message());
    }
    if (!video_path_.empty()) {
      video_.open(video_path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), video_fps_,
                  cv::Size(picture_width_, picture_height_));
      if (!video_.isOpened()) throw selfsim::Error("infer.help: cannot write the video " + video_path_);
    }
  }

  void stop() override {
    if (video_.isOpened()) {
      video_.release();
      selfsim::log().info("infer.help: wrote {} frames to {}", frames_, video_path_);
    }
  }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& chunk : chunks_.events()) {
      if (started_.insert(chunk.id).second) inference_->motion_started(chunk.id, chunk.start);
      if (chunk.complete) {
        inference_->motion_ended(chunk.id, chunk.end);
        started_.erase(chunk.id);
      }
    }
    for (const auto& verdict : verdicts_.events()) {
      if (verdict.model) inference_->motion_recognized(verdict.chunk, verdict.movement, verdict.decided_at);
      if (drawing()) verdicts_by_chunk_[verdict.chunk] = verdict;
    }
    (void)system_->tick(tick.index());  // the executive runs once per tick, whoever asks first
    for (auto& event : inference_->tick(tick.t(), *world_view_, *executive_, *motion_port_)) {
      if (!event.sentence.empty()) {
        if (transcript_) std::printf("[%8.2f s] %s\n", tick.t(), event.sentence.c_str());
        event.payload["say"] = event.sentence;
      }
      if (drawing()) follow(event, tick.t());
      tick.emit(event.type, std::move(event.payload));
    }
    if (transcript_) std::fflush(stdout);
    if (video_.isOpened() && tick.t() + 1e-9 >= next_frame_t_) {
      next_frame_t_ = tick.t() + 1.0 / video_fps_;
      selfsim::inference_plugin::TrialScene scene = current_;
      scene.t = tick.t();
      fill_world(scene, tick.t());
      video_.write(picture_.draw(scene));
      ++frames_;
    }
  }

 private:
  std::string motion_channel_, recognition_channel_;
  bool transcript_ = true;
  [[nodiscard]] bool drawing() const { return !pictures_.empty() || video_.isOpened(); }

  // The scene of a trial, built from its events as they come.
  void follow(const selfsim::inference::InferenceEvent& event, double t) {
    const auto& p = event.payload;
    if (!p.contains("trial") || p["trial"].is_null()) return;  // a motion no action fitted
    const auto trial = p["trial"].get<std::uint64_t>();
    auto& scene = scenes_[trial];
    scene.trial = trial;
    if (event.type == "action_candidates") {
      scene.chunk = p["chunk"].get<std::uint64_t>();
      scene.motion = p["motion"].get<std::string>();
      scene.chunk_end = p["at"].get<double>();
      scene.candidates.clear();
      for (const auto& c : p["candidates"]) {
        std::string parameters;
        for (const auto& [k, v] : c["parameters"].items()) {
          parameters += (parameters.empty() ? "" : ", ") + k + "=" + v.get<std::string>();
        }
        scene.candidates.push_back({c["segment"].get<std::string>(), parameters, c["fit"].get<double>()});
      }
      if (auto it = verdicts_by_chunk_.find(scene.chunk); it != verdicts_by_chunk_.end()) {
        scene.chunk_start = it->second.start;
        scene.votes = it->second.votes;
        scene.observations = it->second.observations;
        scene.scores = it->second.scores;
        std::sort(scene.scores.begin(), scene.scores.end(),
                  [](const auto& a, const auto& b) { return a.second < b.second; });
      }
    } else if (event.type == "action_inferred") {
      scene.segment = p["segment"].get<std::string>();
      scene.parameters.clear();
      for (const auto& [k, v] : p["parameters"].items()) {
        scene.parameters += (scene.parameters.empty() ? "" : ", ") + k + "=" + v.get<std::string>();
      }
    } else if (event.type == "goal_evaluated") {
      scene.goal = p["goal"].get<std::string>();
      scene.goal_met = p["met"].get<bool>();
      scene.unmet = p["unmet"].get<std::vector<std::string>>();
    } else if (event.type == "help_decided") {
      scene.strategy = p["strategy"].get<std::string>();
      scene.reason = p["reason"].get<std::string>();
      if (!pictures_.empty()) {
        selfsim::inference_plugin::TrialScene drawn = scene;
        drawn.t = t;
        fill_world(drawn, t);
        const std::string file = pictures_ + "/trial_" + std::to_string(trial) + ".png";
        if (!cv::imwrite(file, picture_.draw(drawn))) {
          selfsim::log().warn("infer.help: could not write the picture {}", file);
        }
      }
    }
    current_ = scene;
  }

  // What the robot believes now, and the person's hand over the scene's chunk.
  void fill_world(selfsim::inference_plugin::TrialScene& scene, double t) const {
    scene.robot_base = options_.robot.base;
    scene.robot_reach = options_.robot.reach;
    scene.objects.clear();
    world_view_->visit([&](const sa::WorldObject& o) {
      selfsim::inference_plugin::TrialScene::Object object;
      object.id = o.id;
      object.object_class = o.object_class;
      if (const auto* c = o.property("color"); c != nullptr && std::holds_alternative<std::string>(*c)) {
        object.colour = std::get<std::string>(*c);
      }
      object.position = o.position;
      object.lit = o.flag("lit");
      object.locked = o.flag("locked");
      if (auto locks = o.relation("locks")) object.locks = locks->id;
      scene.objects.push_back(std::move(object));
    });
    const auto human = world_view_->agent(sa::Agent::Human);
    scene.human_hand = human ? std::optional<Eigen::Vector3d>(human->hand) : std::nullopt;
    const auto robot = world_view_->agent(sa::Agent::Robot);
    scene.robot_hand = robot ? std::optional<Eigen::Vector3d>(robot->hand) : std::nullopt;
    scene.hand_path.clear();
    scene.movement_axis.reset();
    if (scene.chunk == 0 || scene.chunk_end <= scene.chunk_start) return;
    for (double at = scene.chunk_start; at <= std::min(scene.chunk_end, t) + 1e-9; at += 0.05) {
      auto then = world_view_->at(at);
      if (auto h = then ? then->agent(sa::Agent::Human) : std::nullopt) scene.hand_path.push_back(h->hand);
    }
    // The Movement Axis of the path: its two samples furthest apart (thesis 3.2.5).
    double longest = 0.0;
    for (std::size_t i = 0; i < scene.hand_path.size(); ++i) {
      for (std::size_t j = i + 1; j < scene.hand_path.size(); ++j) {
        const double d = (scene.hand_path[i] - scene.hand_path[j]).norm();
        if (d > longest) {
          longest = d;
          scene.movement_axis = std::make_pair(scene.hand_path[i], scene.hand_path[j]);
        }
      }
    }
  }

  selfsim::inference::InferenceOptions options_;
  std::string pictures_, video_path_;
  double video_fps_ = 10.0;
  static constexpr int picture_width_ = 1280, picture_height_ = 720;
  selfsim::inference_plugin::TrialPicture picture_{picture_width_, picture_height_};
  cv::VideoWriter video_;
  double next_frame_t_ = 0.0;
  std::uint64_t frames_ = 0;
  std::map<std::uint64_t, selfsim::matching::ChunkVerdict> verdicts_by_chunk_;
  std::map<std::uint64_t, selfsim::inference_plugin::TrialScene> scenes_;
  selfsim::inference_plugin::TrialScene current_;
  selfsim::Subscriber<selfsim::segmentation::MotionChunk> chunks_;
  selfsim::Subscriber<selfsim::matching::ChunkVerdict> verdicts_;
  selfsim::Required<sa::WorldView> world_;
  selfsim::Required<sa::MotionPort> motions_;
  std::shared_ptr<sa::ActionSystemService> system_;
  std::shared_ptr<const sa::WorldView> world_view_;
  std::shared_ptr<sa::MotionPort> motion_port_;
  sa::Executive* executive_ = nullptr;
  std::unique_ptr<selfsim::inference::Inference> inference_;
  std::set<std::uint64_t> started_;
};

}  // namespace

SELFSIM_PLUGIN(inference, "0.1.0") {
  registrar.add<HelpComponent>(
      "infer.help",
      "Actions in reverse: a recognised motion's candidate actions, its goal judged in a simulation context, and help");
}
