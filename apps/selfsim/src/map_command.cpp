// `selfsim map FILE.bvh`: a motion-capture file in the robot's own joints. With the default
// `--mapper retarget` any humanoid skeleton is retargeted onto the robot without
// calibration; with `--mapper FILE.yaml` (repeatable: one per zone) the body maps learned by
// calibration are applied to the file's channels. `--csv OUT` writes, per frame, the time,
// the robot's joints and its model's hands and head in its base frame.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "bvh_body.hpp"
#include "commands.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {

void add_map_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("map", "Map a BVH file onto the robot's joints and write them with its hands and head");
  struct Options {
    std::string bvh, csv, robot = "configs/robots/leo/leo.urdf";
    BvhBodyOptions body;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->bvh, "The BVH file")->required();
  cmd->add_option("--csv", o->csv, "Write t, the robot's joints and right_hand_x..head_z (m, base frame) per frame");
  cmd->add_option("--robot", o->robot, "The robot's URDF")->capture_default_str();
  add_bvh_body_options(*cmd, o->body);
  cmd->callback([o] {
    try {
      const mocap::BvhClip clip = mocap::BvhClip::load(o->bvh);
      const auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::load(o->robot));
      BvhBody body(clip, model, o->body);
      std::ofstream csv;
      if (!o->csv.empty()) {
        csv.open(o->csv);
        if (!csv) throw Error("cannot write " + o->csv);
        csv << "t";
        for (const auto& name : model->dof_names()) csv << "," << name;
        csv << ",right_hand_x,right_hand_y,right_hand_z,left_hand_x,left_hand_y,left_hand_z,head_x,head_y,head_z\n";
        csv.precision(9);
      }
      mapping::OtherJointState joints;
      mapping::OtherEffectors effectors;
      std::size_t mapped = 0;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      const std::size_t frames = clip.frame_count();
      for (std::size_t f = 0; f < frames; ++f) {
        if (!body.frame(f, joints, effectors)) continue;
        const double t = joints.time;
        ++mapped;
        lo = lo.cwiseMin(effectors.right_hand);
        hi = hi.cwiseMax(effectors.right_hand);
        if (csv.is_open()) {
          csv << t;
          for (Eigen::Index i = 0; i < joints.positions.size(); ++i) csv << "," << joints.positions[i];
          for (const auto* p : {&effectors.right_hand, &effectors.left_hand, &effectors.head}) {
            csv << "," << p->x() << "," << p->y() << "," << p->z();
          }
          csv << "\n";
        }
        if (frames >= 2000 && f % (frames / 10) == 0) std::cerr << "map: " << 100 * f / frames << " %\r" << std::flush;
      }
      if (frames >= 2000) std::cerr << "\n";
      std::cout << o->bvh << ": " << mapped << " of " << frames << " frames mapped onto " << model->name() << " by "
                << body.describe();
      std::cout << "\n";
      if (mapped > 0) {
        char line[200];
        std::snprintf(line, sizeof line, "  right hand within x [%.3f, %.3f], y [%.3f, %.3f], z [%.3f, %.3f] m\n",
                      lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
        std::cout << line;
      }
      if (csv.is_open()) std::cout << "  wrote " << o->csv << "\n";
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
