// selfsim's logger (spdlog), shared by the core and every plugin. Messages go to
// stderr; `--log-level` sets the level.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace selfsim {

[[nodiscard]] spdlog::logger& log();
// "trace", "debug", "info", "warn", "error", "critical" or "off"; throws selfsim::Error otherwise.
void set_log_level(const std::string& level);

}  // namespace selfsim
