// Private to the context folder: the list of a ContextTree's open roots (the tree owns
// it; each root holds a weak pointer to it to take itself off the list when it ends), and
// the check of a context name.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim {
class Context;
}

namespace selfsim::detail {

struct RootRegistry {
  std::vector<std::weak_ptr<Context>> roots;  // open roots, in opening order
};

// Throws ContextError if `name` is empty or contains '/'; `where` ends the message's
// first clause (" under 'robot'", or "" for a root).
void validate_context_name(std::string_view name, const std::string& where);

}  // namespace selfsim::detail
