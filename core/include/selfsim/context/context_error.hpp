// The error the Context Tree throws: a missing key, a value of the wrong type, use of a
// context that has ended, a bad name. The message names the context's path and the key.
#pragma once

#include <string>

#include "selfsim/util/error.hpp"

namespace selfsim {

class ContextError : public Error {
 public:
  using Error::Error;
};

}  // namespace selfsim
