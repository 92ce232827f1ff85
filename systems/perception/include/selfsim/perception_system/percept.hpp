// Percept: one node of the percept tree (thesis 1.4.1). Fires in response to one kind of
// input: evaluate() returns a match in [0, 1] and may extract values into the collection
// (a position, a class, a colour name, the lit state). The tree passes the datum to the
// node's children only when the match reaches the node's pass threshold.
//
// PerceptParams: the parameters of one node as written in the tree file, with typed
// getters; every error names the file:line:column of the offending key.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>

#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::perception_system {

class Percept {
 public:
  explicit Percept(std::string name) : name_(std::move(name)) {}
  Percept(const Percept&) = delete;
  Percept& operator=(const Percept&) = delete;
  virtual ~Percept();

  // The match of `datum` in [0, 1]; may write extracted values into `out`.
  [[nodiscard]] virtual double evaluate(const PerceptDatum& datum, PerceptCollection& out) const = 0;
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
};

class PerceptParams {
 public:
  PerceptParams() = default;
  // `values`: a JSON object; `where`: the location of each key; `node`: the node's own.
  PerceptParams(nlohmann::json values, std::map<std::string, SourceLocation> where, SourceLocation node);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key, double fallback) const;
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  [[nodiscard]] bool flag(const std::string& key, bool fallback) const;
  // A two-number list [lo, hi].
  [[nodiscard]] std::pair<double, double> interval(const std::string& key, std::pair<double, double> fallback) const;
  [[nodiscard]] Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback) const;

  // InputError at the key (or the node when the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // Throws InputError for a key no getter asked for, suggesting the nearest asked-for one.
  void check_all_used() const;
  [[nodiscard]] const SourceLocation& node_location() const noexcept { return node_; }

 private:
  const nlohmann::json* find(const std::string& key) const;

  nlohmann::json values_ = nlohmann::json::object();
  std::map<std::string, SourceLocation> where_;
  SourceLocation node_;
  mutable std::set<std::string> used_;
};

}  // namespace selfsim::perception_system
