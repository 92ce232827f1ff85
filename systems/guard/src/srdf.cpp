#include "selfsim/guard/srdf.hpp"

#include <fstream>
#include <regex>
#include <sstream>

namespace selfsim::guard {

AllowedCollisions parse_srdf_disabled_collisions(const std::string& text, const std::string& source) {
  // Blank out comments (keeping newlines, so line numbers stay right).
  std::string t = text;
  for (std::size_t pos = t.find("<!--"); pos != std::string::npos; pos = t.find("<!--", pos)) {
    std::size_t end = t.find("-->", pos + 4);
    if (end == std::string::npos) throw InputError({source}, "an SRDF comment is never closed");
    for (std::size_t i = pos; i < end + 3; ++i) {
      if (t[i] != '\n') t[i] = ' ';
    }
    pos = end + 3;
  }
  AllowedCollisions out;
  static const std::regex attr(R"re(([A-Za-z_][\w.-]*)\s*=\s*("([^"]*)"|'([^']*)'))re");
  const std::string tag = "<disable_collisions";
  for (std::size_t pos = t.find(tag); pos != std::string::npos; pos = t.find(tag, pos + 1)) {
    const std::size_t end = t.find('>', pos);
    const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    if (end == std::string::npos) throw InputError({source, line}, "a <disable_collisions> element is never closed");
    const std::string body = t.substr(pos + tag.size(), end - pos - tag.size());
    std::string link1, link2, reason;
    for (std::sregex_iterator it(body.begin(), body.end(), attr), stop; it != stop; ++it) {
      const std::string name = (*it)[1];
      const std::string value = (*it)[3].matched ? (*it)[3].str() : (*it)[4].str();
      if (name == "link1") link1 = value;
      if (name == "link2") link2 = value;
      if (name == "reason") reason = value;
    }
    if (link1.empty() || link2.empty()) {
      throw InputError({source, line}, "a <disable_collisions> element needs link1 and link2");
    }
    out.add(link1, link2, "srdf:" + (reason.empty() ? std::string("unspecified") : reason));
  }
  return out;
}

AllowedCollisions load_srdf_disabled_collisions(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot read the SRDF file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_srdf_disabled_collisions(ss.str(), file.string());
}

}  // namespace selfsim::guard
