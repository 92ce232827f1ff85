#include "selfsim/mapping/mapping_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/mapping/linear_mapper.hpp"
#include "selfsim/mapping/rbf_mapper.hpp"
#include "selfsim/mapping/rbf_residual_mapper.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"
#include "yaml_file.hpp"

namespace selfsim::mapping {

namespace {

constexpr int kFormatVersion = 1;
const std::string kFile = "the mapping file";

// ---- writing ----

template <typename Vector>
void emit_numbers(YAML::Emitter& out, const Vector& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < values.size(); ++i) out << values[i];
  out << YAML::EndSeq;
}

void emit_names(YAML::Emitter& out, const std::vector<std::string>& names) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& name : names) out << name;
  out << YAML::EndSeq;
}

// One row per column of `matrix` (a centre's readings, a centre's weights).
void emit_columns(YAML::Emitter& out, const Eigen::MatrixXd& matrix) {
  out << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < matrix.cols(); ++i) emit_numbers(out, matrix.col(i));
  out << YAML::EndSeq;
}

void emit_model(YAML::Emitter& out, const ZoneMapper& mapper) {
  out << YAML::BeginMap;
  if (const auto* linear = dynamic_cast<const LinearMapper*>(&mapper)) {
    out << YAML::Key << "slopes" << YAML::Value;
    emit_numbers(out, linear->slopes());
    out << YAML::Key << "intercepts" << YAML::Value;
    emit_numbers(out, linear->intercepts());
  } else if (const auto* rbf = dynamic_cast<const RbfMapper*>(&mapper)) {
    out << YAML::Key << "centres" << YAML::Value;
    emit_columns(out, rbf->centres());
    out << YAML::Key << "weights" << YAML::Value;
    emit_columns(out, rbf->weights());
    out << YAML::Key << "affine" << YAML::Value;
    emit_columns(out, rbf->affine().transpose());
  } else if (const auto* residual = dynamic_cast<const RbfResidualMapper*>(&mapper)) {
    out << YAML::Key << "centres" << YAML::Value;
    emit_columns(out, residual->centres());
    out << YAML::Key << "weights" << YAML::Value;
    emit_columns(out, residual->weights());
    out << YAML::Key << "affine" << YAML::Value;
    emit_columns(out, residual->affine().transpose());
  } else {
    throw Error("mapper." + std::string(mapper.kind()) + " cannot be written to a mapping file");
  }
  out << YAML::EndMap;
}

// ---- reading ----

std::string list_of(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A number of a model's matrix; `where` says which ("number 2 of row 3 of 'model.centres'").
bool matrix_number(YamlReader& r, const YAML::Node& node, const std::string& where, double& out) {
  try {
    if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
    const double value = node.as<double>();
    if (!std::isfinite(value)) {
      r.problem(node, where + " must be a finite number, not " + node.Scalar());
      return false;
    }
    out = value;
    return true;
  } catch (const YAML::Exception&) {
    r.problem(node, where + " must be a number" + YamlReader::found(node));
    return false;
  }
}

// model.KEY: a list of rows (`rows` of them, or at least one when 0) of `columns` numbers;
// out is rows x columns.
bool number_rows(YamlReader& r, const YAML::Node& model, const std::string& key, std::size_t rows,
                 const std::string& row_is, std::size_t columns, const std::string& column_is, Eigen::MatrixXd& out) {
  if (r.missing(model, key, "the model")) return false;
  const YAML::Node node = YamlReader::field(model, key);
  const std::string name = "'model." + key + "'";
  if (!node.IsSequence() || node.size() == 0 || (rows > 0 && node.size() != rows)) {
    const std::string count = rows > 0 ? std::to_string(rows) + " rows" : "rows";
    r.problem(node, name + " must be a list of " + count + ", one per " + row_is + YamlReader::found(node));
    return false;
  }
  out.resize(static_cast<Eigen::Index>(node.size()), static_cast<Eigen::Index>(columns));
  bool ok = true;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node row = node[i];
    const std::string row_name = "row " + std::to_string(i + 1) + " of " + name;
    if (!row.IsSequence() || row.size() != columns) {
      r.problem(row, row_name + " must be " + std::to_string(columns) + " numbers, one per " + column_is +
                         YamlReader::found(row));
      ok = false;
      continue;
    }
    for (std::size_t k = 0; k < columns; ++k) {
      double value = 0.0;
      if (matrix_number(r, row[k], "number " + std::to_string(k + 1) + " of " + row_name, value)) {
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = value;
      } else {
        ok = false;
      }
    }
  }
  return ok;
}

