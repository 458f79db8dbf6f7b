#include "services/mapping/mapping_config.hpp"

#include "common/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace tiago::mapping {
namespace {

class MappingConfigFile : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(file_); }
  std::string write(const std::string& yaml) {
    std::ofstream(file_) << yaml;
    return file_.string();
  }
  std::filesystem::path file_ =
      std::filesystem::temp_directory_path() / ("mapping_config_" + std::to_string(::getpid()) + ".yaml");
};

TEST_F(MappingConfigFile, APassMarginAboveTheMarginIsRefusedNamingTheKey) {
  const auto bad = write("margin: 0.05\npass_margin: 0.06\n");
  try {
    load_mapping_config(bad);
    ADD_FAILURE() << "a pass-only band wider than the margin was loaded";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "pass_margin");
    EXPECT_EQ(e.file(), bad);
    EXPECT_NE(std::string(e.what()).find("must be at most margin (0.05)"), std::string::npos) << e.what();
  }
  const auto c = load_mapping_config(write("margin: 0.05\npass_margin: 0.05\n"));
  EXPECT_DOUBLE_EQ(c.pass_margin, 0.05) << "equal to the margin: no band, and allowed";
}

TEST_F(MappingConfigFile, NoFileGivesTheDefaults) {
  const auto c = load_mapping_config("");
  EXPECT_DOUBLE_EQ(c.margin, MappingConfig{}.margin);
  EXPECT_DOUBLE_EQ(c.pass_margin, MappingConfig{}.pass_margin);
  EXPECT_LE(c.pass_margin, c.margin);
}

}  // namespace
}  // namespace tiago::mapping
