#include "services/mapping/map_io.hpp"

#include "common/config.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tiago::mapping {
namespace {

namespace fs = std::filesystem;
using grid::Cell;
using grid::kFree;
using grid::kOccupied;
using grid::kUnknown;

/// A directory of the test's own (pid and test name), removed at the end.
class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              fmt::format("tiago_map_io_test_{}_{}", ::getpid(),
                          ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, std::string_view bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::vector<std::string> file_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

std::string pixels(std::initializer_list<int> values) {
  std::string s;
  for (int v : values) s.push_back(static_cast<char>(static_cast<unsigned char>(v)));
  return s;
}

/// 7 x 4 cells: non-square, so that swapped axes show; every third cell
/// free, occupied or unknown.
grid::OccupancyGrid sample_map() {
  grid::GridInfo info;
  info.resolution = 0.05;
  // The y needs all 17 significant digits to come back unchanged.
  info.origin = {-12.375, -10.0 * (0.1 + 0.2)};
  info.width = 7;
  info.height = 4;
  grid::OccupancyGrid map(info, kFree);
  const std::int8_t cycle[] = {kFree, kOccupied, kUnknown};
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) map[Cell{x, y}] = cycle[(x + 2 * y) % 3];
  return map;
}

constexpr std::string_view kGoodYaml =
    "image: map.pgm\n"
    "resolution: 0.05\n"
    "origin: [-1.0, -2.0, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

TEST(MapIo, GridWithFreeOccupiedAndUnknownCellsRoundTripsExactly) {
  TempDir dir;
  const auto map = sample_map();
  save_map(map, dir.path() / "map.yaml");

  const auto loaded = load_map(dir.path() / "map.yaml");
  EXPECT_EQ(loaded.info.resolution, map.info.resolution);
  EXPECT_EQ(loaded.info.origin.x(), map.info.origin.x());
  EXPECT_EQ(loaded.info.origin.y(), map.info.origin.y());
  EXPECT_EQ(loaded.info.width, map.info.width);
  EXPECT_EQ(loaded.info.height, map.info.height);
  EXPECT_EQ(loaded.data, map.data);
}

TEST(MapIo, PgmTopRowIsTheGridsHighestYRow) {
  TempDir dir;
  grid::GridInfo info;
  info.width = 3;
  info.height = 2;
  grid::OccupancyGrid map(info, kFree);
  map[Cell{0, 0}] = kOccupied;
  map[Cell{2, 0}] = kUnknown;
  map[Cell{2, 1}] = kOccupied;
  save_map(map, dir.path() / "map.yaml");

  EXPECT_EQ(read_bytes(dir.path() / "map.pgm"), "P5\n3 2\n255\n" + pixels({254, 254, 0,     // y = 1
                                                                            0, 254, 205}));  // y = 0
}

TEST(MapIo, WrittenYamlIsTrinaryMapServerYamlNamingTheImageRelatively) {
  TempDir dir;
  save_map(sample_map(), dir.path() / "kitchen.yaml");

  const YAML::Node yaml = YAML::LoadFile((dir.path() / "kitchen.yaml").string());
  EXPECT_EQ(yaml["image"].as<std::string>(), "kitchen.pgm");
  EXPECT_EQ(yaml["mode"].as<std::string>(), "trinary");
  EXPECT_EQ(yaml["resolution"].as<double>(), 0.05);
  ASSERT_EQ(yaml["origin"].size(), 3u);
  EXPECT_EQ(yaml["origin"][2].as<double>(), 0.0);
  EXPECT_EQ(yaml["negate"].as<int>(), 0);
  EXPECT_EQ(yaml["occupied_thresh"].as<double>(), 0.65);
  // The unknown grey 205 is an occupancy of 50/255: a free_thresh above it
  // would make map_server load unknown cells as free.
  EXPECT_LT(yaml["free_thresh"].as<double>(), 50.0 / 255.0);
}

TEST(MapIo, CellsBetweenThresholdsAreWrittenUnknownAndTheRestFreeOrOccupied) {
  TempDir dir;
  grid::GridInfo info;
  info.width = 8;
  info.height = 1;
  grid::OccupancyGrid map(info, kFree);
  map.data = {-1, 0, 25, 26, 64, 65, 100, 127};
  save_map(map, dir.path() / "default.yaml");
  save_map(map, dir.path() / "custom.yaml", MapFileThresholds{.occupied_thresh = 0.5, .free_thresh = 0.1});

  EXPECT_EQ(load_map(dir.path() / "default.yaml").data,
            (std::vector<std::int8_t>{kUnknown, kFree, kFree, kUnknown, kUnknown, kOccupied, kOccupied, kOccupied}));
  EXPECT_EQ(load_map(dir.path() / "custom.yaml").data,
            (std::vector<std::int8_t>{kUnknown, kFree, kUnknown, kUnknown, kOccupied, kOccupied, kOccupied,
                                      kOccupied}));
}

TEST(MapIo, HandWrittenMapServerFilesLoadWithRelativeImageAndNegate) {
  TempDir dir;
  const fs::path yaml = dir.path() / "maps" / "kitchen.yaml";
  write_bytes(yaml,
              "# written by hand\n"
              "image: images/kitchen.pgm\n"
              "resolution: 0.1\n"
              "origin: [-2.0, 1.5, 0.0]\n"
              "negate: 1\n"
              "occupied_thresh: 0.65\n"
              "free_thresh: 0.196\n"
              "some_other_tools_key: 3\n");
  // negate: 1 reads black as free and white as occupied.
  write_bytes(dir.path() / "maps" / "images" / "kitchen.pgm",
              "P5\n# CREATOR: GIMP PNM Filter Version 1.1\n3 2\n255\n" +
                  pixels({0, 254, 128,      // top row, y = 1: free, occupied, unknown (occ 128/255)
                          255, 205, 10}));  // y = 0: occupied, occupied (occ 205/255), free (occ 10/255)

  const auto map = load_map(yaml);
  EXPECT_EQ(map.info.resolution, 0.1);
  EXPECT_EQ(map.info.origin.x(), -2.0);
  EXPECT_EQ(map.info.origin.y(), 1.5);
  EXPECT_EQ(map.info.width, 3);
  EXPECT_EQ(map.info.height, 2);
  EXPECT_EQ(map.data, (std::vector<std::int8_t>{kOccupied, kOccupied, kFree,  // y = 0
                                                kFree, kOccupied, kUnknown}));
}

TEST(MapIo, AsciiPgmLoadsLikeBinary) {
  TempDir dir;
  write_bytes(dir.path() / "map.yaml", kGoodYaml);
  write_bytes(dir.path() / "map.pgm", "P2\n# ascii\n2 2\n255\n0 254\n205\n  250\n");

  EXPECT_EQ(load_map(dir.path() / "map.yaml").data, (std::vector<std::int8_t>{kUnknown, kFree,  // y = 0
                                                                             kOccupied, kFree}));
}

TEST(MapIo, ScaleModeGradesGreysBetweenThresholdsAndRawModeKeepsPixels) {
  TempDir dir;
  write_bytes(dir.path() / "scale.yaml",
              "image: map.pgm\nmode: scale\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.25\n");
  write_bytes(dir.path() / "raw.yaml",
              "image: map.pgm\nmode: raw\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.25\n");
  write_bytes(dir.path() / "map.pgm", "P5\n5 1\n255\n" + pixels({0, 128, 191, 57, 255}));

  // occ = (255 - p) / 255; in between: round(99 * (occ - 0.25) / 0.4).
  // p = 128: occ 0.498 -> 61; p = 191: occ 0.251 -> 0; p = 57: occ 0.776 -> 100.
  EXPECT_EQ(load_map(dir.path() / "scale.yaml").data, (std::vector<std::int8_t>{100, 61, 0, 100, 0}));
  // Raw: the pixel is the value; outside 0..100 it means nothing, so unknown.
  EXPECT_EQ(load_map(dir.path() / "raw.yaml").data, (std::vector<std::int8_t>{0, -1, -1, 57, -1}));
}

TEST(MapIo, MissingYamlKeyThrowsConfigErrorNamingTheKeyAndTheFile) {
  TempDir dir;
  const fs::path yaml = dir.path() / "map.yaml";
  write_bytes(yaml, "image: map.pgm\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  write_bytes(dir.path() / "map.pgm", "P5\n1 1\n255\n" + pixels({254}));

  try {
    load_map(yaml);
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "resolution");
    EXPECT_EQ(e.file(), yaml.string());
    EXPECT_TRUE(contains(e.what(), "resolution"));
    EXPECT_TRUE(contains(e.what(), yaml.string()));
  }
}

TEST(MapIo, BadYamlValuesThrowConfigErrorNamingTheKey) {
  struct Case {
    std::string line;  ///< replaces the key's line in a good YAML
    std::string key;
  };
  const std::vector<Case> cases = {
      {"resolution: 0", "resolution"},
      {"resolution: -0.05", "resolution"},
      {"resolution: fine", "resolution"},
      {"origin: [-1.0, -2.0, 0.5]", "origin"},
      {"origin: [-1.0, -2.0]", "origin"},
      {"origin: 0", "origin"},
      {"negate: 2", "negate"},
      {"image: [a, b]", "image"},
      {"free_thresh: 0.7", "free_thresh"},
      {"occupied_thresh: 1.5", "occupied_thresh"},
      {"mode: fancy", "mode"},
  };
  TempDir dir;
  write_bytes(dir.path() / "map.pgm", "P5\n1 1\n255\n" + pixels({254}));
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    std::string text(kGoodYaml);
    const auto at = text.find(c.key + ":");
    if (at == std::string::npos) {
      text += c.line + "\n";
    } else {
      text.replace(at, text.find('\n', at) - at, c.line);
    }
    const fs::path yaml = dir.path() / "bad.yaml";
    write_bytes(yaml, text);
    try {
      load_map(yaml);
      ADD_FAILURE() << "expected a ConfigError";
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.file(), yaml.string());
    }
  }
}

