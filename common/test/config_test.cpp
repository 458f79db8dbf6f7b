#include "common/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tiago::config {
namespace {

struct Gains {
  double p1{4.0};
  double p2{2.0};
  template <class V> void visit(V& v) {
    v("p1", p1, AtLeast{0.0});
    v("p2", p2, Range{0.0, 10.0});
  }
};

struct Stop {
  std::string name;
  double dwell{0};
  template <class V> void visit(V& v) {
    v("name", name);
    v("dwell", dwell, AtLeast{0.0});
  }
};

struct ServiceConfig {
  int rate_hz{10};
  bool verbose{false};
  std::string planner{"astar"};
  std::vector<double> waypoint{1.0, 2.0};
  Gains gains;
  std::vector<Stop> stops;
  template <class V> void visit(V& v) {
    v("rate_hz", rate_hz, Range{1, 1000});
    v("verbose", verbose);
    v("planner", planner, OneOf{{"astar", "rrtconnect"}});
    v("waypoint", waypoint);
    v("gains", gains);
    v("stops", stops);
  }
};

std::string error_of(const std::string& yaml) {
  try {
    from_string<ServiceConfig>(yaml, "svc.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, AbsentKeysKeepTheirDefaults) {
  auto c = from_string<ServiceConfig>("rate_hz: 50\n");
  EXPECT_EQ(c.rate_hz, 50);
  EXPECT_FALSE(c.verbose);
  EXPECT_EQ(c.planner, "astar");
  EXPECT_DOUBLE_EQ(c.gains.p1, 4.0);
}

TEST(Config, ReadsNestedStructsAndLists) {
  auto c = from_string<ServiceConfig>("gains: {p1: 1.5}\nwaypoint: [0.5, -1, 3]\nplanner: rrtconnect\n");
  EXPECT_DOUBLE_EQ(c.gains.p1, 1.5);
  EXPECT_DOUBLE_EQ(c.gains.p2, 2.0);
  EXPECT_EQ(c.waypoint, (std::vector<double>{0.5, -1, 3}));
  EXPECT_EQ(c.planner, "rrtconnect");
}

TEST(Config, EmptyDocumentGivesDefaults) {
  auto c = from_string<ServiceConfig>("");
  EXPECT_EQ(c.rate_hz, 10);
}

TEST(Config, UnknownKeyNamesFileAndKey) {
  auto e = error_of("rate: 5\n");
  EXPECT_EQ(e.rfind("svc.yaml: rate: unknown key (known keys: ", 0), 0u) << e;
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << "it lists the keys it knows: " << e;
}

TEST(Config, UnknownNestedKeyIsReportedWithItsPath) {
  auto e = error_of("gains: {p3: 1}\n");
  EXPECT_NE(e.find("gains.p3"), std::string::npos) << e;
}

TEST(Config, WrongTypeSaysWhatWasExpected) {
  auto e = error_of("rate_hz: fast\n");
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("an integer"), std::string::npos) << e;
  EXPECT_NE(error_of("rate_hz: 2.5\n").find("an integer"), std::string::npos);
  EXPECT_NE(error_of("verbose: maybe\n").find("boolean"), std::string::npos);
  EXPECT_NE(error_of("gains: 3\n").find("mapping"), std::string::npos);
  EXPECT_NE(error_of("waypoint: 3\n").find("a list"), std::string::npos);
}

TEST(Config, OutOfRangeSaysTheRange) {
  auto e = error_of("rate_hz: 0\n");
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 1000]"), std::string::npos) << e;
  EXPECT_NE(error_of("gains: {p1: -1}\n").find("gains.p1"), std::string::npos);
  EXPECT_NE(error_of("planner: dijkstra\n").find("one of"), std::string::npos);
}

TEST(Config, ListElementErrorsNameTheIndex) {
  auto e = error_of("waypoint: [1, x]\n");
  EXPECT_NE(e.find("waypoint[1]"), std::string::npos) << e;
}

TEST(Config, NumbersThatAreNotFiniteAreRefusedWhateverTheCheck) {
  // .inf is "at least 0" and NaN passes a key without a check: neither is
  // a value any key takes.
  auto e = error_of("gains: {p1: .inf}\n");
  EXPECT_NE(e.find("svc.yaml: gains.p1: expected a finite number, got '.inf'"), std::string::npos) << e;
  e = error_of("waypoint: [1, .nan]\n");
  EXPECT_NE(e.find("waypoint[1]: expected a finite number, got '.nan'"), std::string::npos) << e;
  e = error_of("gains: {p2: -.Inf}\n");
  EXPECT_NE(e.find("gains.p2: expected a finite number"), std::string::npos) << e;
  EXPECT_EQ(from_string<ServiceConfig>("gains: {p1: 1e300}\n").gains.p1, 1e300) << "large but finite";
}

TEST(Config, AnErrorInAListItemNamesTheItem) {
  const auto e = error_of("stops: [{name: a, dwell: 1}, {name: counter, dwell: -1}]\n");
  EXPECT_NE(e.find("stops[1].dwell: expected a value of at least 0, got -1 (in 'counter')"), std::string::npos) << e;
  EXPECT_EQ(error_of("gains: {p1: -1}\n").find("(in"), std::string::npos) << "a mapping that is no list item";
}

TEST(Config, MalformedYamlAndMissingFileAreErrors) {
  EXPECT_NE(error_of("rate_hz: [1, 2\n").find("not valid YAML"), std::string::npos);
  try {
    load<ServiceConfig>("/nonexistent/svc.yaml");
    FAIL() << "no error for a missing file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/svc.yaml");
  }
}

TEST(Config, LoadSectionReadsOneServiceOfAFile) {
  auto path = std::filesystem::temp_directory_path() / "tiago_config_test.yaml";
  {
    std::ofstream f(path);
    f << "navigation:\n  rate_hz: 20\nmapping:\n  rate_hz: 1\n";
  }
  EXPECT_EQ(load_section<ServiceConfig>(path, "navigation").rate_hz, 20);
  EXPECT_EQ(load_section<ServiceConfig>(path, "planning").rate_hz, 10);
  {
    std::ofstream f(path);
    f << "navigation:\n  rate_hz: 5000\n";
  }
  try {
    load_section<ServiceConfig>(path, "navigation");
    FAIL() << "no error for an out-of-range value";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "navigation.rate_hz");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace tiago::config