// model.KEY: `size` numbers, one per `each_is`.
bool number_list(YamlReader& r, const YAML::Node& model, const std::string& key, std::size_t size,
                 const std::string& each_is, Eigen::VectorXd& out) {
  if (r.missing(model, key, "the model")) return false;
  const YAML::Node node = YamlReader::field(model, key);
  const std::string name = "'model." + key + "'";
  if (!node.IsSequence() || node.size() != size) {
    r.problem(node,
              name + " must be " + std::to_string(size) + " numbers, one per " + each_is + YamlReader::found(node));
    return false;
  }
  out.resize(static_cast<Eigen::Index>(size));
  bool ok = true;
  for (std::size_t i = 0; i < size; ++i) {
    ok = matrix_number(r, node[i], "number " + std::to_string(i + 1) + " of " + name,
                       out[static_cast<Eigen::Index>(i)]) &&
         ok;
  }
  return ok;
}

// A non-empty list of distinct names.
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
    } else if (name.empty()) {
      r.problem(item, "'" + key + "' holds an empty name");
      ok = false;
    } else if (contains(out, name)) {
      r.problem(item, "'" + key + "' names '" + name + "' twice");
      ok = false;
    } else {
      out.push_back(name);
    }
  }
  return ok;
}

bool whole_number(YamlReader& r, const YAML::Node& root, const std::string& key, double lowest, double& out) {
  if (r.missing(root, key, kFile)) return false;
  const YAML::Node node = YamlReader::field(root, key);
  double value = 0.0;
  if (!r.number(node, key, kFile, value)) return false;
  if (value < lowest || value != std::floor(value) || value > 1e12) {
    r.problem(node, "'" + key + "' must be a whole number from " + format_number(lowest) + ", not " + node.Scalar());
    return false;
  }
  out = value;
  return true;
}

bool read_defaults(YamlReader& r, const YAML::Node& root, ZoneLayout& layout) {
  if (r.missing(root, "defaults", kFile)) return false;
  const YAML::Node node = YamlReader::field(root, "defaults");
  if (!node.IsSequence()) {
    r.problem(node, "'defaults' must be a list of {joint, channel, gain, offset}" + YamlReader::found(node));
    return false;
  }
  bool ok = true;
  for (const auto& item : node) {
    const std::string what = "a default";
    if (!r.check_map(item, what, {"joint", "channel", "gain", "offset"})) {
      ok = false;
      continue;
    }
    DefaultPair pair;
    bool item_ok = !r.missing(item, "joint", what) && r.string(item["joint"], "joint", what, pair.joint);
    if (item_ok && !contains(layout.joints, pair.joint)) {
      r.problem(item["joint"], "the default for joint '" + pair.joint + "' names a joint the file's 'joints' lack");
      item_ok = false;
    } else if (item_ok && std::any_of(layout.defaults.begin(), layout.defaults.end(),
                                      [&](const DefaultPair& p) { return p.joint == pair.joint; })) {
      r.problem(item["joint"], "joint '" + pair.joint + "' has a second default");
      item_ok = false;
    }
    const std::string of = item_ok ? "the default of joint '" + pair.joint + "'" : what;
    if (r.missing(item, "channel", of) || !r.string(item["channel"], "channel", of, pair.channel)) {
      item_ok = false;
    } else if (!contains(layout.channels, pair.channel)) {
      r.problem(item["channel"], of + " reads channel '" + pair.channel + "', which the file's 'channels' lack");
      item_ok = false;
    }
    if (r.missing(item, "gain", of) || !r.number(item["gain"], "gain", of, pair.gain)) {
      item_ok = false;
    } else if (pair.gain == 0.0) {
      r.problem(item["gain"], "'gain' of " + of + " must not be 0");
      item_ok = false;
    }
    if (r.missing(item, "offset", of) || !r.number(item["offset"], "offset", of, pair.offset)) item_ok = false;
    if (item_ok) layout.defaults.push_back(pair);
    ok = ok && item_ok;
  }
  if (!ok) return false;
  for (const auto& joint : layout.joints) {
    if (std::none_of(layout.defaults.begin(), layout.defaults.end(),
                     [&](const DefaultPair& p) { return p.joint == joint; })) {
      r.problem(node, "'defaults' gives joint '" + joint + "' no default channel");
      ok = false;
    }
  }
  return ok;
}