TEST(MapIo, TruncatedPgmThrowsNamingTheImageFile) {
  TempDir dir;
  write_bytes(dir.path() / "map.yaml", kGoodYaml);
  const fs::path pgm = dir.path() / "map.pgm";
  for (const std::string& bytes : {"P5\n4 3\n255\n" + pixels({254, 254, 0, 0, 205}), std::string("P5\n4 3\n"),
                                   std::string("P2\n2 2\n255\n0 254 205\n")}) {
    SCOPED_TRACE(bytes);
    write_bytes(pgm, bytes);
    try {
      load_map(dir.path() / "map.yaml");
      ADD_FAILURE() << "expected a runtime_error";
    } catch (const config::ConfigError& e) {
      ADD_FAILURE() << "an image problem is not a config error: " << e.what();
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(contains(e.what(), pgm.string()));
      EXPECT_TRUE(contains(e.what(), "truncated"));
    }
  }
}

TEST(MapIo, MissingOrNonPgmImageThrowsNamingTheImageFile) {
  TempDir dir;
  write_bytes(dir.path() / "map.yaml", kGoodYaml);
  const fs::path pgm = dir.path() / "map.pgm";
  try {
    load_map(dir.path() / "map.yaml");
    ADD_FAILURE() << "expected a runtime_error for a missing image";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), pgm.string()));
  }

  for (const std::string& bytes : {std::string("\x89PNG\r\n\x1a\n"), std::string("P5\n1 1\n65535\n\0\0", 15)}) {
    SCOPED_TRACE(bytes.substr(0, 4));
    write_bytes(pgm, bytes);
    try {
      load_map(dir.path() / "map.yaml");
      ADD_FAILURE() << "expected a runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(contains(e.what(), pgm.string()));
    }
  }
}

