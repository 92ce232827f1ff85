#include <cmath>

#include "bvh_sensors.hpp"

namespace selfsim::sensors {

std::map<std::string, std::string> joint_map_from(const nlohmann::json& json) {
  std::map<std::string, std::string> map;
  if (json.is_null()) return map;
  if (!json.is_object()) throw Error("'joint_map' must map the file's joint names to suit segment names");
  for (const auto& [key, value] : json.items()) {
    if (!value.is_string()) throw Error("'joint_map' entry '" + key + "' must be a suit segment name");
    map[key] = value.get<std::string>();
  }
  return map;
}

std::vector<ParamSpec> BvhFileSensor::params() {
  return {ParamSpec::Path("file", "", "The BVH file").required(),
          ParamSpec::Json("joint_map", nlohmann::json::object(),
                          "File joint -> suit segment; joints left out are dropped ({}: keep every joint's name)"),
          ParamSpec::String("units", "cm", "Length unit of the file's offsets and positions")
              .one_of({"m", "cm", "mm", "inch"}),
          ParamSpec::Bool("loop", false, "Start again at the end (else hold the last frame)"),
          ParamSpec::Double("time_scale", 1.0, "Playback speed (2: twice as fast)").range(0.01, 100.0),
          ParamSpec::String("channel", "mocap", "Bus channel for the suit readings")};
}

BvhFileSensor::BvhFileSensor(const ComponentArgs& args)
    : clip_(mocap::BvhClip::load(args.params.get_string("file"))),
      mapping_(clip_, joint_map_from(args.params.get_json("joint_map")),
               mocap::units_to_metres(args.params.get_string("units"))),
      name_(args.name),
      channel_(args.params.get_string("channel")),
      loop_(args.params.get_bool("loop")),
      time_scale_(args.params.get_double("time_scale")) {
  if (clip_.frame_count() == 0) throw Error(clip_.source() + " has no frames to play");
}

void BvhFileSensor::configure(Setup& setup) { out_ = setup.produce<mocap::MocapFrame>(channel_); }

void BvhFileSensor::tick(TickContext& tick) {
  if (!start_t_) start_t_ = tick.t();
  const double played = (tick.t() - *start_t_) * time_scale_;
  // A small epsilon so that a tick exactly on a frame time shows that frame.
  auto index = static_cast<std::size_t>(std::floor(played / clip_.frame_time() + 1e-9));
  const std::size_t count = clip_.frame_count();
  if (index >= count) {
    if (loop_) {
      const std::uint64_t loops = index / count;
      if (loops != loops_) {
        loops_ = loops;
        tick.emit("mocap_looped", {{"file", clip_.source()}, {"loops", loops_}});
      }
      index %= count;
    } else {
      index = count - 1;
      if (!ended_) {
        ended_ = true;
        tick.emit("mocap_playback_ended", {{"file", clip_.source()}, {"frames", count}});
      }
    }
  }
  if (index == last_frame_) return;  // hold: the latest value on the bus is still this frame
  last_frame_ = index;
  mocap::MocapFrame frame;
  frame.t = tick.t();
  frame.source = name_;
  frame.channels = mapping_.channels();
  mapping_.apply(clip_.frame(index), frame.values);
  out_.post(frame);
  out_.publish(std::move(frame));
}

}  // namespace selfsim::sensors