bool read_kernel(YamlReader& r, const YAML::Node& root, bool needed, Kernel& kernel) {
  const YAML::Node node = YamlReader::field(root, "kernel");
  if (!node.IsDefined()) return !needed || !r.missing(root, "kernel", kFile);
  const std::string what = "the kernel";
  if (!r.check_map(node, what, {"type", "width", "regularisation"})) return false;
  bool ok = true;
  if (r.missing(node, "type", what)) {
    ok = false;
  } else if (std::string name; !r.string(node["type"], "type", what, name)) {
    ok = false;
  } else {
    try {
      kernel.type = parse_kernel_type(name);
    } catch (const Error& e) {
      r.problem(node["type"], e.what());
      ok = false;
    }
  }
  // A fitted radial-basis map saves the width it used, which is never 0.
  const std::size_t before = r.problems().size();
  r.number_at_least(node, "width", what, kernel.width, 0.0, needed, true);
  r.number_at_least(node, "regularisation", what, kernel.regularisation, 0.0, false, true);
  return ok && r.problems().size() == before;
}

void check_channels(YamlReader& r, const YAML::Node& node, const std::vector<std::string>& file,
                    const std::vector<std::string>& expected) {
  std::vector<std::string> missing, extra;
  for (const auto& c : expected) {
    if (!contains(file, c)) missing.push_back(c);
  }
  for (const auto& c : file) {
    if (!contains(expected, c)) extra.push_back(c);
  }
  if (missing.empty() && extra.empty()) return;
  std::string sentence = "this mapping's channels differ from the suit's:";
  if (!missing.empty()) sentence += " missing " + list_of(missing);
  if (!extra.empty()) sentence += std::string(missing.empty() ? "" : ";") + " extra " + list_of(extra);
  r.problem(node, sentence);
}

}  // namespace

std::string mapping_to_yaml(const ZoneMapper& mapper) {
  if (!mapper.trained())
    throw Error("mapper." + std::string(mapper.kind()) + " is not trained: there is nothing to save");
  const ZoneLayout& layout = mapper.layout();
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // enough to read back every double exactly
  out << YAML::Comment("Body map of zone '" + layout.zone + "' for robot '" + layout.robot + "': mapper." +
                       std::string(mapper.kind()) + ", fitted to " + std::to_string(mapper.samples()) +
                       " babbled poses.\nWritten by selfsim; the format is in systems/mapping/README.md.");
  out << YAML::BeginMap;
  out << YAML::Key << "selfsim_mapping" << YAML::Value << kFormatVersion;
  out << YAML::Key << "robot" << YAML::Value << layout.robot;
  out << YAML::Key << "zone" << YAML::Value << layout.zone;
  out << YAML::Key << "mapper" << YAML::Value << std::string(mapper.kind());
  out << YAML::Key << "channels" << YAML::Value;
  emit_names(out, layout.channels);
  out << YAML::Key << "joints" << YAML::Value;
  emit_names(out, layout.joints);
  out << YAML::Key << "defaults" << YAML::Value << YAML::BeginSeq;
  for (const auto& pair : layout.defaults) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "joint" << YAML::Value << pair.joint << YAML::Key << "channel"
        << YAML::Value << pair.channel << YAML::Key << "gain" << YAML::Value << pair.gain << YAML::Key << "offset"
        << YAML::Value << pair.offset << YAML::EndMap;
  }
  out << YAML::EndSeq;
  const Kernel& kernel = mapper.kernel();
  out << YAML::Key << "kernel" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
      << std::string(kernel_name(kernel.type)) << YAML::Key << "width" << YAML::Value << kernel.width << YAML::Key
      << "regularisation" << YAML::Value << kernel.regularisation << YAML::EndMap;
  out << YAML::Key << "samples" << YAML::Value << mapper.samples();
  out << YAML::Key << "model" << YAML::Value;
  emit_model(out, mapper);
  out << YAML::EndMap;
  if (!out.good()) throw Error("cannot write mapper." + std::string(mapper.kind()) + " as YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void save_mapping(const ZoneMapper& mapper, const std::filesystem::path& file) {
  if (!mapper.trained()) {
    throw Error("cannot save mapper." + std::string(mapper.kind()) + " to " + file.string() + ": it is not trained");
  }
  const std::string text = mapping_to_yaml(mapper);
  detail::write_text_file_atomically(file, text, "the mapping file");
}

std::unique_ptr<ZoneMapper> load_mapping(const std::filesystem::path& file, const MappingExpectation& expect) {
  return parse_mapping(detail::read_text_file(file, "the mapping file"), file.string(), expect);
}

