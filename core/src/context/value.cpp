#include "selfsim/context/value.hpp"

#include <charconv>
#include <cstdio>
#include <ostream>

namespace selfsim {

namespace {

std::string format_double(double value) {
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "?";
  std::string text(buffer, end);
  // Keep doubles recognisable as doubles: 1 -> 1.0 (but not inf, nan or 1e+20).
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";
  return text;
}

std::string quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char hex[8];
          std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += hex;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

}  // namespace

std::ostream& operator<<(std::ostream& out, const ObjectRef& ref) { return out << '@' << ref.id; }

const char* to_string(ValueType type) noexcept {
  switch (type) {
    case ValueType::Bool:
      return "bool";
    case ValueType::Int:
      return "int";
    case ValueType::Double:
      return "double";
    case ValueType::String:
      return "string";
    case ValueType::Vec3:
      return "vec3";
    case ValueType::Object:
      return "object";
  }
  return "?";
}

ValueType type_of(const Value& value) noexcept { return static_cast<ValueType>(value.index()); }

std::string to_string(const Value& value) {
  struct Printer {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_double(d); }
    std::string operator()(const std::string& s) const { return quote(s); }
    std::string operator()(const Eigen::Vector3d& v) const {
      return "[" + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) + "]";
    }
    std::string operator()(const ObjectRef& ref) const { return "@" + ref.id; }
  };
  return std::visit(Printer{}, value);
}

std::string describe(const Value& value) { return to_string(value) + " (" + to_string(type_of(value)) + ")"; }

}  // namespace selfsim

// ValueType follows the order of Value's alternatives (type_of relies on it).
static_assert(std::is_same_v<
              std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::Bool), selfsim::Value>, bool>);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::Int), selfsim::Value>,
                   std::int64_t>);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::Double), selfsim::Value>,
                   double>);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::String), selfsim::Value>,
                   std::string>);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::Vec3), selfsim::Value>,
                   Eigen::Vector3d>);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(selfsim::ValueType::Object), selfsim::Value>,
                   selfsim::ObjectRef>);
static_assert(std::variant_size_v<selfsim::Value> == 6);
