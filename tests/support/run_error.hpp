// Test support: what goes wrong in a whole run of a config, as the sentences a user reads.
#pragma once

#include <exception>
#include <string>
#include <utility>

#include "events.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::test_support {

// The error a run stops with (a ValidationError with each of its problems on a line of
// its own), or the component_failed errors it goes on with, one a line; "no error" if
// the run had neither.
inline std::string run_error(Config config) {
  EventLog log;
  log.keep_in_memory();
  try {
    Runtime runtime(std::move(config), log);
    runtime.run();
    std::string failures;
    for (const auto& e : of_type(log.events(), "component_failed")) {
      failures += e.payload["error"].get<std::string>() + "\n";
    }
    if (!failures.empty()) return failures;
  } catch (const std::exception& e) {
    std::string text = e.what();
    if (const auto* v = dynamic_cast<const ValidationError*>(&e)) {
      for (const auto& p : v->problems()) text += "\n" + p;
    }
    return text;
  }
  return "no error";
}

}  // namespace selfsim::test_support
