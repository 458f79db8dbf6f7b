# Benchmark programs: each prints its figures as FIGURE lines (DESIGN.md).
add_executable(bench_dds bench_dds.cpp)
target_link_libraries(bench_dds PRIVATE tiago::dds tiago::test_support)
tiago_warnings(bench_dds)
