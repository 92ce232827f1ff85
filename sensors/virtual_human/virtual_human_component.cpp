// sensor.virtual_human: a simulated person across the table (stage sense). Every tick it
// plays its scenario (performer.hpp), moves its hand, forearm and upper arm in the
// virtual world (so its presses really press), and publishes what a motion-capture suit
// and a face tracker would report of it: a MocapFrame of the suit's distorted, noisy
// readings and a FaceFrame of facial feature points. The script's ground truth goes on a
// channel of its own for tests and benchmarks. With `record_bvh` it writes the suit's
// readings to a BVH file when the run stops (what `selfsim bvh export` does).
#include <filesystem>
#include <fstream>
#include <random>

#include "performer.hpp"
#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/world/virtual_world.hpp"
#include "suit.hpp"

namespace {

namespace vh = selfsim::virtual_human;
using nlohmann::json;
using selfsim::ComponentArgs;
using selfsim::Error;
using selfsim::ParamSpec;

// Reads the keys of a JSON object parameter into named doubles, refusing unknown keys.
class JsonFields {
 public:
  JsonFields(const json& j, std::string what) : j_(j), what_(std::move(what)) {
    if (!j_.is_object()) throw Error(what_ + " must be a mapping (key: value)");
  }
  void number(const std::string& key, double& out) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    if (!j_[key].is_number() || !std::isfinite(j_[key].get<double>())) {
      throw Error("'" + key + "' of " + what_ + " must be a finite number");
    }
    out = j_[key].get<double>();
  }
  void pair(const std::string& key, double& x, double& y) {
    known_.push_back(key);
    if (!j_.contains(key)) return;
    const json& v = j_[key];
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      throw Error("'" + key + "' of " + what_ + " must be two numbers [x, y]");
    }
    x = v[0].get<double>();
    y = v[1].get<double>();
  }
  void done() const {
    for (const auto& [key, value] : j_.items()) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string sentence = "unknown key '" + key + "' in " + what_;
      if (auto near = selfsim::nearest_name(key, known_)) sentence += " (did you mean '" + *near + "'?)";
      throw Error(sentence);
    }
  }

 private:
  const json& j_;
  std::string what_;
  std::vector<std::string> known_;
};

vh::BodyProportions body_from(const json& j, const std::string& component) {
  vh::BodyProportions p;
  JsonFields f(j, "the 'body' of sensor.virtual_human '" + component + "'");
  f.pair("stand_at", p.stand_at.x(), p.stand_at.y());
  f.number("hip_height", p.hip_height);
  f.number("torso", p.torso);
  f.number("shoulder_half_width", p.shoulder_half_width);
  f.number("neck", p.neck);
  f.number("upper_arm", p.upper_arm);
  f.number("forearm", p.forearm);
  f.number("hand", p.hand);
  f.number("hand_thickness", p.hand_thickness);
  f.number("max_lean_deg", p.max_lean_deg);
  f.done();
  return p;
}

vh::SuitOptions suit_from(const json& j, const std::string& component) {
  vh::SuitOptions s;
  JsonFields f(j, "the 'suit' of sensor.virtual_human '" + component + "'");
  double seed = static_cast<double>(s.suit_seed);
  f.number("offset_deg", s.offset_deg);
  f.number("gain_spread", s.gain_spread);
  f.number("bend", s.bend);
  f.number("offset_m", s.offset_m);
  f.number("noise_deg", s.noise_deg);
  f.number("noise_m", s.noise_m);
  f.number("cross_talk", s.cross_talk);
  f.number("seed", seed);
  f.done();
  if (seed < 0) throw Error("the suit 'seed' of sensor.virtual_human '" + component + "' must be at least 0");
  s.suit_seed = static_cast<std::uint64_t>(seed);
  return s;
}