std::unique_ptr<ZoneMapper> parse_mapping(const std::string& yaml, const std::string& source_name,
                                          const MappingExpectation& expect) {
  YamlReader r(source_name);
  const YAML::Node loaded = detail::load_yaml(yaml, r);
  const YAML::Node& root = loaded;  // const: looking a key up never adds it
  if (!root.IsMap()) r.stop(root, "a mapping file is a mapping of keys (selfsim_mapping: 1, robot, zone, mapper...)");
  r.check_map(
      root, kFile,
      {"selfsim_mapping", "robot", "zone", "mapper", "channels", "joints", "defaults", "kernel", "samples", "model"});

  if (double version = 0.0; whole_number(r, root, "selfsim_mapping", 0.0, version) && version != kFormatVersion) {
    r.problem(root["selfsim_mapping"], "this mapping file is of format version " + format_number(version) +
                                           "; this selfsim reads version " + std::to_string(kFormatVersion));
  }

  ZoneLayout layout;
  const bool robot_ok = !r.missing(root, "robot", kFile) && r.string(root["robot"], "robot", kFile, layout.robot);
  const bool zone_ok = !r.missing(root, "zone", kFile) && r.string(root["zone"], "zone", kFile, layout.zone);
  std::string kind;
  bool kind_ok = !r.missing(root, "mapper", kFile) && r.string(root["mapper"], "mapper", kFile, kind);
  if (kind_ok && !contains(mapper_kinds(), kind)) {
    std::string sentence = "'mapper' must be one of " + list_of(mapper_kinds()) + ", not '" + kind + "'";
    if (auto near = nearest_name(kind, mapper_kinds())) sentence += " (did you mean '" + *near + "'?)";
    r.problem(root["mapper"], sentence);
    kind_ok = false;
  }
  const bool channels_ok = name_list(r, root, "channels", layout.channels);
  const bool joints_ok = name_list(r, root, "joints", layout.joints);
  if (channels_ok && joints_ok) read_defaults(r, root, layout);
  Kernel kernel;
  read_kernel(r, root, kind_ok && kind != "linear", kernel);
  double samples = 0.0;
  const bool samples_ok = whole_number(r, root, "samples", 1.0, samples);

  const std::size_t channels = layout.channels.size(), joints = layout.joints.size();
  Eigen::VectorXd slopes, intercepts;
  Eigen::MatrixXd centres, weights, affine;  // rows as in the file
  if (!r.missing(root, "model", kFile) && kind_ok && channels_ok && joints_ok) {
    const YAML::Node model = root["model"];
    const std::string what = "the model of mapper." + kind;
    if (kind == "linear") {
      if (r.check_map(model, what, {"slopes", "intercepts"})) {
        number_list(r, model, "slopes", joints, "joint", slopes);
        number_list(r, model, "intercepts", joints, "joint", intercepts);
      }
    } else if (r.check_map(model, what, {"centres", "weights", "affine"})) {
      if (number_rows(r, model, "centres", 0, "centre", channels, "channel", centres)) {
        number_rows(r, model, "weights", static_cast<std::size_t>(centres.rows()), "centre", joints, "joint", weights);
        if (samples_ok && static_cast<Eigen::Index>(samples) != centres.rows()) {
          r.problem(root["samples"], "'samples' is " + format_number(samples) + " but the model has " +
                                         std::to_string(centres.rows()) + " centres, one per babbled pose");
        }
      }
      number_rows(r, model, "affine", joints, "joint", channels + 1, "channel and the intercept", affine);
    }
  }

  if (robot_ok && !expect.robot.empty() && layout.robot != expect.robot) {
    r.problem(root["robot"], "this mapping was trained for robot '" + layout.robot + "', not '" + expect.robot + "'");
  }
  if (zone_ok && !expect.zone.empty() && layout.zone != expect.zone) {
    r.problem(root["zone"], "this mapping was trained for zone '" + layout.zone + "', not '" + expect.zone + "'");
  }
  if (channels_ok && !expect.channels.empty()) check_channels(r, root["channels"], layout.channels, expect.channels);
  r.throw_if_problems();

  try {
    auto mapper = make_mapper(kind);
    const auto count = static_cast<std::size_t>(samples);
    if (auto* linear = dynamic_cast<LinearMapper*>(mapper.get())) {
      linear->restore(layout, kernel, slopes, intercepts, count);
    } else if (auto* rbf = dynamic_cast<RbfMapper*>(mapper.get())) {
      rbf->restore(layout, kernel, centres.transpose(), weights.transpose(), affine, count);
    } else if (auto* residual = dynamic_cast<RbfResidualMapper*>(mapper.get())) {
      residual->restore(layout, kernel, centres.transpose(), weights.transpose(), affine, count);
    }
    return mapper;
  } catch (const Error& e) {
    throw InputError(r.at(root), e.what());
  }
}

}  // namespace selfsim::mapping
