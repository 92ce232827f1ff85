// sensor.virtual_camera: renders the virtual world (world.virtual) from a calibrated
// overhead camera into a CameraFrame every rate_divisor-th tick, the robot's links
// included, with seeded pixel noise and an optional occluding rectangle, for
// percept.vision. In ground-truth mode it skips rendering and posts the PerceptDatum
// events the vision chain would give (a button under the robot's arm is not seen), for speed.
#include <opencv2/core.hpp>

#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/vision/overhead_renderer.hpp"
#include "selfsim/vision/vision_chain.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

namespace ps = selfsim::perception_system;
namespace vision = selfsim::vision;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

std::optional<cv::Rect> occlusion_from(const nlohmann::json& j, const std::string& component) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_array() || j.size() != 4 ||
      !std::all_of(j.begin(), j.end(), [](const auto& x) { return x.is_number_integer(); })) {
    throw selfsim::Error("sensor.virtual_camera '" + component +
                         "': 'occlusion' must be null or [x, y, width, height] in whole pixels");
  }
  const cv::Rect r(j[0].get<int>(), j[1].get<int>(), j[2].get<int>(), j[3].get<int>());
  if (r.width <= 0 || r.height <= 0) {
    throw selfsim::Error("sensor.virtual_camera '" + component + "': 'occlusion' needs a positive width and height");
  }
  return r;
}

class VirtualCamera final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("calibration", "", "The camera's calibration (OpenCV YAML, see plugins/vision/README.md)")
            .required(),
        ParamSpec::String("world", "world", "The world.virtual component to look at"),
        ParamSpec::String("channel", "camera.image", "Channel to publish each CameraFrame on"),
        ParamSpec::Double("noise", 0.0, "Standard deviation of seeded Gaussian pixel noise (grey levels)")
            .range(0, 100),
        ParamSpec::Json("occlusion", nullptr,
                        "null, or a rectangle [x, y, width, height] (pixels) painted over the image"),
        ParamSpec::Int("rate_divisor", 1, "Render every Nth tick").range(1, 1e6),
        ParamSpec::Bool("robot", true,
                        "Draw the robot's links (VirtualWorld::robot_bodies()), which hide what is below them; "
                        "false: the world as if the robot were not there"),
        ParamSpec::Bool("ground_truth", false,
                        "Skip rendering: post the PerceptDatum events the vision chain would give on percepts_channel"),
        ParamSpec::String("percepts_channel", "percepts", "Ground-truth mode: channel of the PerceptDatum events"),
        ParamSpec::Double("button_plane_z", 0.03, "Ground-truth mode: the buttons' cap height, as percept.vision's"),
        ParamSpec::Double("hand_plane_z", 0.135, "Ground-truth mode: the hand's back height, as percept.vision's")};
  }

  explicit VirtualCamera(const ComponentArgs& args)
      : name_(args.name),
        world_name_(args.params.get_string("world")),
        channel_(args.params.get_string("channel")),
        percepts_channel_(args.params.get_string("percepts_channel")),
        rate_divisor_(static_cast<std::uint64_t>(args.params.get_int("rate_divisor"))),
        ground_truth_(args.params.get_bool("ground_truth")),
        draw_robot_(args.params.get_bool("robot")),
        renderer_(vision::load_calibration(args.params.get_string("calibration")),
                  vision::RenderOptions{args.params.get_double("noise"),
                                        occlusion_from(args.params.get_json("occlusion"), args.name)},
                  args.seed) {
    vision_options_.button_plane_z = args.params.get_double("button_plane_z");
    vision_options_.hand_plane_z = args.params.get_double("hand_plane_z");
  }

  void configure(selfsim::Setup& setup) override {
    world_required_ = setup.require<selfsim::world::VirtualWorld>(world_name_);
    if (ground_truth_) {
      percepts_out_ = setup.produce<ps::PerceptDatum>(percepts_channel_);
    } else {
      frames_out_ = setup.produce<ps::CameraFrame>(channel_);
    }
  }

  void start() override { world_ = world_required_.get(); }

  void tick(selfsim::TickContext& tick) override {
    if (tick.index() % rate_divisor_ != 0) return;
    const auto& state = world_->state();
    const auto obstacles = world_->obstacles();
    const auto robot = draw_robot_ ? world_->robot_bodies() : std::vector<selfsim::guard::WorldObject>{};
    if (ground_truth_) {
      for (auto& d : vision::ground_truth_percepts(state, obstacles, robot, renderer_.calibration(), vision_options_,
                                                   tick.t(), name_)) {
        percepts_out_.post(std::move(d));
      }
      return;
    }
    renderer_.render(state, obstacles, robot, image_);
    frames_out_.publish(vision::to_frame(image_, tick.t(), name_));
  }

 private:
  std::string name_;
  std::string world_name_;
  std::string channel_;
  std::string percepts_channel_;
  std::uint64_t rate_divisor_;
  bool ground_truth_;
  bool draw_robot_;
  vision::OverheadRenderer renderer_;
  vision::VisionOptions vision_options_;
  selfsim::Required<selfsim::world::VirtualWorld> world_required_;
  std::shared_ptr<selfsim::world::VirtualWorld> world_;
  selfsim::Publisher<ps::CameraFrame> frames_out_;
  selfsim::Publisher<ps::PerceptDatum> percepts_out_;
  cv::Mat image_;
};

}  // namespace

SELFSIM_PLUGIN(virtual_camera, "0.1.0") {
  registrar.add<VirtualCamera>(
      "sensor.virtual_camera",
      "Renders the virtual world from a calibrated overhead camera (OpenCV), or posts its ground truth");
}