// Leo's joints the person can imitate, each with the body channel that does the same.
json default_imitation() {
  constexpr double d = 57.29577951308232;
  const auto link = [](const char* robot, const char* channel, double gain, const char* zone) {
    return json{{"robot", robot}, {"channel", channel}, {"gain", gain}, {"zone", zone}};
  };
  json list = json::array();
  for (const char* side : {"right", "left"}) {
    const std::string s = side;
    const std::string zone = s + "_arm";
    list.push_back(link((s + "_shoulder_pitch").c_str(), (s + "_shoulder.Xrotation").c_str(), -d, zone.c_str()));
    list.push_back(
        link((s + "_shoulder_roll").c_str(), (s + "_shoulder.Zrotation").c_str(), s == "right" ? -d : d, zone.c_str()));
    list.push_back(link((s + "_shoulder_yaw").c_str(), (s + "_shoulder.Yrotation").c_str(), d, zone.c_str()));
    list.push_back(link((s + "_elbow").c_str(), (s + "_elbow.Xrotation").c_str(), -d, zone.c_str()));
    list.push_back(link((s + "_wrist_roll").c_str(), (s + "_wrist.Yrotation").c_str(), d, zone.c_str()));
    list.push_back(link((s + "_wrist_pitch").c_str(), (s + "_wrist.Xrotation").c_str(), d, zone.c_str()));
  }
  list.push_back(link("torso_pitch", "hips.Xrotation", d, "torso"));
  list.push_back(link("torso_yaw", "hips.Yrotation", d, "torso"));
  list.push_back(link("neck_pitch", "neck.Xrotation", d, "head"));
  list.push_back(link("neck_yaw", "neck.Yrotation", d, "head"));
  list.push_back(link("neck_roll", "neck.Zrotation", d, "head"));
  return list;
}

std::vector<vh::ImitationLink> imitation_from(const json& j, const std::string& component) {
  const std::string what = "the 'imitation' of sensor.virtual_human '" + component + "'";
  if (!j.is_array()) throw Error(what + " must be a list of {robot: JOINT, channel: CHANNEL, gain: G, zone: ZONE}");
  std::vector<vh::ImitationLink> links;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& e = j[i];
    const std::string item = "entry " + std::to_string(i + 1) + " of " + what;
    if (!e.is_object() || !e.contains("robot") || !e.contains("channel") || !e["robot"].is_string() ||
        !e["channel"].is_string()) {
      throw Error(item + " needs 'robot' (a joint of the robot) and 'channel' (a body channel)");
    }
    vh::ImitationLink link;
    link.robot_joint = e["robot"].get<std::string>();
    link.channel = e["channel"].get<std::string>();
    link.zone = e.value("zone", std::string("body"));
    if (e.contains("gain") && !e["gain"].is_number()) throw Error(item + ": 'gain' must be a number");
    if (e.contains("offset") && !e["offset"].is_number()) throw Error(item + ": 'offset' must be a number");
    link.gain = e.value("gain", link.gain);
    link.offset = e.value("offset", 0.0);
    for (const auto& [key, value] : e.items()) {
      if (key != "robot" && key != "channel" && key != "gain" && key != "offset" && key != "zone") {
        throw Error(item + " has an unknown key '" + key + "' (robot, channel, gain, offset, zone)");
      }
    }
    links.push_back(link);
  }
  return links;
}

// Leo's face joints the person imitates, region by region, each with the expression a
// person shows for it (weights per metre or radian).
json default_face_links() {
  json links = json::array();
  const auto link = [&](const std::string& robot, const std::string& region, const std::string& raises,
                        const std::string& lowers, double gain, double lower_gain) {
    json l{{"robot", robot}, {"region", region}, {"gain", gain}};
    if (!raises.empty()) l["raises"] = raises;
    if (!lowers.empty()) l["lowers"] = lowers;
    if (lower_gain > 0.0) l["lower_gain"] = lower_gain;
    links.push_back(l);
  };
  for (const std::string side : {"right", "left"}) {
    const std::string region = side + "_eye_brow";
    link(side + "_brow_inner", region, side + "_brow_inner_up", side + "_brow_down", 70, 0);
    link(side + "_brow_middle", region, side + "_brow_up", side + "_brow_down", 60, 0);
    link(side + "_brow_outer", region, side + "_brow_outer_up", side + "_brow_down", 70, 0);
    link(side + "_upper_eyelid", region, side + "_wink", side + "_eye_wide", 0.6, 3.0);
    link(side + "_lower_eyelid", region, side + "_eye_wide", side + "_lower_lid_up", 2.0, 1.2);
  }
  link("jaw", "mouth", "mouth_open", "", 4.0, 0);
  for (const std::string side : {"right", "left"}) {
    link(side + "_mouth_corner_raise", "mouth", "mouth_corners_up", "mouth_corners_down", 45, 0);
    link(side + "_mouth_corner_stretch", "mouth", "mouth_stretch", "", 45, 0);
    link(side + "_cheek", "mouth", "mouth_corners_up", "", 20, 0);
  }
  link("upper_lip", "mouth", "upper_lip_up", "", 80, 0);
  link("lower_lip", "mouth", "", "lower_lip_down", 80, 0);
  link("nose_wrinkle", "mouth", "upper_lip_up", "", 60, 0);
  return links;
}

