// percept.vision: the vision percept chain as a component. Reads the CameraFrame a camera
// driver publishes (sensor.virtual_camera, sensor.opencv_camera), runs the VisionChain
// on each new one and posts a PerceptDatum per blob (buttons and the hand) on its output
// channel for percept.tree; publishes the pixel detections for drawing. Frames that do
// not fit the calibration are dropped and counted (camera_frame_rejected), so are blobs
// whose position is not finite (vision_reading_dropped).
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/vision/vision_chain.hpp"

namespace {

namespace ps = selfsim::perception_system;
namespace vision = selfsim::vision;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

std::pair<double, double> range_of(const nlohmann::json& entry, const char* key, std::pair<double, double> fallback,
                                   const std::string& component) {
  if (!entry.contains(key)) return fallback;
  const auto& r = entry[key];
  if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number()) {
    throw selfsim::Error("percept.vision '" + component + "': colour entry '" + key +
                         "' must be a list of two numbers");
  }
  return {r[0].get<double>(), r[1].get<double>()};
}

std::vector<vision::ColourRange> colours_from(const nlohmann::json& j, const std::string& component) {
  if (j.is_null()) return vision::default_colours();
  if (!j.is_array() || j.empty()) {
    throw selfsim::Error("percept.vision '" + component + "': 'colours' must be a list of {name, class, h, s, v}");
  }
  std::vector<vision::ColourRange> out;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string()) {
      throw selfsim::Error("percept.vision '" + component + "': every colour needs a 'name'");
    }
    vision::ColourRange c;
    c.name = e["name"].get<std::string>();
    c.object_class = e.value("class", std::string("button"));
    std::tie(c.h_min, c.h_max) = range_of(e, "h", {0.0, 360.0}, component);
    std::tie(c.s_min, c.s_max) = range_of(e, "s", {0.0, 1.0}, component);
    std::tie(c.v_min, c.v_max) = range_of(e, "v", {0.0, 1.0}, component);
    if (c.h_min < 0 || c.h_min > 360 || c.h_max < 0 || c.h_max > 360 || c.s_min > c.s_max || c.v_min > c.v_max) {
      throw selfsim::Error("percept.vision '" + component + "': colour '" + c.name +
                           "' has a hue outside [0, 360] or an empty saturation or value range");
    }
    out.push_back(c);
  }
  return out;
}

class VisionComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("calibration", "", "The camera's calibration (OpenCV YAML, see plugins/vision/README.md)")
            .required(),
        ParamSpec::String("input", "camera.image", "Channel of CameraFrame values to read"),
        ParamSpec::String("output", "percepts", "Channel to post PerceptDatum events on (percept.tree's input)"),
        ParamSpec::String("detections", "vision.detections", "Channel to publish each frame's pixel detections on"),
        ParamSpec::Json("colours", nullptr,
                        "Segmentation colours [{name, class, h: [deg, deg], s: [0-1, 0-1], v: [0-1, 0-1]}]; "
                        "null: red, green, blue buttons, yellow doors and the skin-coloured hand"),
        ParamSpec::Double("min_area_px", 40.0, "Blobs smaller than this (pixels) are ignored").at_least(1.0),
        ParamSpec::Double("lit_value", 0.75, "A button whose mean HSV value is above this is lit").range(0.0, 1.0),
        ParamSpec::Double("button_plane_z", 0.03, "Height of the buttons' caps in the base frame (m)"),
        ParamSpec::Double("door_plane_z", 0.05, "Height of the sliding doors' panels' top faces in the base frame (m)"),
        ParamSpec::Double("hand_plane_z", 0.135, "Height of the back of the hand in the base frame (m)")};
  }

  explicit VisionComponent(const ComponentArgs& args)
      : name_(args.name),
        input_(args.params.get_string("input")),
        output_(args.params.get_string("output")),
        detections_channel_(args.params.get_string("detections")),
        chain_(vision::load_calibration(args.params.get_string("calibration")), options(args)) {}

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<ps::CameraFrame>(input_);
    out_ = setup.produce<ps::PerceptDatum>(output_);
    detections_out_ = setup.produce<ps::ImageDetections>(detections_channel_);
  }

  void tick(selfsim::TickContext& tick) override {
    if (!in_.has_value() || in_.version() == seen_version_) return;
    seen_version_ = in_.version();
    const ps::CameraFrame& frame = *in_.latest();
    const std::string problem = vision::frame_problem(frame, chain_.calibration());
    if (!problem.empty()) {
      ++rejected_;
      tick.emit("camera_frame_rejected", {{"camera", frame.camera},
                                          {"reason", "frame from '" + frame.camera + "' " + problem},
                                          {"rejected", rejected_}});
      return;
    }
    auto result = chain_.process(vision::as_mat(frame), frame.t, frame.camera);
    if (result.dropped_not_finite > 0) {
      dropped_ += result.dropped_not_finite;
      tick.emit("vision_reading_dropped",
                {{"camera", frame.camera}, {"reason", "position not finite"}, {"dropped", dropped_}});
    }
    for (auto& datum : result.percepts) out_.post(std::move(datum));
    detections_out_.publish(std::move(result.detections));
  }

 private:
  static vision::VisionOptions options(const ComponentArgs& args) {
    vision::VisionOptions o;
    o.colours = colours_from(args.params.get_json("colours"), args.name);
    o.min_area_px = args.params.get_double("min_area_px");
    o.lit_value = args.params.get_double("lit_value");
    o.button_plane_z = args.params.get_double("button_plane_z");
    o.door_plane_z = args.params.get_double("door_plane_z");
    o.hand_plane_z = args.params.get_double("hand_plane_z");
    return o;
  }

  std::string name_;
  std::string input_;
  std::string output_;
  std::string detections_channel_;
  vision::VisionChain chain_;
  selfsim::Subscriber<ps::CameraFrame> in_;
  selfsim::Publisher<ps::PerceptDatum> out_;
  selfsim::Publisher<ps::ImageDetections> detections_out_;
  std::uint64_t seen_version_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(vision, "0.1.0") {
  registrar.add<VisionComponent>(
      "percept.vision",
      "OpenCV colour segmentation of camera frames into button and hand percept data on the table plane");
}
