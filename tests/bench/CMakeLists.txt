# Benchmark programs: each prints its figures as FIGURE lines (DESIGN.md).
tiago_executable(bench_dds SOURCES bench_dds.cpp LIBS tiago::dds tiago::test_support)
tiago_executable(bench_simulator SOURCES bench_simulator.cpp LIBS tiago::dds tiago::test_support
  DEFINES TIAGO_SIM="$<TARGET_FILE:tiago_sim>" DEPENDS tiago_sim)
tiago_executable(bench_raycast SOURCES bench_raycast.cpp LIBS tiago::sim_world benchmark::benchmark SOURCE_DIR)
tiago_executable(bench_planning SOURCES bench_planning.cpp
  LIBS tiago::planning tiago::mapping tiago::eval tiago::common SOURCE_DIR)
tiago_executable(bench_mapping SOURCES bench_mapping.cpp
  LIBS tiago::mapping tiago::planning tiago::eval tiago::sim_world benchmark::benchmark SOURCE_DIR)
tiago_executable(bench_ik SOURCES bench_ik.cpp LIBS tiago::manipulation tiago::common)
tiago_executable(bench_arm_motion SOURCES bench_arm_motion.cpp LIBS tiago::manipulation tiago::sim_world SOURCE_DIR)
# The whole stock mission, as a user runs it, and what it costs.
find_package(nlohmann_json 3 REQUIRED)
tiago_executable(bench_mission SOURCES bench_mission.cpp LIBS tiago::test_support nlohmann_json::nlohmann_json
  SOURCE_DIR BUILD_DIR DEPENDS ${tiago_stack})