// How people imitate a face, as the defaults of `face_imitation`.
json default_face_imitation() {
  return {{"links", default_face_links()},
          {"probability", {{"right_eye_brow", 0.6}, {"left_eye_brow", 0.6}, {"mouth", 0.85}}},
          {"mouth_only", 0.2},
          {"delay", {0.3, 1.5}},
          {"gain_spread", 0.2},
          {"distraction_rate", 0.03}};
}

vh::FaceImitationOptions face_imitation_from(const json& j, const std::string& component) {
  const std::string what = "the 'face_imitation' of sensor.virtual_human '" + component + "'";
  vh::FaceImitationOptions o;
  if (!j.is_object()) throw Error(what + " must be a mapping (links, probability, mouth_only, delay, ...)");
  const std::vector<std::string> keys = {"links",    "probability", "default_probability", "mouth_only",
                                         "delay",    "gain_spread", "distraction_rate",    "show_threshold",
                                         "follow_hz"};
  for (const auto& [key, value] : j.items()) {
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    std::string sentence = "unknown key '" + key + "' in " + what;
    if (auto near = selfsim::nearest_name(key, keys)) sentence += " (did you mean '" + *near + "'?)";
    throw Error(sentence);
  }
  const auto number = [&](const char* key, double& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_number()) throw Error("'" + std::string(key) + "' of " + what + " must be a number");
    out = j[key].get<double>();
  };
  number("default_probability", o.default_probability);
  number("mouth_only", o.mouth_only);
  number("gain_spread", o.gain_spread);
  number("distraction_rate", o.distraction_rate);
  number("show_threshold", o.show_threshold);
  number("follow_hz", o.follow_hz);
  if (j.contains("delay")) {
    const json& d = j["delay"];
    if (!d.is_array() || d.size() != 2 || !d[0].is_number() || !d[1].is_number()) {
      throw Error("'delay' of " + what + " must be two numbers [min, max] (s)");
    }
    o.delay_min = d[0].get<double>();
    o.delay_max = d[1].get<double>();
  }
  if (j.contains("probability")) {
    if (!j["probability"].is_object()) throw Error("'probability' of " + what + " must be a mapping REGION: P");
    for (const auto& [region, p] : j["probability"].items()) {
      if (!p.is_number()) throw Error("the probability of region '" + region + "' in " + what + " must be a number");
      o.probability[region] = p.get<double>();
    }
  }
  const json links = j.contains("links") ? j["links"] : default_face_links();  // Leo's unless given
  if (!links.is_array()) throw Error("'links' of " + what + " must be a list of {robot, region, raises, ...}");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const json& e = links[i];
    const std::string item = "link " + std::to_string(i + 1) + " of " + what;
    if (!e.is_object() || !e.contains("robot") || !e["robot"].is_string() || !e.contains("region") ||
        !e["region"].is_string()) {
      throw Error(item + " needs 'robot' (a joint of the robot) and 'region' (the face region it belongs to)");
    }
    vh::FaceImitationLink link;
    link.robot_joint = e["robot"].get<std::string>();
    link.region = e["region"].get<std::string>();
    for (const auto& [key, value] : e.items()) {
      if (key == "robot" || key == "region") continue;
      if (key == "raises" || key == "lowers") {
        if (!value.is_string()) throw Error(item + ": '" + key + "' must be an expression's name");
        (key == "raises" ? link.raises : link.lowers) = value.get<std::string>();
      } else if (key == "gain" || key == "lower_gain") {
        if (!value.is_number()) throw Error(item + ": '" + key + "' must be a number");
        (key == "gain" ? link.gain : link.lower_gain) = value.get<double>();
      } else {
        throw Error(item + " has an unknown key '" + key + "' (robot, region, raises, lowers, gain, lower_gain)");
      }
    }
    o.links.push_back(link);
  }
  return o;
}

