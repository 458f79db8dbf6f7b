# tiago::eval — evaluation against the world file (ground truth). Never
# linked into a robot service.
add_library(tiago_eval STATIC world_raster.cpp mission_eval.cpp)
add_library(tiago::eval ALIAS tiago_eval)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(tiago_eval PUBLIC tiago::sim_world tiago::mapping PRIVATE ${OpenCV_LIBS})
target_include_directories(tiago_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
tiago_warnings(tiago_eval)

add_executable(tiago_map_iou map_iou_main.cpp)
target_link_libraries(tiago_map_iou PRIVATE tiago::eval tiago::mapping)
tiago_warnings(tiago_map_iou)

# The mission's judge, a process of its own beside the stack.
find_package(nlohmann_json 3 REQUIRED)
add_executable(tiago_evaluate evaluate_main.cpp)
target_link_libraries(tiago_evaluate PRIVATE tiago::eval tiago::dds nlohmann_json::nlohmann_json)
tiago_warnings(tiago_evaluate)

tiago_add_gtest(eval_unit_tests
  SOURCES world_raster_test.cpp mission_eval_test.cpp
  LIBS tiago::eval
  LABELS "unit;mapping" TIMEOUT 30)
target_compile_definitions(eval_unit_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The figures of a batch evaluation (deploy/evaluate.sh) from its run folders.
add_library(tiago_batch_summary_lib STATIC batch_summary.cpp)
add_library(tiago::batch_summary ALIAS tiago_batch_summary_lib)
target_include_directories(tiago_batch_summary_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(tiago_batch_summary_lib PUBLIC cxx_std_20)
target_link_libraries(tiago_batch_summary_lib PUBLIC nlohmann_json::nlohmann_json PRIVATE tiago::common fmt::fmt)
tiago_warnings(tiago_batch_summary_lib)

add_executable(tiago_batch_summary batch_summary_main.cpp)
target_link_libraries(tiago_batch_summary PRIVATE tiago::batch_summary tiago::common)
tiago_warnings(tiago_batch_summary)

tiago_add_gtest(batch_summary_tests
  SOURCES batch_summary_test.cpp
  LIBS tiago::batch_summary
  LABELS "unit;eval" TIMEOUT 30)

# Seeded kitchen variants (tiago_variants): world files derived from the
# stock kitchen at a level of difficulty.
add_library(tiago_variants_lib STATIC variants.cpp)
add_library(tiago::variants ALIAS tiago_variants_lib)
target_link_libraries(tiago_variants_lib PUBLIC tiago::sim_world tiago::robot PRIVATE yaml-cpp)
tiago_warnings(tiago_variants_lib)

add_executable(tiago_variants variants_main.cpp)
target_link_libraries(tiago_variants PRIVATE tiago::variants)
tiago_warnings(tiago_variants)

tiago_add_gtest(variants_tests
  SOURCES variants_test.cpp
  LIBS tiago::variants tiago::eval
  LABELS "unit;eval" TIMEOUT 120)
target_compile_definitions(variants_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