TEST(MapIo, SavingOverAnExistingPairReplacesItAndLeavesNoTemporaryFiles) {
  TempDir dir;
  const fs::path yaml = dir.path() / "map.yaml";
  save_map(sample_map(), yaml);
  auto second = sample_map();
  second.info.origin = {4.0, 2.0};
  second.data.assign(second.data.size(), kOccupied);
  save_map(second, yaml);

  EXPECT_EQ(file_names(dir.path()), (std::vector<std::string>{"map.pgm", "map.yaml"}));
  const auto loaded = load_map(yaml);
  EXPECT_EQ(loaded.info.origin.x(), 4.0);
  EXPECT_EQ(loaded.data, second.data);
}

TEST(MapIo, SavingIntoAMissingDirectoryThrowsAndLeavesNothingBehind) {
  TempDir dir;
  const fs::path missing = dir.path() / "missing";
  try {
    save_map(sample_map(), missing / "map.yaml");
    FAIL() << "expected a runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), missing.string()));
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(file_names(dir.path()).empty());
}

TEST(MapIo, FailedReplaceThrowsNamingThePathAndRemovesItsTemporaryFile) {
  TempDir dir;
  // A directory where the YAML should go: the PGM is written, the YAML's rename fails.
  fs::create_directory(dir.path() / "map.yaml");
  try {
    save_map(sample_map(), dir.path() / "map.yaml");
    FAIL() << "expected a runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (dir.path() / "map.yaml").string()));
  }
  EXPECT_EQ(file_names(dir.path()), (std::vector<std::string>{"map.pgm", "map.yaml"}));
}

TEST(MapIo, SaveRejectsInconsistentGridsAndThresholds) {
  TempDir dir;
  auto map = sample_map();
  map.data.pop_back();
  EXPECT_THROW(save_map(map, dir.path() / "map.yaml"), std::invalid_argument);
  EXPECT_THROW(save_map(sample_map(), dir.path() / "map.yaml", {.occupied_thresh = 0.2, .free_thresh = 0.3}),
               std::invalid_argument);
  EXPECT_THROW(save_map(sample_map(), dir.path() / "map.pgm"), std::invalid_argument);
  EXPECT_TRUE(file_names(dir.path()).empty());
}

}  // namespace
}  // namespace tiago::mapping
