#include "selfsim/mapping/face_map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"
#include "yaml_file.hpp"

namespace selfsim::mapping {

namespace {

constexpr int kFormatVersion = 1;
const std::string kFile = "the face map file";

template <typename Vector>
void emit_numbers(YAML::Emitter& out, const Vector& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < values.size(); ++i) out << values[i];
  out << YAML::EndSeq;
}

void emit_rows(YAML::Emitter& out, const Eigen::MatrixXd& matrix) {
  out << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) emit_numbers(out, matrix.row(i));
  out << YAML::EndSeq;
}

void emit_names(YAML::Emitter& out, const std::vector<std::string>& names) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& name : names) out << name;
  out << YAML::EndSeq;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool name_list(YamlReader& r, const YAML::Node& root, const std::string& key, std::vector<std::string>& out) {
  if (r.missing(root, key, kFile)) return false;
  const YAML::Node node = YamlReader::field(root, key);
  if (!node.IsSequence() || node.size() == 0) {
    r.problem(node, "'" + key + "' must be a list of names" + YamlReader::found(node));
    return false;
  }
  bool ok = true;
  for (const auto& item : node) {
    std::string name;
    if (!r.string(item, key, kFile, name)) {
      ok = false;
    } else if (name.empty() || contains(out, name)) {
      r.problem(item, "'" + key + "' holds " + (name.empty() ? "an empty name" : "'" + name + "' twice"));
      ok = false;
    } else {
      out.push_back(name);
    }
  }
  return ok;
}

bool number_of(YamlReader& r, const YAML::Node& node, const std::string& where, double& out) {
  try {
    if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
    out = node.as<double>();
    if (std::isfinite(out)) return true;
    r.problem(node, where + " must be a finite number, not " + node.Scalar());
  } catch (const YAML::Exception&) {
    r.problem(node, where + " must be a number" + YamlReader::found(node));
  }
  return false;
}

// model.KEY: `rows` rows of `columns` numbers (a vector when rows is 0: `columns` numbers).
bool numbers(YamlReader& r, const YAML::Node& model, const std::string& key, std::size_t rows,
             const std::string& row_is, std::size_t columns, const std::string& column_is, Eigen::MatrixXd& out) {
  if (r.missing(model, key, "the model")) return false;
  const YAML::Node node = YamlReader::field(model, key);
  const std::string name = "'model." + key + "'";
  const bool vector = rows == 0;
  const std::size_t expected = vector ? columns : rows;
  if (!node.IsSequence() || node.size() != expected) {
    r.problem(node, name + " must be a list of " + std::to_string(expected) + (vector ? " numbers" : " rows") +
                        ", one per " + (vector ? column_is : row_is) + YamlReader::found(node));
    return false;
  }
  out.resize(static_cast<Eigen::Index>(vector ? 1 : rows), static_cast<Eigen::Index>(columns));
  bool ok = true;
  for (std::size_t i = 0; i < (vector ? 1 : rows); ++i) {
    const YAML::Node row = vector ? node : node[i];
    const std::string row_name = vector ? name : "row " + std::to_string(i + 1) + " of " + name;
    if (!row.IsSequence() || row.size() != columns) {
      r.problem(row, row_name + " must be " + std::to_string(columns) + " numbers, one per " + column_is +
                         YamlReader::found(row));
      ok = false;
      continue;
    }
    for (std::size_t k = 0; k < columns; ++k) {
      ok = number_of(r, row[k], "number " + std::to_string(k + 1) + " of " + row_name,
                     out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k))) &&
           ok;
    }
  }
  return ok;
}

}  // namespace

