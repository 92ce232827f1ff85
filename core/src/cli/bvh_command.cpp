#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "selfsim/mocap/bvh.hpp"

namespace selfsim::cli {

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

void add_bvh_command(CLI::App& app) {
  auto* bvh = app.add_subcommand("bvh", "Inspect BVH motion-capture files");
  bvh->require_subcommand(1);
  auto* info = bvh->add_subcommand("info", "Joints, channels, frames, frame rate, duration and the root's path");
  struct Options {
    std::string file;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  info->add_option("FILE", options->file, "A .bvh file")->required();
  info->add_flag("--json", options->json, "Print JSON instead of text");
  info->callback([options] {
    mocap::BvhClip clip;
    try {
      clip = mocap::BvhClip::load(options->file);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      throw Exit{1};
    }
    const auto [lo, hi] = clip.root_path_bounds();
    if (options->json) {
      nlohmann::json joints = nlohmann::json::array();
      for (const auto& j : clip.joints()) {
        nlohmann::json channels = nlohmann::json::array();
        for (auto c : j.channels) channels.push_back(mocap::to_string(c));
        nlohmann::json joint{{"name", j.name},
                             {"parent", j.parent ? nlohmann::json(clip.joints()[*j.parent].name) : nlohmann::json()},
                             {"offset", vec(j.offset)},
                             {"channels", channels},
                             {"rotation_order", j.rotation_order()}};
        if (j.end_site) joint["end_site"] = vec(*j.end_site);
        joints.push_back(joint);
      }
      std::cout << nlohmann::json{{"file", options->file},
                                  {"joints", joints},
                                  {"channels", clip.channel_count()},
                                  {"frames", clip.frame_count()},
                                  {"frame_time_s", clip.frame_time()},
                                  {"frame_rate_hz", clip.frame_rate()},
                                  {"duration_s", clip.duration()},
                                  {"root_path_min", vec(lo)},
                                  {"root_path_max", vec(hi)}}
                       .dump(2)
                << "\n";
      return;
    }
    std::cout << options->file << ": " << clip.joints().size() << " joints, " << clip.channel_count()
              << " channels, " << clip.frame_count() << " frames at " << clip.frame_rate() << " Hz ("
              << clip.duration() << " s)\n";
    std::cout << "root path bounds: [" << lo.x() << ", " << lo.y() << ", " << lo.z() << "] .. [" << hi.x() << ", "
              << hi.y() << ", " << hi.z() << "] (file units)\n";
    for (const auto& j : clip.joints()) {
      int depth = 0;
      for (auto p = j.parent; p; p = clip.joints()[*p].parent) ++depth;
      std::cout << std::string(static_cast<std::size_t>(depth) * 2, ' ') << j.name << "  [";
      for (std::size_t k = 0; k < j.channels.size(); ++k) std::cout << (k ? " " : "") << mocap::to_string(j.channels[k]);
      std::cout << "]" << (j.end_site ? "  (end site)" : "") << "\n";
    }
  });
}

}  // namespace selfsim::cli
