#include "selfsim/guard/pose_csv.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "selfsim/util/nearest.hpp"

namespace selfsim::guard {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Splits on commas, recording each field's 1-based column.
std::vector<std::pair<std::string, int>> split(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t lead = field.find_first_not_of(" \t");
    out.emplace_back(trim(field), static_cast<int>(start + (lead == std::string::npos ? 0 : lead)) + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

PoseTable parse_pose_csv(const std::string& text, const std::string& source, const robot::RobotModel& model) {
  PoseTable table;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<Eigen::Index> index;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto fields = split(line);
    if (!have_header) {
      const auto names = model.dof_names();
      for (const auto& [name, col] : fields) {
        if (name.empty()) throw InputError({source, line_no, col}, "an empty joint name in the header row");
        auto dof = model.find_dof(name);
        if (!dof) {
          std::string msg = "'" + name + "' is not a joint of robot '" + model.name() + "' that can be commanded";
          if (auto j = model.find_joint(name)) {
            const auto& joint = model.joints()[*j];
            msg = "'" + name + "' is a " + (joint.mimic ? std::string("mimic") : std::string(to_string(joint.type))) +
                  " joint; only degrees of freedom can be given";
          } else if (auto near = nearest_name(name, names)) {
            msg += "; did you mean '" + *near + "'?";
          }
          throw InputError({source, line_no, col}, msg);
        }
        for (std::size_t k = 0; k < table.columns.size(); ++k) {
          if (table.columns[k] == name) throw InputError({source, line_no, col}, "joint '" + name + "' is named twice");
        }
        table.columns.push_back(name);
        index.push_back(static_cast<Eigen::Index>(*dof));
      }
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw InputError({source, line_no}, "this row has " + std::to_string(fields.size()) +
                                              " values; the header names " + std::to_string(table.columns.size()) +
                                              " joints");
    }
    Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const auto& [value, col] = fields[k];
      char* end = nullptr;
      errno = 0;
      const double v = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size()) {
        throw InputError({source, line_no, col}, "'" + value + "' is not a number (joint '" + table.columns[k] + "')");
      }
      q[index[k]] = v;
    }
    table.poses.push_back(std::move(q));
    table.lines.push_back(line_no);
  }
  if (!have_header) throw InputError({source}, "the pose file is empty; its first row must name the joints");
  return table;
}

PoseTable read_pose_csv(const std::filesystem::path& file, const robot::RobotModel& model) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot read the pose file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_pose_csv(ss.str(), file.string(), model);
}

}  // namespace selfsim::guard
