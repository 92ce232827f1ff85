// The mapping system's YAML files (mapping files, zones files): the whole text of one, and
// its parse, each failure an InputError at the file (or the mark where the text stops
// being YAML).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::mapping::detail {

// `what` names the kind of file in the error: "the mapping file".
inline std::string read_text_file(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot read " + what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError({file.string()}, "cannot read " + what);
  return text.str();
}

inline YAML::Node load_yaml(const std::string& yaml, const YamlReader& reader) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(reader.at(e.mark), e.msg);
  }
}

}  // namespace selfsim::mapping::detail
