// Errors selfsim reports to its users. Every message is a sentence that names what is
// wrong and where (a file, a file:line:column, a component, a joint).
#pragma once

#include <stdexcept>
#include <string>

namespace selfsim {

// Where something was written: a file and, for text formats, a 1-based line and column.
struct SourceLocation {
  std::string file;
  int line = 0;    // 0: unknown
  int column = 0;  // 0: unknown

  // "file:line:column", "file:line" or "file", as much as is known.
  [[nodiscard]] std::string str() const;
};

// Base of every error selfsim throws on purpose. Its destructor is defined in the core
// (as every subclass's should be), so its vtable and type information live in
// libselfsim_core and not in the plugin that threw it: an exception caught after that
// plugin was unloaded stays valid.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

// Bad input with a known location; what() starts with the location.
class InputError : public Error {
 public:
  InputError(SourceLocation where, const std::string& message);
  ~InputError() override;
  [[nodiscard]] const SourceLocation& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace selfsim
