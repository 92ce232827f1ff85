// Values of the Context Tree: conversion from C++ values and conversion to text.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string_view>

#include "selfsim/context/value.hpp"

namespace selfsim {
namespace {

TEST(ContextValue, MakeValuePicksTheAlternative) {
  EXPECT_EQ(type_of(make_value(true)), ValueType::Bool);
  EXPECT_EQ(type_of(make_value(3)), ValueType::Int);
  EXPECT_EQ(type_of(make_value(std::uint8_t{7})), ValueType::Int);
  EXPECT_EQ(type_of(make_value(-3L)), ValueType::Int);
  EXPECT_EQ(type_of(make_value(0.5)), ValueType::Double);
  EXPECT_EQ(type_of(make_value(0.5F)), ValueType::Double);
  EXPECT_EQ(type_of(make_value("text")), ValueType::String);
  EXPECT_EQ(type_of(make_value(std::string_view("text"))), ValueType::String);
  EXPECT_EQ(type_of(make_value(std::string("text"))), ValueType::String);
  EXPECT_EQ(type_of(make_value(Eigen::Vector3d(1, 2, 3))), ValueType::Vec3);
  EXPECT_EQ(type_of(make_value(ObjectRef{"button_1"})), ValueType::Object);
  EXPECT_EQ(type_of(make_value(Value{2.0})), ValueType::Double);
}

TEST(ContextValue, MakeValueKeepsTheContent) {
  EXPECT_EQ(std::get<std::int64_t>(make_value(-42)), -42);
  EXPECT_EQ(std::get<double>(make_value(0.25F)), 0.25);
  EXPECT_EQ(std::get<std::string>(make_value("abc")), "abc");
  const Eigen::Vector3d a(1, 2, 3);
  const Eigen::Vector3d b(0.5, 0.5, 0.5);
  EXPECT_EQ(std::get<Eigen::Vector3d>(make_value(a + b)), Eigen::Vector3d(1.5, 2.5, 3.5));  // an expression
  EXPECT_EQ(std::get<ObjectRef>(make_value(ObjectRef{"lock_2"})).id, "lock_2");
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(std::get<std::int64_t>(make_value(static_cast<std::uint64_t>(big))), big);
}

TEST(ContextValue, UnsignedTooLargeForInt64Throws) {
  const std::uint64_t too_big = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + 1;
  EXPECT_THROW((void)make_value(too_big), ContextError);
}

TEST(ContextValue, DynamicEigenVectorMustHaveThreeElements) {
  Eigen::VectorXd three(3);
  three << 1, 2, 3;
  EXPECT_EQ(std::get<Eigen::Vector3d>(make_value(three)), Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW((void)make_value(Eigen::VectorXd(4)), ContextError);
}

TEST(ContextValue, TypeNames) {
  EXPECT_STREQ(to_string(ValueType::Bool), "bool");
  EXPECT_STREQ(to_string(ValueType::Int), "int");
  EXPECT_STREQ(to_string(ValueType::Double), "double");
  EXPECT_STREQ(to_string(ValueType::String), "string");
  EXPECT_STREQ(to_string(ValueType::Vec3), "vec3");
  EXPECT_STREQ(to_string(ValueType::Object), "object");
}

TEST(ContextValue, ToString) {
  EXPECT_EQ(to_string(Value{true}), "true");
  EXPECT_EQ(to_string(Value{false}), "false");
  EXPECT_EQ(to_string(Value{std::int64_t{-42}}), "-42");
  EXPECT_EQ(to_string(Value{0.5}), "0.5");
  EXPECT_EQ(to_string(Value{1.0}), "1.0");
  EXPECT_EQ(to_string(Value{0.1}), "0.1");
  EXPECT_EQ(to_string(Value{1e20}), "1e+20");
  EXPECT_EQ(to_string(Value{std::numeric_limits<double>::infinity()}), "inf");
  EXPECT_EQ(to_string(Value{std::string("say \"hi\"\n\\")}), R"("say \"hi\"\n\\")");
  EXPECT_EQ(to_string(Value{std::string("\x01")}), R"("\x01")");
  EXPECT_EQ(to_string(Value{Eigen::Vector3d(1, 2.5, -3)}), "[1.0, 2.5, -3.0]");
  EXPECT_EQ(to_string(Value{ObjectRef{"button_1"}}), "@button_1");
}

TEST(ContextValue, DoublesPrintExactly) {
  const double value = 0.1 + 0.2;  // 0.30000000000000004
  EXPECT_EQ(std::stod(to_string(Value{value})), value);
}

TEST(ContextValue, Describe) {
  EXPECT_EQ(describe(Value{0.5}), "0.5 (double)");
  EXPECT_EQ(describe(Value{ObjectRef{"door_1"}}), "@door_1 (object)");
  EXPECT_EQ(describe(Value{std::string("x")}), "\"x\" (string)");
}

TEST(ContextValue, ObjectRefEquality) {
  EXPECT_EQ(ObjectRef{"a"}, ObjectRef{"a"});
  EXPECT_NE(ObjectRef{"a"}, ObjectRef{"b"});
  EXPECT_EQ(make_value(ObjectRef{"a"}), Value{ObjectRef{"a"}});
}

}  // namespace
}  // namespace selfsim
