// The mapping system's YAML files (mapping files, face maps, zones files): the whole text
// of one, its parse (each failure an InputError at the file, or the mark where the text
// stops being YAML), and a whole file written at once.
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

// Writes `text` beside `file` and renames it over the file, so a reader never sees half of
// one. `what` names the kind of file in the error: "the mapping file".
inline void write_text_file_atomically(const std::filesystem::path& file, const std::string& text,
                                       const std::string& what) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  std::error_code ignored;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write " + what + " " + file.string() + " (cannot create " + temporary.string() + ")");
    out << text;
    out.close();
    if (!out) {
      std::filesystem::remove(temporary, ignored);
      throw Error("cannot write " + what + " " + file.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::filesystem::remove(temporary, ignored);
    throw Error("cannot write " + what + " " + file.string() + ": " + error.message());
  }
}

inline YAML::Node load_yaml(const std::string& yaml, const YamlReader& reader) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(reader.at(e.mark), e.msg);
  }
}

}  // namespace selfsim::mapping::detail
