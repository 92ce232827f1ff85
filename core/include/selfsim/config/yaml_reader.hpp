// YamlReader: walks the YAML tree of one file and collects every problem as a sentence
// that starts with the file:line:column it is about, so a reader of a data file (a world,
// a scenario) reports all of a file's mistakes at once, each where it is. Unknown keys are
// reported with the nearest known key. The caller throws once when problems() is not
// empty: report() lists them one a line, throw_if_problems() throws them as an InputError.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim {

// A number as a person wrote it (0.25, not 0.250000).
[[nodiscard]] inline std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  // Where a node was written; a node that is not in the file (a missing key) is the file.
  [[nodiscard]] SourceLocation at(const YAML::Node& node) const {
    return node.IsDefined() ? at(node.Mark()) : SourceLocation{file_, 0, 0};
  }
  // Where a mark is, such as a YAML::Exception's when the text is not YAML.
  [[nodiscard]] SourceLocation at(const YAML::Mark& mark) const {
    if (mark.line < 0) return SourceLocation{file_, 0, 0};
    return SourceLocation{file_, mark.line + 1, mark.column + 1};
  }
  [[nodiscard]] const std::string& file() const { return file_; }

  void problem(const YAML::Node& node, const std::string& sentence) { problem(at(node), sentence); }
  void problem(const SourceLocation& where, const std::string& sentence) {
    if (problems_.empty()) {
      first_where_ = where;
      first_sentence_ = sentence;
    }
    problems_.push_back(where.str() + ": " + sentence);
  }
  [[nodiscard]] const std::vector<std::string>& problems() const { return problems_; }

  // Every problem, one a line: the text of the error a caller throws when there are any.
  [[nodiscard]] std::string report() const {
    std::string text;
    for (const auto& p : problems_) text += (text.empty() ? "" : "\n") + p;
    return text;
  }

  // Throws an InputError holding every problem when there is any: its where() is the
  // first problem's location and its what() is report(), one problem a line.
  void throw_if_problems() const {
    if (!problems_.empty()) throw_problems();
  }

  // Records a mistake that leaves nothing more to check (the root is not a mapping) and
  // throws it with every problem found before it, as throw_if_problems() does.
  [[noreturn]] void stop(const YAML::Node& node, const std::string& sentence) {
    problem(node, sentence);
    throw_problems();
  }

  // "unknown key 'KEY' in WHAT" with the nearest known key, or the list of them.
  [[nodiscard]] static std::string unknown_key(const std::string& key, const std::string& what,
                                               const std::vector<std::string>& known) {
    std::string sentence = "unknown key '" + key + "' in " + what;
    if (auto near = nearest_name(key, known)) {
      sentence += " (did you mean '" + *near + "'?)";
    } else {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      sentence += "; the keys are " + list;
    }
    return sentence;
  }

  // Whether `node` is a mapping; reports its unknown keys (with the nearest known one).
  bool check_map(const YAML::Node& node, const std::string& what, const std::vector<std::string>& known) {
    if (!node.IsMap()) {
      problem(node, what + " must be a mapping (key: value)");
      return false;
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      problem(kv.first, unknown_key(key, what, known));
    }
    return true;
  }

  // A present key's node (a missing or null key yields an invalid node).
  static YAML::Node field(const YAML::Node& map, const std::string& key) {
    YAML::Node value = map[key];
    if (!value || value.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return value;
  }

  bool missing(const YAML::Node& map, const std::string& key, const std::string& what) {
    if (field(map, key).IsDefined()) return false;
    problem(map, what + " has no '" + key + "'");
    return true;
  }

  bool number(const YAML::Node& node, const std::string& key, const std::string& what, double& out) {
    try {
      if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
      const double value = node.as<double>();
      if (!std::isfinite(value)) {
        problem(node, "'" + key + "' of " + what + " must be a finite number, not " + node.Scalar());
        return false;
      }
      out = value;
      return true;
    } catch (const YAML::Exception&) {
      problem(node, "'" + key + "' of " + what + " must be a number" + found(node));
      return false;
    }
  }

  // An optional number, checked against a lower bound (`strict`: must exceed it).
  void number_at_least(const YAML::Node& map, const std::string& key, const std::string& what, double& out,
                       double lower, bool strict, bool required = false) {
    YAML::Node node = field(map, key);
    if (!node.IsDefined()) {
      if (required) missing(map, key, what);
      return;
    }
    double value = 0.0;
    if (!number(node, key, what, value)) return;
    if (strict ? !(value > lower) : !(value >= lower)) {
      const std::string bound = lower == 0.0 ? (strict ? "positive" : "at least 0")
                                             : (strict ? "greater than " : "at least ") + format_number(lower);
      problem(node, "'" + key + "' of " + what + " must be " + bound + ", not " + format_number(value));
      return;
    }
    out = value;
  }

  bool vec3(const YAML::Node& node, const std::string& key, const std::string& what, Eigen::Vector3d& out) {
    if (!node.IsSequence() || node.size() != 3) {
      problem(node, "'" + key + "' of " + what + " must be three numbers [x, y, z]" + found(node));
      return false;
    }
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!number(node[i], key, what, v[static_cast<Eigen::Index>(i)])) return false;
    }
    out = v;
    return true;
  }

  void optional_vec3(const YAML::Node& map, const std::string& key, const std::string& what, Eigen::Vector3d& out,
                     bool required) {
    YAML::Node node = field(map, key);
    if (!node.IsDefined()) {
      if (required) missing(map, key, what);
      return;
    }
    vec3(node, key, what, out);
  }

  bool string(const YAML::Node& node, const std::string& key, const std::string& what, std::string& out) {
    if (!node.IsScalar()) {
      problem(node, "'" + key + "' of " + what + " must be a string" + found(node));
      return false;
    }
    out = node.Scalar();
    return true;
  }

  // An object's name: letters, digits and underscores.
  bool identifier(const YAML::Node& node, const std::string& key, const std::string& what, std::string& out) {
    std::string text;
    if (!string(node, key, what, text)) return false;
    const bool ok = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!ok) {
      problem(node,
              "'" + key + "' of " + what + " must be a name of letters, digits and underscores, not '" + text + "'");
      return false;
    }
    out = text;
    return true;
  }

  void boolean(const YAML::Node& map, const std::string& key, const std::string& what, bool& out) {
    YAML::Node node = field(map, key);
    if (!node.IsDefined()) return;
    try {
      if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
      out = node.as<bool>();
    } catch (const YAML::Exception&) {
      problem(node, "'" + key + "' of " + what + " must be true or false" + found(node));
    }
  }

  static std::string found(const YAML::Node& node) {
    if (node.IsScalar()) return ", not '" + node.Scalar() + "'";
    if (node.IsSequence()) return ", not a list of " + std::to_string(node.size());
    if (node.IsMap()) return ", not a mapping";
    return "";
  }

 private:
  [[noreturn]] void throw_problems() const {
    std::string message = first_sentence_;
    for (std::size_t i = 1; i < problems_.size(); ++i) message += "\n" + problems_[i];
    throw InputError(first_where_, message);
  }

  std::string file_;
  std::vector<std::string> problems_;
  SourceLocation first_where_;
  std::string first_sentence_;
};

}  // namespace selfsim