// The suit's skeleton in centimetres, the unit most BVH readers expect.
selfsim::mocap::BvhClip recording_skeleton(const vh::Body& body, double frame_time) {
  selfsim::mocap::BvhClip clip;
  for (const auto& j : body.skeleton().joints()) {
    std::optional<Eigen::Vector3d> end =
        j.end_site ? std::optional<Eigen::Vector3d>(*j.end_site * 100.0) : std::nullopt;
    clip.add_joint(j.name, j.parent, j.offset * 100.0, j.channels, end);
  }
  clip.set_frame_time(frame_time);
  return clip;
}

class VirtualHuman final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("scenario", "", "The scenario YAML (configs/scenarios/README.md describes the format)")
            .required(),
        ParamSpec::String("world", "world",
                          "The world.virtual component the person's hand and arm are in (\"\": none)"),
        ParamSpec::String("channel", "mocap", "Channel of the suit's MocapFrame readings"),
        ParamSpec::String("face_channel", "face", "Channel of the face tracker's FaceFrame readings"),
        ParamSpec::String("truth_channel", "human.truth",
                          "Channel of the script's HumanTruth (for tests and benchmarks, never the robot's systems)"),
        ParamSpec::String("robot_state", "robot.joint_state", "The robot's JointState channel, for imitate steps"),
        ParamSpec::Int("rate_divisor", 1, "Publish a suit reading every Nth tick").range(1, 1000),
        ParamSpec::Int("face_rate_divisor", 3, "Publish a face reading every Nth tick").range(1, 1000),
        ParamSpec::Double("drop_fraction", 0.0,
                          "Share of suit readings lost on the way, as a wireless suit loses packets (seeded)")
            .range(0.0, 0.9),
        ParamSpec::Json(
            "body", json::object(),
            "Body proportions (m): stand_at [x, y], hip_height, torso, shoulder_half_width, neck, upper_arm, "
            "forearm, hand, hand_thickness, max_lean_deg"),
        ParamSpec::Json(
            "suit", json::object(),
            "The suit's distortion: offset_deg, gain_spread, bend, offset_m, noise_deg, noise_m, cross_talk, seed"),
        ParamSpec::Vec3("rest_palm", Eigen::Vector3d(0.78, 0.15, 0.11),
                        "Where the hand rests, palm down (base frame, m)"),
        ParamSpec::Double("timing_spread", 0.08, "Relative spread of motion durations between repetitions")
            .range(0, 0.5),
        ParamSpec::Double("face_noise_px", 0.3, "The face tracker's noise per point coordinate (px)").range(0, 50),
        ParamSpec::Json(
            "imitation", default_imitation(),
            "Robot joints the person imitates: a list of {robot, channel, gain (deg per rad), offset, zone}"),
        ParamSpec::Json("face_imitation", default_face_imitation(),
                        "How the face imitates the robot's face in imitate steps: links [{robot, region, raises, "
                        "lowers, gain, lower_gain}] (Leo's when left out), probability {REGION: P}, "
                        "default_probability, mouth_only, "
                        "delay [min, max] (s), gain_spread, distraction_rate (/s), show_threshold, follow_hz"),
        ParamSpec::Path("record_bvh", "",
                        "Write the suit's readings to this BVH file (centimetres) when the run stops"),
        ParamSpec::Bool("stop_at_end", false, "End the run when the scenario is over")};
  }

  explicit VirtualHuman(const ComponentArgs& args)
      : name_(args.name),
        robot_ref_(args.robot),
        seed_(args.seed),
        world_name_(args.params.get_string("world")),
        channel_(args.params.get_string("channel")),
        face_channel_(args.params.get_string("face_channel")),
        truth_channel_(args.params.get_string("truth_channel")),
        robot_state_channel_(args.params.get_string("robot_state")),
        rate_divisor_(static_cast<std::uint64_t>(args.params.get_int("rate_divisor"))),
        face_divisor_(static_cast<std::uint64_t>(args.params.get_int("face_rate_divisor"))),
        drop_fraction_(args.params.get_double("drop_fraction")),
        losses_(args.seed ^ 0x6c6f7373ULL),
        record_path_(args.params.get_string("record_bvh")),
        stop_at_end_(args.params.get_bool("stop_at_end")),
        scenario_(vh::Scenario::load(args.params.get_string("scenario"))),
        body_(body_from(args.params.get_json("body"), args.name)),
        suit_(body_.channel_names(), suit_from(args.params.get_json("suit"), args.name), args.seed) {
    options_.rest_palm = args.params.get_vec3("rest_palm");
    options_.timing_spread = args.params.get_double("timing_spread");
    options_.imitation = imitation_from(args.params.get_json("imitation"), args.name);
    options_.face.point_noise_px = args.params.get_double("face_noise_px");
    options_.face_imitation = face_imitation_from(args.params.get_json("face_imitation"), args.name);
    channels_ = std::make_shared<const std::vector<std::string>>(body_.channel_names());
  }

  void configure(selfsim::Setup& setup) override {
    if (!world_name_.empty()) world_required_ = setup.require<selfsim::world::VirtualWorld>(world_name_);
    mocap_out_ = setup.produce<selfsim::mocap::MocapFrame>(channel_);
    face_out_ = setup.produce<selfsim::mocap::FaceFrame>(face_channel_);
    truth_out_ = setup.produce<selfsim::world::HumanTruth>(truth_channel_);
    needs_robot_ = scenario_.needs_robot();
    if (needs_robot_) {
      if (robot_state_channel_.empty()) {
        throw Error("sensor.virtual_human '" + name_ + "': its scenario " + scenario_.file +
                    " imitates the robot, so it needs 'robot_state' (the robot's JointState channel)");
      }
      robot_in_ = setup.consume<selfsim::robot::JointState>(robot_state_channel_);
      robot_joints_ = setup.services().get<selfsim::robot::RobotModelCache>()->load(robot_ref_, name_)->dof_names();
    }
    // A world configured before this component is known now, so `selfsim validate` names
    // a scenario's unknown objects; otherwise start() does.
    if (auto world = world_required_.find()) check_names(*world);
  }

  void start() override {
    std::map<std::string, vh::ObjectTarget> objects;
    if (world_required_.declared()) {
      world_ = world_required_.get();
      for (const auto& b : world_->state().buttons) objects[b.id] = vh::ObjectTarget{b.top, b.radius};
      for (const auto& d : world_->state().doors) {
        objects[d.id] = vh::ObjectTarget{d.top(), 0.5 * std::min(d.size.x(), d.size.y()), d.direction, d.size};
      }
      for (const auto& part : world_->human_parts()) {
        if (part == "hand" || part == "forearm" || part == "upper_arm") parts_.push_back(part);
      }
    }
    performer_.emplace(body_, scenario_, options_, objects, robot_joints_, seed_);
  }

  void tick(selfsim::TickContext& tick) override {
    if (!record_path_.empty() && !record_) record_.emplace(recording_skeleton(body_, tick.dt() * rate_divisor_));
    Eigen::VectorXd robot;
    if (needs_robot_) {
      if (const auto* state = robot_in_.latest(); state != nullptr) robot = state->positions;
    }
    performer_->step(tick.t(), robot);
    for (auto& e : performer_->take_events()) tick.emit(e.type, std::move(e.payload));
    if (world_) place_in_world();

    if (tick.index() % rate_divisor_ == 0) {
      suit_.read(performer_->values(), reading_);
      // Decided after reading, so losing frames leaves the suit's noise sequence as it was.
      const bool lost =
          drop_fraction_ > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(losses_) < drop_fraction_;
      if (lost) {
        if (lost_++ % 100 == 0) tick.emit("mocap_lost", {{"total", lost_}, {"drop_fraction", drop_fraction_}});
      } else if (std::all_of(reading_.begin(), reading_.end(), [](double v) { return std::isfinite(v); })) {
        selfsim::mocap::MocapFrame frame{tick.t(), name_, channels_, reading_};
        if (record_) record(frame.values);
        mocap_out_.post(frame);
        mocap_out_.publish(std::move(frame));
      } else {
        ++dropped_;
        tick.emit("mocap_dropped", {{"reason", "non-finite reading"}, {"total", dropped_}});
      }
    }
    if (tick.index() % face_divisor_ == 0) {
      auto face = performer_->face(tick.t(), name_);
      face_out_.post(face);
      face_out_.publish(std::move(face));
    }
    auto truth = performer_->truth();
    truth.source = name_;
    truth_out_.publish(std::move(truth));
    if (stop_at_end_ && performer_->finished() && !stop_requested_) {
      stop_requested_ = true;
      tick.request_stop("the scenario " + std::filesystem::path(scenario_.file).filename().string() + " is over");
    }
  }

  void stop() override {
    if (!record_ || record_path_.empty()) return;
    std::ofstream out(record_path_);
    if (!out) throw Error("sensor.virtual_human '" + name_ + "': cannot write the recording '" + record_path_ + "'");
    out << record_->to_text();
    if (!out) throw Error("sensor.virtual_human '" + name_ + "': writing the recording '" + record_path_ + "' failed");
  }

 private:
  // The recording's skeleton is in centimetres, so are its positions.
  void record(const std::vector<double>& values) {
    recorded_ = values;
    for (std::size_t k = 0; k < recorded_.size(); ++k) {
      if (!suit_.channels()[k].rotation) recorded_[k] *= 100.0;
    }
    record_->add_frame(recorded_);
  }

  void check_names(const selfsim::world::VirtualWorld& world) const {
    std::vector<std::string> objects;
    for (const auto& b : world.state().buttons) objects.push_back(b.id);
    for (const auto& d : world.state().doors) objects.push_back(d.id);
    scenario_.check_names(objects, vh::FaceModel::expressions());
  }

  void place_in_world() {
    const vh::Segments& s = performer_->segments();
    const auto cylinder = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
      pose.translation() = (a + b) / 2;
      return pose;
    };
    for (const auto& part : parts_) {
      if (part == "hand") {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = s.right_hand.axes;
        pose.translation() = s.right_hand.palm;
        world_->set_human_part(part, pose);
      } else if (part == "forearm") {
        world_->set_human_part(part, cylinder(s.right_elbow, s.right_wrist));
      } else {
        world_->set_human_part(part, cylinder(s.right_shoulder, s.right_elbow));
      }
    }
  }

  std::string name_;
  selfsim::RobotModelRef robot_ref_;
  std::uint64_t seed_;
  std::string world_name_, channel_, face_channel_, truth_channel_, robot_state_channel_;
  std::uint64_t rate_divisor_, face_divisor_;
  double drop_fraction_;
  std::mt19937_64 losses_;
  std::uint64_t lost_ = 0;
  std::string record_path_;
  bool stop_at_end_;
  vh::Scenario scenario_;
  vh::Body body_;
  vh::Suit suit_;
  vh::PerformerOptions options_;
  std::optional<vh::Performer> performer_;
  std::shared_ptr<const std::vector<std::string>> channels_;
  std::vector<std::string> robot_joints_;
  std::vector<std::string> parts_;
  std::vector<double> reading_;
  std::vector<double> recorded_;
  std::uint64_t dropped_ = 0;
  bool stop_requested_ = false;
  bool needs_robot_ = false;
  std::optional<selfsim::mocap::BvhClip> record_;
  selfsim::Required<selfsim::world::VirtualWorld> world_required_;  // when `world` names one
  std::shared_ptr<selfsim::world::VirtualWorld> world_;
  selfsim::Publisher<selfsim::mocap::MocapFrame> mocap_out_;
  selfsim::Publisher<selfsim::mocap::FaceFrame> face_out_;
  selfsim::Publisher<selfsim::world::HumanTruth> truth_out_;
  selfsim::Subscriber<selfsim::robot::JointState> robot_in_;
};

}  // namespace

SELFSIM_PLUGIN(virtual_human, "0.1.0") {
  registrar.add<VirtualHuman>("sensor.virtual_human",
                              "A simulated person with its own body, a motion-capture suit and a face, playing a "
                              "scenario in the virtual world");
}
