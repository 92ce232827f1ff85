// `selfsim map FILE.bvh`: a motion-capture file in the robot's own joints. With the default
// `--mapper retarget` any humanoid skeleton is retargeted onto the robot without
// calibration; with `--mapper FILE.yaml` (repeatable: one per zone) the body maps learned by
// calibration are applied to the file's channels. `--csv OUT` writes, per frame, the time,
// the robot's joints and its model's hands and head in its base frame.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "selfsim/mapping/body_mapper.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/retarget.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/suit_mapping.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {

namespace {

// A learned body map over the file's own channels ("Joint.Xrotation"), positions in metres.
class LearnedMaps {
 public:
  LearnedMaps(const mocap::BvhClip& clip, const std::shared_ptr<const robot::RobotModel>& model,
              const std::vector<std::string>& files, double metres_per_unit)
      : suit_(clip, {}, metres_per_unit) {
    std::vector<std::unique_ptr<mapping::ZoneMapper>> zones;
    for (const auto& f : files) zones.push_back(mapping::load_mapping(f));
    mapper_ = std::make_unique<mapping::BodyMapper>(*model, std::move(zones));
  }
  bool map(double t, std::span<const double> values, mapping::OtherJointState& out) {
    mocap::MocapFrame frame;
    frame.t = t;
    frame.channels = suit_.channels();
    suit_.apply(values, frame.values);
    return mapper_->map(frame, out);
  }
  [[nodiscard]] std::vector<mapping::BodyMapper::ZoneStatus> status() const { return mapper_->status(); }

 private:
  mocap::SuitMapping suit_;
  std::unique_ptr<mapping::BodyMapper> mapper_;
};

}  // namespace

void add_map_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("map", "Map a BVH file onto the robot's joints and write them with its hands and head");
  struct Options {
    std::string bvh, csv, robot = "configs/robots/leo/leo.urdf", up, units = "cm";
    std::vector<std::string> mappers{"retarget"};
    bool left_handed = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->bvh, "The BVH file")->required();
  cmd->add_option("--mapper", o->mappers,
                  "retarget (any humanoid skeleton, no calibration) or mapping files, one per zone (repeatable)")
      ->capture_default_str();
  cmd->add_option("--csv", o->csv, "Write t, the robot's joints and right_hand_x..head_z (m, base frame) per frame");
  cmd->add_option("--robot", o->robot, "The robot's URDF")->capture_default_str();
  cmd->add_option("--up", o->up, "retarget: the file's up axis (x, y, z, -x, -y, -z; default: from the frames)");
  cmd->add_flag("--left-handed", o->left_handed, "retarget: the file's frame is left-handed (mirror it)");
  cmd->add_option("--units", o->units, "Mapping files: the file's length unit (m, cm, mm, inch)")
      ->capture_default_str();
  cmd->callback([o] {
    try {
      const mocap::BvhClip clip = mocap::BvhClip::load(o->bvh);
      const auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::load(o->robot));
      const bool retarget = o->mappers.size() == 1 && o->mappers[0] == "retarget";
      std::unique_ptr<mapping::Retargeter> retargeter;
      std::unique_ptr<LearnedMaps> learned;
      if (retarget) {
        mapping::RetargetOptions options;
        options.up = o->up;
        if (o->left_handed) options.left_handed = true;
        retargeter = std::make_unique<mapping::Retargeter>(clip, model, mapping::RetargetRobot{}, options);
      } else {
        learned = std::make_unique<LearnedMaps>(clip, model, o->mappers, mocap::units_to_metres(o->units));
      }
      mapping::OtherBody body(model, mapping::EffectorLinks{});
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
        const double t = static_cast<double>(f) * clip.frame_time();
        if (retargeter) {
          retargeter->map(clip.frame(f), joints.positions);
          joints.mapped.assign(model->dof(), 1);
        } else if (!learned->map(t, clip.frame(f), joints)) {
          continue;
        }
        joints.time = t;
        ++mapped;
        body.follow(joints, effectors);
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
                << (retarget ? "retargeting" : "the learned maps");
      if (retargeter) {
        const auto& r = retargeter->roles();
        std::cout << " (arms from " << clip.joints()[r.right.shoulder].name << "/" << clip.joints()[r.right.elbow].name
                  << "/" << clip.joints()[r.right.wrist].name << " and " << clip.joints()[r.left.shoulder].name << "/"
                  << clip.joints()[r.left.elbow].name << "/" << clip.joints()[r.left.wrist].name << ")";
      } else {
        for (const auto& z : learned->status()) {
          if (z.dropped > 0)
            std::cout << "\n  zone " << z.zone << ": " << z.dropped << " frames skipped: " << z.last_problem;
        }
      }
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
