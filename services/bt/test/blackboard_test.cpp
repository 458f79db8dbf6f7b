#include "services/bt/blackboard.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tiago::bt {
namespace {

/// The blackboard values of the mission are types of their own.
struct Detection {
  std::string label;
  double x_m{0}, y_m{0}, z_m{0};
};

/// The message of the std::runtime_error that `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Blackboard, HoldsValuesOfAnyTypeByKey) {
  Blackboard bb;
  bb.set("waypoints", std::vector<std::vector<double>>{{1, 2}, {3, 4}});
  bb.set("current_jar", Detection{"honey", 1.0, 0.5, 0.9});
  bb.set<std::string>("room", "kitchen");
  EXPECT_EQ(bb.get<std::vector<std::vector<double>>>("waypoints").size(), 2u);
  EXPECT_EQ(bb.get<Detection>("current_jar").label, "honey");
  EXPECT_EQ(bb.get<std::string>("room"), "kitchen");
  bb.set("current_jar", Detection{"jam", 0, 0, 0});
  EXPECT_EQ(bb.get<Detection>("current_jar").label, "jam");
  EXPECT_EQ(bb.local_keys(), (std::vector<std::string>{"current_jar", "room", "waypoints"}));
  bb.erase("room");
  EXPECT_FALSE(bb.has("room"));
}

TEST(Blackboard, MissingKeyIsAClearError) {
  Blackboard bb;
  EXPECT_EQ(error_of([&] { bb.get<double>("speed"); }), "blackboard key 'speed' is not set");
  EXPECT_EQ(bb.get_optional<double>("speed"), std::nullopt);
}

TEST(Blackboard, WrongTypeIsAClearError) {
  Blackboard bb;
  bb.set("speed", 0.5);
  EXPECT_EQ(error_of([&] { bb.get<int>("speed"); }), "blackboard key 'speed' holds double, not int");
  EXPECT_EQ(error_of([&] { bb.get_optional<std::string>("speed"); }),
            "blackboard key 'speed' holds double, not std::string");
  // A key keeps its type: a typo'd reuse of a key is caught.
  EXPECT_EQ(error_of([&] { bb.set<std::string>("speed", "fast"); }),
            "blackboard key 'speed' holds double, cannot set it to std::string");
  EXPECT_EQ(bb.get<double>("speed"), 0.5);
  EXPECT_NE(error_of([&] { bb.get<Detection>("speed"); }).find("not tiago::bt::(anonymous namespace)::Detection"),
            std::string::npos);
}

TEST(Blackboard, RemappedKeysLiveInTheParent) {
  auto parent = std::make_shared<Blackboard>();
  parent->set<std::string>("current_jar", "honey");
  Blackboard child(parent, {{"jar", "current_jar"}, {"result", "picked"}}, false);
  EXPECT_EQ(child.get<std::string>("jar"), "honey");
  child.set<std::string>("result", "ok");
  EXPECT_EQ(parent->get<std::string>("picked"), "ok");
  child.set("local", 1);
  EXPECT_FALSE(parent->has("local"));
  EXPECT_FALSE(child.has("current_jar"));  // only through its remapped name
  EXPECT_EQ(error_of([&] { child.get<int>("result"); }),
            "blackboard key 'result' (remapped to 'picked' in a parent tree) holds std::string, not int");
}

TEST(Blackboard, AutoremapSharesAllButPrivateAndLocalKeys) {
  auto parent = std::make_shared<Blackboard>();
  parent->set("speed", 0.3);
  Blackboard child(parent, {}, true, {{"goal", std::any(std::string("1;2"))}});
  EXPECT_EQ(child.get<double>("speed"), 0.3);
  child.set("written", 7);
  EXPECT_EQ(parent->get<int>("written"), 7);
  child.set("_private", 1);
  EXPECT_FALSE(parent->has("_private"));
  EXPECT_EQ(child.get<std::string>("goal"), "1;2");
  EXPECT_FALSE(parent->has("goal"));
}

TEST(Blackboard, RemappingNeedsAParent) {
  EXPECT_THROW(Blackboard(nullptr, {}, true), std::invalid_argument);
}

}  // namespace
}  // namespace tiago::bt
