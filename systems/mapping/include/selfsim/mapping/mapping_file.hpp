// Mapping files: a trained zone map saved as YAML, so that the robot need not babble again
// after a restart. The format is in systems/mapping/README.md; numbers are written with 17
// significant digits, so a loaded map maps every reading exactly as the saved one did.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mapping/zone_mapper.hpp"

namespace selfsim::mapping {

// What the loader checks a mapping file against; an empty field accepts anything.
struct MappingExpectation {
  std::string robot;
  std::string zone;
  // The zone's channels as the caller will read them (the same set, in any order).
  std::vector<std::string> channels;
};

// Writes a trained mapper (atomically: a temporary file beside `file`, then a rename).
// Throws selfsim::Error naming the file when it cannot, or when the mapper is not trained.
void save_mapping(const ZoneMapper& mapper, const std::filesystem::path& file);
// The file's text, as save_mapping writes it.
[[nodiscard]] std::string mapping_to_yaml(const ZoneMapper& mapper);

// Reads a mapping file into a trained mapper of its kind. Throws selfsim::InputError
// holding every problem of the file, one a line, each at its file:line:column.
[[nodiscard]] std::unique_ptr<ZoneMapper> load_mapping(const std::filesystem::path& file,
                                                       const MappingExpectation& expect = {});
// load_mapping of text; `source_name` is the file named in the problems.
[[nodiscard]] std::unique_ptr<ZoneMapper> parse_mapping(const std::string& yaml, const std::string& source_name,
                                                        const MappingExpectation& expect = {});

}  // namespace selfsim::mapping
