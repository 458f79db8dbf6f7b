#include "services/bt/ports.hpp"

#include <gtest/gtest.h>

#include <any>

namespace tiago::bt {
namespace {

/// A type of the user's with literals: "x;y;theta".
struct Pose2 {
  double x_m{0}, y_m{0}, theta_rad{0};
};

/// A type without literals.
struct Grid {};

}  // namespace

template <>
struct FromString<Pose2> {
  static Pose2 convert(std::string_view text) {
    const auto v = FromString<std::vector<double>>::convert(text);
    if (v.size() != 3) throw std::invalid_argument("expected x;y;theta, got '" + std::string(text) + "'");
    return {v[0], v[1], v[2]};
  }
};

namespace {

TEST(FromString, ConvertsTheBuiltInTypes) {
  EXPECT_EQ(FromString<int>::convert(" 42 "), 42);
  EXPECT_EQ(FromString<int>::convert("-1"), -1);
  EXPECT_EQ(FromString<double>::convert("0.25"), 0.25);
  EXPECT_EQ(FromString<double>::convert("1e-3"), 1e-3);
  EXPECT_TRUE(FromString<bool>::convert("true"));
  EXPECT_FALSE(FromString<bool>::convert("0"));
  EXPECT_EQ(FromString<std::string>::convert(" a b "), " a b ");
  EXPECT_EQ(FromString<std::vector<double>>::convert("1.5;-2"), (std::vector<double>{1.5, -2}));
  EXPECT_EQ(FromString<std::vector<double>>::convert("1, 2, 3"), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(FromString<std::vector<double>>::convert("").empty());
}

TEST(FromString, RejectsWhatIsNotOfTheType) {
  EXPECT_THROW(FromString<int>::convert("4.5"), std::invalid_argument);
  EXPECT_THROW(FromString<int>::convert(""), std::invalid_argument);
  EXPECT_THROW(FromString<int>::convert("99999999999"), std::invalid_argument);
  EXPECT_THROW(FromString<double>::convert("fast"), std::invalid_argument);
  EXPECT_THROW(FromString<double>::convert("1.0m"), std::invalid_argument);
  EXPECT_THROW(FromString<bool>::convert("yes"), std::invalid_argument);
  EXPECT_THROW(FromString<std::vector<double>>::convert("1;;2"), std::invalid_argument);
  EXPECT_THROW(FromString<std::vector<double>>::convert("1;x"), std::invalid_argument);
}

TEST(Ports, DeclareTypeDirectionDefaultAndConversion) {
  const PortInfo required = input_port<double>("speed", "m/s");
  EXPECT_TRUE(required.required());
  EXPECT_EQ(required.type, std::type_index(typeid(double)));
  EXPECT_EQ(std::any_cast<double>(required.from_string("0.5")), 0.5);

  const PortInfo optional = input_port<int>("tries", 3, "attempts");
  EXPECT_FALSE(optional.required());
  EXPECT_EQ(std::any_cast<int>(optional.default_value), 3);

  EXPECT_FALSE(output_port<int>("count").required());
  EXPECT_TRUE(bidirectional_port<int>("count").required());

  const PortInfo pose = input_port<Pose2>("goal");
  EXPECT_EQ(std::any_cast<Pose2>(pose.from_string("1;2;0.5")).theta_rad, 0.5);
  EXPECT_FALSE(input_port<Grid>("map").from_string);  // only {key}s
}

TEST(Ports, RecognisesBlackboardReferences) {
  EXPECT_TRUE(is_blackboard_reference("{goal}"));
  EXPECT_TRUE(is_blackboard_reference("{=}"));
  EXPECT_FALSE(is_blackboard_reference("goal"));
  EXPECT_FALSE(is_blackboard_reference("{goal"));
  EXPECT_FALSE(is_blackboard_reference("{"));
}

TEST(Ports, TypeNamesAreReadable) {
  EXPECT_EQ(type_name<double>(), "double");
  EXPECT_EQ(type_name<std::string>(), "std::string");
  EXPECT_EQ(type_name<std::vector<double>>(), "std::vector<double>");
  EXPECT_EQ(type_name<Pose2>(), "tiago::bt::(anonymous namespace)::Pose2");
}

}  // namespace
}  // namespace tiago::bt
