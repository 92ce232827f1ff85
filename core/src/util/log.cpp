#include "selfsim/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "selfsim/util/error.hpp"

namespace selfsim {

spdlog::logger& log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto l = spdlog::stderr_color_mt("selfsim");
    l->set_pattern("[%^%l%$] %v");
    l->set_level(spdlog::level::info);
    return l;
  }();
  return *logger;
}

void set_log_level(const std::string& level) {
  auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw Error("unknown log level '" + level + "'; use trace, debug, info, warn, error, critical or off");
  }
  log().set_level(parsed);
}

}  // namespace selfsim
