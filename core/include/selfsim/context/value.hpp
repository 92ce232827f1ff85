// The values a Context Tree holds: bool, int (64-bit), double, string, 3-vector and a
// reference to a world object (a belief). Parameters of actions, conditions and
// percepts are passed this way ("target" = @button_1, "speed" = 0.4).
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "selfsim/context/context_error.hpp"

namespace selfsim {

// Names one object of the world model (a belief) by its id. A small value: it does
// not keep the object alive and says nothing about whether the object still exists.
struct ObjectRef {
  std::string id;

  friend bool operator==(const ObjectRef&, const ObjectRef&) = default;
};

std::ostream& operator<<(std::ostream& out, const ObjectRef& ref);

// One value of a context. The order of the alternatives is fixed (ValueType follows it).
using Value = std::variant<bool, std::int64_t, double, std::string, Eigen::Vector3d, ObjectRef>;

enum class ValueType { Bool, Int, Double, String, Vec3, Object };

// "bool", "int", "double", "string", "vec3", "object".
[[nodiscard]] const char* to_string(ValueType type) noexcept;
[[nodiscard]] ValueType type_of(const Value& value) noexcept;

// The C++ types a context stores, exactly (get<T> and try_get<T> take one of these).
template <typename T>
concept ContextValueType = std::same_as<T, bool> || std::same_as<T, std::int64_t> || std::same_as<T, double> ||
    std::same_as<T, std::string> || std::same_as<T, Eigen::Vector3d> || std::same_as<T, ObjectRef>;

template <ContextValueType T>
[[nodiscard]] constexpr ValueType value_type_of() noexcept {
  if constexpr (std::same_as<T, bool>)
    return ValueType::Bool;
  else if constexpr (std::same_as<T, std::int64_t>)
    return ValueType::Int;
  else if constexpr (std::same_as<T, double>)
    return ValueType::Double;
  else if constexpr (std::same_as<T, std::string>)
    return ValueType::String;
  else if constexpr (std::same_as<T, Eigen::Vector3d>)
    return ValueType::Vec3;
  else
    return ValueType::Object;
}

// A value as text, for logs and dumps: true, 42, 0.5, 1.0, "text" (quoted, escaped),
// [1.0, 2.0, 3.0], @button_1. Doubles print the shortest form that reads back exactly.
[[nodiscard]] std::string to_string(const Value& value);
// The value and its type: "0.5 (double)".
[[nodiscard]] std::string describe(const Value& value);

namespace detail {
template <typename T>
inline constexpr bool always_false = false;
}

// Turns a C++ value into a Value: any integer becomes an int (an unsigned one too large
// for int64 throws ContextError), float becomes double, anything string-like becomes a
// string, any fixed 3-vector Eigen expression becomes a vec3.
template <typename T>
[[nodiscard]] Value make_value(T&& input) {
  using D = std::remove_cvref_t<T>;
  if constexpr (std::same_as<D, Value>) {
    return std::forward<T>(input);
  } else if constexpr (std::same_as<D, bool>) {
    return Value{std::in_place_type<bool>, input};
  } else if constexpr (std::integral<D>) {
    if constexpr (std::is_unsigned_v<D> && sizeof(D) >= sizeof(std::int64_t)) {
      if (input > static_cast<D>(std::numeric_limits<std::int64_t>::max())) {
        throw ContextError("the integer " + std::to_string(input) + " does not fit a context int (int64)");
      }
    }
    return Value{std::in_place_type<std::int64_t>, static_cast<std::int64_t>(input)};
  } else if constexpr (std::floating_point<D>) {
    return Value{std::in_place_type<double>, static_cast<double>(input)};
  } else if constexpr (std::same_as<D, ObjectRef>) {
    return Value{std::in_place_type<ObjectRef>, std::forward<T>(input)};
  } else if constexpr (std::same_as<D, std::string>) {
    return Value{std::in_place_type<std::string>, std::forward<T>(input)};
  } else if constexpr (std::convertible_to<const D&, std::string_view>) {
    return Value{std::in_place_type<std::string>, std::string(std::string_view(input))};
  } else if constexpr (std::is_base_of_v<Eigen::EigenBase<D>, D>) {
    static_assert(D::SizeAtCompileTime == 3 || D::SizeAtCompileTime == Eigen::Dynamic,
                  "a context vector value has exactly 3 elements");
    if constexpr (D::SizeAtCompileTime == Eigen::Dynamic) {
      if (input.size() != 3) {
        throw ContextError("a context vector value has 3 elements, this one has " + std::to_string(input.size()));
      }
    }
    return Value{std::in_place_type<Eigen::Vector3d>, Eigen::Vector3d(input)};
  } else {
    static_assert(detail::always_false<D>,
                  "a context value is a bool, integer, floating point number, string, 3-vector or ObjectRef");
  }
}

}  // namespace selfsim
