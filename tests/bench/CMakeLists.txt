# Benchmark programs: each prints its figures as FIGURE lines (DESIGN.md).
add_executable(bench_dds bench_dds.cpp)
target_link_libraries(bench_dds PRIVATE tiago::dds tiago::test_support)
tiago_warnings(bench_dds)

add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE tiago::dds tiago::test_support)
target_compile_definitions(bench_simulator PRIVATE TIAGO_SIM="$<TARGET_FILE:tiago_sim>")
add_dependencies(bench_simulator tiago_sim)
tiago_warnings(bench_simulator)

add_executable(bench_raycast bench_raycast.cpp)
target_link_libraries(bench_raycast PRIVATE tiago::sim_world benchmark::benchmark)
target_compile_definitions(bench_raycast PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(bench_raycast)

add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE tiago::planning tiago::mapping tiago::eval tiago::common)
target_compile_definitions(bench_planning PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(bench_planning)

add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE tiago::mapping tiago::planning tiago::eval tiago::sim_world benchmark::benchmark)
target_compile_definitions(bench_mapping PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(bench_mapping)

add_executable(bench_ik bench_ik.cpp)
target_link_libraries(bench_ik PRIVATE tiago::manipulation tiago::common)
tiago_warnings(bench_ik)

add_executable(bench_arm_motion bench_arm_motion.cpp)
target_link_libraries(bench_arm_motion PRIVATE tiago::manipulation tiago::sim_world)
target_compile_definitions(bench_arm_motion PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(bench_arm_motion)