std::string face_map_to_yaml(const FaceRegionMap& map) {
  if (!map.network.trained()) throw Error("the face map of region '" + map.region + "' is not trained");
  const FaceNetwork& n = map.network;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("Face map of region '" + map.region + "' for robot '" + map.robot + "': mapper.face_nn, " +
                       std::to_string(n.hidden()) + " hidden nodes, fitted to " + std::to_string(map.samples) +
                       " samples.\nWritten by selfsim; the format is in systems/mapping/README.md.");
  out << YAML::BeginMap;
  out << YAML::Key << "selfsim_face_map" << YAML::Value << kFormatVersion;
  out << YAML::Key << "robot" << YAML::Value << map.robot;
  out << YAML::Key << "region" << YAML::Value << map.region;
  out << YAML::Key << "points" << YAML::Value;
  emit_names(out, map.points);
  out << YAML::Key << "joints" << YAML::Value;
  emit_names(out, map.joints);
  out << YAML::Key << "hidden" << YAML::Value << n.hidden();
  out << YAML::Key << "samples" << YAML::Value << map.samples;
  out << YAML::Key << "training_rms" << YAML::Value << map.training_rms;
  out << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "hidden_weights" << YAML::Value;
  emit_rows(out, n.hidden_weights());
  out << YAML::Key << "hidden_biases" << YAML::Value;
  emit_numbers(out, n.hidden_biases());
  out << YAML::Key << "output_weights" << YAML::Value;
  emit_rows(out, n.output_weights());
  out << YAML::Key << "output_biases" << YAML::Value;
  emit_numbers(out, n.output_biases());
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) throw Error("cannot write the face map of region '" + map.region + "': " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void save_face_map(const FaceRegionMap& map, const std::filesystem::path& file) {
  if (!map.network.trained()) {
    throw Error("cannot save the face map of region '" + map.region + "' to " + file.string() + ": it is not trained");
  }
  const std::string text = face_map_to_yaml(map);
  detail::write_text_file_atomically(file, text, "the face map file");
}

FaceRegionMap load_face_map(const std::filesystem::path& file, const FaceMapExpectation& expect) {
  return parse_face_map(detail::read_text_file(file, kFile), file.string(), expect);
}

FaceRegionMap parse_face_map(const std::string& yaml, const std::string& source_name,
                             const FaceMapExpectation& expect) {
  YamlReader r(source_name);
  const YAML::Node loaded = detail::load_yaml(yaml, r);
  const YAML::Node& root = loaded;
  if (!root.IsMap()) r.stop(root, "a face map file is a mapping of keys (selfsim_face_map: 1, robot, region...)");
  r.check_map(
      root, kFile,
      {"selfsim_face_map", "robot", "region", "points", "joints", "hidden", "samples", "training_rms", "model"});
  FaceRegionMap map;
  double version = 0.0;
  if (!r.missing(root, "selfsim_face_map", kFile) &&
      r.number(root["selfsim_face_map"], "selfsim_face_map", kFile, version) && version != kFormatVersion) {
    r.problem(root["selfsim_face_map"], "this face map file is of format version " + format_number(version) +
                                            "; this selfsim reads version " + std::to_string(kFormatVersion));
  }
  const bool robot_ok = !r.missing(root, "robot", kFile) && r.string(root["robot"], "robot", kFile, map.robot);
  const bool region_ok = !r.missing(root, "region", kFile) && r.string(root["region"], "region", kFile, map.region);
  const bool points_ok = name_list(r, root, "points", map.points);
  const bool joints_ok = name_list(r, root, "joints", map.joints);
  double hidden = 0.0, samples = 0.0;
  bool hidden_ok = !r.missing(root, "hidden", kFile) && r.number(root["hidden"], "hidden", kFile, hidden);
  if (hidden_ok && (hidden < 1 || hidden != std::floor(hidden) || hidden > 1000)) {
    r.problem(root["hidden"], "'hidden' must be a whole number from 1 to 1000, not " + format_number(hidden));
    hidden_ok = false;
  }
  if (!r.missing(root, "samples", kFile) && r.number(root["samples"], "samples", kFile, samples)) {
    if (samples < 0 || samples != std::floor(samples)) {
      r.problem(root["samples"], "'samples' must be a whole number, not " + format_number(samples));
    }
    map.samples = static_cast<std::size_t>(std::max(0.0, samples));
  }
  if (YamlReader::field(root, "training_rms").IsDefined()) {
    r.number(root["training_rms"], "training_rms", kFile, map.training_rms);
  }
  Eigen::MatrixXd w1, b1, w2, b2;
  bool model_ok = false;
  if (!r.missing(root, "model", kFile) && points_ok && joints_ok && hidden_ok) {
    const YAML::Node model = root["model"];
    if (r.check_map(model, "the model", {"hidden_weights", "hidden_biases", "output_weights", "output_biases"})) {
      const auto h = static_cast<std::size_t>(hidden);
      const std::size_t inputs = 2 * map.points.size(), outputs = map.joints.size();
      model_ok = numbers(r, model, "hidden_weights", h, "hidden node", inputs, "input (x, y of each point)", w1);
      model_ok = numbers(r, model, "hidden_biases", 0, "", h, "hidden node", b1) && model_ok;
      model_ok = numbers(r, model, "output_weights", outputs, "joint", h, "hidden node", w2) && model_ok;
      model_ok = numbers(r, model, "output_biases", 0, "", outputs, "joint", b2) && model_ok;
    }
  }
  if (robot_ok && !expect.robot.empty() && map.robot != expect.robot) {
    r.problem(root["robot"], "this face map was trained for robot '" + map.robot + "', not '" + expect.robot + "'");
  }
  if (region_ok && !expect.region.empty() && map.region != expect.region) {
    r.problem(root["region"], "this face map was trained for region '" + map.region + "', not '" + expect.region + "'");
  }
  r.throw_if_problems();
  if (model_ok) {
    try {
      map.network.restore(w1, b1.row(0).transpose(), w2, b2.row(0).transpose());
    } catch (const Error& e) {
      throw InputError(r.at(root), e.what());
    }
  }
  return map;
}

FaceMapper::FaceMapper(const robot::RobotModel& model, std::vector<FaceRegionMap> maps)
    : maps_(std::move(maps)), dof_count_(model.dof()) {
  if (maps_.empty()) throw Error("the face mapper needs at least one region's map");
  for (const FaceRegionMap& m : maps_) {
    const std::string who = "the face map of region '" + m.region + "'";
    if (m.robot != model.name()) {
      throw Error(who + " was trained for robot '" + m.robot + "', but the robot is '" + model.name() + "'");
    }
    if (std::count_if(maps_.begin(), maps_.end(), [&](const FaceRegionMap& o) { return o.region == m.region; }) > 1) {
      throw Error("region '" + m.region + "' has two face maps: give each region one");
    }
    if (!m.network.trained() || m.network.inputs() != static_cast<Eigen::Index>(2 * m.points.size()) ||
        m.network.outputs() != static_cast<Eigen::Index>(m.joints.size())) {
      throw Error(who + " is not trained for its " + std::to_string(m.points.size()) + " points and " +
                  std::to_string(m.joints.size()) + " joints");
    }
    std::vector<Eigen::Index> dofs;
    for (const auto& joint : m.joints) {
      const auto dof = model.find_dof(joint);
      if (!dof) {
        std::string sentence =
            who + " names joint '" + joint + "', which is not a degree of freedom of " + model.name();
        if (auto near = nearest_name(joint, model.dof_names())) sentence += " (did you mean '" + *near + "'?)";
        throw Error(sentence);
      }
      dofs.push_back(static_cast<Eigen::Index>(*dof));
    }
    dofs_.push_back(std::move(dofs));
    status_.push_back({m.region, 0, 0, ""});
  }
}

bool FaceMapper::map(const mocap::FaceFrame& frame, OtherJointState& out) {
  if (out.positions.size() != static_cast<Eigen::Index>(dof_count_)) {
    out.positions = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof_count_));
  }
  out.mapped.assign(dof_count_, 0);
  skipped_.clear();
  bool any = false;
  for (std::size_t r = 0; r < maps_.size(); ++r) {
    const FaceRegionMap& m = maps_[r];
    std::string problem;
    for (const char* reference : {"nose_tip", "left_eye_inner", "right_eye_inner"}) {
      const auto i = frame.index_of(reference);
      if (!i || *i >= frame.points.size()) {
        problem = "the frame lacks the reference point '" + std::string(reference) + "'";
      } else if (!frame.points[*i].allFinite()) {
        problem = "the reference point '" + std::string(reference) + "' is not finite";
      }
      if (!problem.empty()) break;
    }
    for (std::size_t k = 0; problem.empty() && k < m.points.size(); ++k) {
      const auto i = frame.index_of(m.points[k]);
      if (!i || *i >= frame.points.size()) {
        problem = "the frame lacks point '" + m.points[k] + "'";
      } else if (!frame.points[*i].allFinite()) {
        problem = "point '" + m.points[k] + "' is not finite";
      }
    }
    std::optional<Eigen::VectorXd> x;
    if (problem.empty()) {
      x = normalised_face_points(frame, m.points);
      if (!x) problem = "the eyes' inner corners coincide";
    }
    if (!problem.empty()) {
      ++status_[r].dropped;
      status_[r].last_problem = problem;
      skipped_.push_back(r);
      continue;
    }
    scratch_.resize(static_cast<Eigen::Index>(m.joints.size()));
    m.network.map(*x, scratch_);
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      out.positions[dofs_[r][j]] = scratch_[static_cast<Eigen::Index>(j)];
      out.mapped[static_cast<std::size_t>(dofs_[r][j])] = 1;
    }
    ++status_[r].mapped;
    any = true;
  }
  if (any) {
    out.time = frame.t;
    out.frame = frames_++;
  }
  return any;
}

}  // namespace selfsim::mapping
