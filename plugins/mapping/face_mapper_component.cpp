// mapper.face_nn: the learned face map as a component (stage map). It loads one face map
// file per region (each fitted by actions.face_babbling for this robot), maps every
// FaceFrame of `input` through each region's network onto the robot's face joints and
// publishes them on `output` (mapping::OtherJointState: the face joints mapped this frame
// are marked, the rest keep their last value): the latest value and one event per mapped
// frame. With `expressions` (poses of `graph`) it also reads each mapped face as the
// closest non-negative blend of those expressions (`face_expression` events, when the
// strongest changes and every `expression_every` frames). A region whose points a frame
// lacks, or holds a NaN in, is skipped that frame and counted (`face_mapping_dropped`).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mapping/expression_blend.hpp"
#include "selfsim/mapping/face_map.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/util/nearest.hpp"

namespace {

namespace mapping = selfsim::mapping;
using selfsim::ComponentArgs;
using selfsim::Error;
using selfsim::ParamSpec;

class FaceMapperComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::StringList("mappings", {},
                              "Face map files, one per region (relative to the config), written by "
                              "actions.face_babbling for this robot (format in systems/mapping/README.md)"),
        ParamSpec::StringList("regions", {"right_eye_brow", "left_eye_brow", "mouth"},
                              "The robot's face regions: a map of any other region is refused"),
        ParamSpec::String("input", "face", "Channel of the face tracker's FaceFrame readings"),
        ParamSpec::String("output", "human.face_joint_state", "Channel of the person's face in the robot's joints"),
        ParamSpec::Path("graph", "", "The pose graph the expressions are poses of (\"\": no expression reading)"),
        ParamSpec::StringList("expressions", {},
                              "The robot's expressions (poses of graph) each mapped face is read as a blend of"),
        ParamSpec::Int("expression_every", 30, "Emit face_expression at least every Nth mapped frame").range(1, 1e9),
        ParamSpec::Int("report_every", 100,
                       "Emit face_mapping_dropped for the first skipped frame of a region and then every Nth")
            .range(1, 1e9)};
  }

  explicit FaceMapperComponent(const ComponentArgs& args)
      : name_(args.name),
        robot_ref_(args.robot),
        config_dir_(args.config_dir),
        input_(args.params.get_string("input")),
        output_(args.params.get_string("output")),
        graph_file_(args.params.get_string("graph")),
        expression_names_(args.params.get_string_list("expressions")),
        expression_every_(static_cast<std::size_t>(args.params.get_int("expression_every"))),
        report_every_(static_cast<std::size_t>(args.params.get_int("report_every"))) {
    const std::string who = "mapper.face_nn '" + name_ + "'";
    const auto files = args.params.get_string_list("mappings");
    if (files.empty()) throw Error(who + " needs at least one face map file in 'mappings'");
    const auto regions = args.params.get_string_list("regions");
    for (const auto& file : files) {
      std::filesystem::path path(file);
      if (path.is_relative() && !config_dir_.empty()) path = std::filesystem::path(config_dir_) / path;
      auto map = mapping::load_face_map(path);
      if (std::find(regions.begin(), regions.end(), map.region) == regions.end()) {
        std::string sentence = who + ": " + path.string() + " is a face map of region '" + map.region +
                               "', which is not one of this robot's face regions";
        if (auto near = selfsim::nearest_name(map.region, regions)) sentence += " (did you mean '" + *near + "'?)";
        throw Error(sentence);
      }
      files_.push_back(path.string());
      maps_.push_back(std::move(map));
    }
    if (!expression_names_.empty() && graph_file_.empty()) {
      throw Error(who + ": 'expressions' are poses of a pose graph: give its 'graph'");
    }
  }

  void configure(selfsim::Setup& setup) override {
    if (!mapper_) build(setup);
    in_ = setup.consume<selfsim::mocap::FaceFrame>(input_);
    out_ = setup.produce<mapping::OtherJointState>(output_);
  }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& frame : in_.events()) {
      const bool mapped = mapper_->map(frame, joints_);
      report_skipped(tick);
      if (!mapped) continue;
      out_.publish(joints_);
      out_.post(joints_);
      if (!expressions_.empty()) read_expression(tick);
    }
  }

 private:
  void build(selfsim::Setup& setup) {
    const std::string who = "mapper.face_nn '" + name_ + "'";
    auto model = setup.services().get<selfsim::robot::RobotModelCache>()->load(robot_ref_, name_);
    for (std::size_t i = 0; i < maps_.size(); ++i) {
      if (maps_[i].robot != model->name()) {
        throw Error(who + ": " + files_[i] + " is a face map for robot '" + maps_[i].robot + "', but the robot is '" +
                    model->name() + "'");
      }
    }
    mapper_ = std::make_unique<mapping::FaceMapper>(*model, std::move(maps_));
    reported_.assign(mapper_->maps().size(), 0);
    for (std::size_t r = 0; r < mapper_->maps().size(); ++r) {
      face_dofs_.insert(face_dofs_.end(), mapper_->dofs(r).begin(), mapper_->dofs(r).end());
    }
    if (expression_names_.empty()) return;
    const auto graph = selfsim::motor_system::PoseGraph::load(graph_file_, *model);
    for (const auto& name : expression_names_) {
      const auto pose = graph.find_pose(name);
      if (!pose || graph.poses()[*pose].blended()) {
        throw Error(who + ": the expression '" + name + "' is not a fixed pose of " + graph_file_);
      }
      mapping::Expression e{name, Eigen::VectorXd(static_cast<Eigen::Index>(face_dofs_.size()))};
      for (std::size_t k = 0; k < face_dofs_.size(); ++k) {
        e.joints[static_cast<Eigen::Index>(k)] = graph.poses()[*pose].configuration[face_dofs_[k]];
      }
      expressions_.push_back(std::move(e));
    }
    face_.resize(static_cast<Eigen::Index>(face_dofs_.size()));
  }

  void read_expression(selfsim::TickContext& tick) {
    for (std::size_t k = 0; k < face_dofs_.size(); ++k)
      face_[static_cast<Eigen::Index>(k)] = joints_.positions[face_dofs_[k]];
    const auto blend = mapping::blend_expressions(expressions_, face_);
    ++since_expression_;
    if (blend.strongest() == strongest_ && since_expression_ < expression_every_) return;
    since_expression_ = 0;
    strongest_ = blend.strongest();
    nlohmann::json weights = nlohmann::json::object();
    for (const auto& [name, w] : blend.weights) weights[name] = w;
    tick.emit("face_expression", {{"strongest", strongest_}, {"weights", weights}, {"rms", blend.rms}});
  }

  void report_skipped(selfsim::TickContext& tick) {
    for (std::size_t r : mapper_->skipped()) {
      if (reported_[r]++ % report_every_ != 0) continue;
      const auto& s = mapper_->status()[r];
      tick.emit("face_mapping_dropped",
                {{"region", s.region}, {"problem", s.last_problem}, {"dropped", s.dropped}, {"mapped", s.mapped}});
    }
  }

  std::string name_;
  selfsim::RobotModelRef robot_ref_;
  std::string config_dir_, input_, output_, graph_file_;
  std::vector<std::string> expression_names_;
  std::size_t expression_every_, report_every_;
  std::vector<std::string> files_;
  std::vector<mapping::FaceRegionMap> maps_;  // until configure() builds the mapper
  std::unique_ptr<mapping::FaceMapper> mapper_;
  std::vector<std::size_t> reported_;
  std::vector<Eigen::Index> face_dofs_;
  std::vector<mapping::Expression> expressions_;
  Eigen::VectorXd face_;
  std::string strongest_;
  std::size_t since_expression_ = 0;
  mapping::OtherJointState joints_;
  selfsim::Subscriber<selfsim::mocap::FaceFrame> in_;
  selfsim::Publisher<mapping::OtherJointState> out_;
};

}  // namespace

void register_face_mapper(selfsim::PluginRegistrar& registrar);
void register_face_mapper(selfsim::PluginRegistrar& registrar) {
  registrar.add<FaceMapperComponent>(
      "mapper.face_nn", "Face map, the thesis's: one small network per face region from the tracker's points");
}
