# tiago::eval — evaluation against the world file (ground truth). Never
# linked into a robot service.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
tiago_library(tiago_eval ALIAS eval
  SOURCES world_raster.cpp mission_eval.cpp
  PUBLIC tiago::sim_world tiago::mapping
  PRIVATE ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

tiago_executable(tiago_map_iou SOURCES map_iou_main.cpp LIBS tiago::eval tiago::mapping)

# The mission's judge, a process of its own beside the stack.
find_package(nlohmann_json 3 REQUIRED)
tiago_executable(tiago_evaluate SOURCES evaluate_main.cpp LIBS tiago::eval tiago::dds nlohmann_json::nlohmann_json)

tiago_add_gtest(eval_unit_tests
  SOURCES world_raster_test.cpp mission_eval_test.cpp
  LIBS tiago::eval
  LABELS "unit;mapping" TIMEOUT 30 SOURCE_DIR)

# The figures of a batch evaluation (deploy/evaluate.sh) from its run folders.
tiago_library(tiago_batch_summary_lib ALIAS batch_summary
  SOURCES batch_summary.cpp
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE tiago::common fmt::fmt)
tiago_executable(tiago_batch_summary SOURCES batch_summary_main.cpp LIBS tiago::batch_summary tiago::common)

tiago_add_gtest(batch_summary_tests
  SOURCES batch_summary_test.cpp
  LIBS tiago::batch_summary
  LABELS "unit;eval" TIMEOUT 30)

# Seeded kitchen variants (tiago_variants): world files derived from the
# stock kitchen at a level of difficulty.
tiago_library(tiago_variants_lib ALIAS variants
  SOURCES variants.cpp
  PUBLIC tiago::sim_world tiago::robot
  PRIVATE yaml-cpp)
tiago_executable(tiago_variants SOURCES variants_main.cpp LIBS tiago::variants)

tiago_add_gtest(variants_tests
  SOURCES variants_test.cpp
  LIBS tiago::variants tiago::eval
  LABELS "unit;eval" TIMEOUT 120 SOURCE_DIR)
