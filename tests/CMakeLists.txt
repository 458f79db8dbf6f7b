# Support code for tests that start processes.
tiago_library(tiago_test_support ALIAS test_support SOURCES support/process.cpp PUBLIC tiago::common)

# The remote side of the DDS integration tests.
tiago_executable(tiago_dds_peer SOURCES integration/dds_peer.cpp LIBS tiago::dds)

tiago_add_gtest(dds_integration_tests
  SOURCES integration/dds_process_test.cpp
  LIBS tiago::dds tiago::test_support
  LABELS "integration;common" TIMEOUT 60 SOURCE_DIR
  DEFINES TIAGO_DDS_PEER="$<TARGET_FILE:tiago_dds_peer>" DEPENDS tiago_dds_peer)

add_subdirectory(eval)

# tiago_topic (common/topic) against real processes.
tiago_add_gtest(topic_tool_tests
  SOURCES integration/topic_tool_test.cpp
  LIBS tiago::topic tiago::dds tiago::test_support
  LABELS "integration;common" TIMEOUT 60
  DEFINES TIAGO_DDS_PEER="$<TARGET_FILE:tiago_dds_peer>" TIAGO_TOPIC="$<TARGET_FILE:tiago_topic>"
  DEPENDS tiago_dds_peer tiago_topic)

# Another DDS vendor: Cyclone DDS's idlc compiles the IDL in ROS 2's shape
# (idl/ros2_shape.cmake) into C, and a Cyclone program reads the
# simulator's scans and drives its base over the udp profile.
enable_language(C)
find_package(CycloneDDS CONFIG REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)  # cyclonedds-tools
set(cyclone_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
set(cyclone_sources "")
foreach(idl IN LISTS TIAGO_ROS2_IDL)
  get_filename_component(name ${idl} NAME_WE)
  list(APPEND cyclone_sources ${cyclone_dir}/${name}.c)
  add_custom_command(
    OUTPUT ${cyclone_dir}/${name}.c ${cyclone_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_dir}
    # -f case-sensitive: `Header header;` is legal IDL, which idlc refuses
    # by default; -x final: what fastddsgen makes of a struct.
    COMMAND ${CYCLONE_IDLC} -f case-sensitive -x final -I ${TIAGO_ROS2_IDL_DIR} -o ${cyclone_dir} ${idl}
    DEPENDS ${TIAGO_ROS2_IDL} tiago_idl_ros2
    COMMENT "Compiling ${name}.idl for Cyclone DDS (idlc)"
    VERBATIM)
endforeach()
add_library(tiago_cyclone_msgs STATIC ${cyclone_sources})
target_include_directories(tiago_cyclone_msgs SYSTEM PUBLIC ${cyclone_dir})
target_link_libraries(tiago_cyclone_msgs PUBLIC CycloneDDS::ddsc)
target_compile_options(tiago_cyclone_msgs PRIVATE -w)
tiago_executable(tiago_cyclone_peer SOURCES interop/cyclone_peer.cpp LIBS tiago_cyclone_msgs CLI11::CLI11)

tiago_add_gtest(interop_integration_tests
  SOURCES integration/interop_test.cpp
  LIBS tiago::dds tiago::test_support
  LABELS "integration;dds" TIMEOUT 120
  DEFINES TIAGO_SIM="$<TARGET_FILE:tiago_sim>" TIAGO_CYCLONE_PEER="$<TARGET_FILE:tiago_cyclone_peer>"
  TIAGO_TOPIC="$<TARGET_FILE:tiago_topic>"
  DEPENDS tiago_sim tiago_cyclone_peer tiago_topic)

# The simulator as a process, driven through DDS in lockstep.
tiago_add_gtest(sim_integration_tests
  SOURCES integration/sim_process_test.cpp
  LIBS tiago::dds tiago::test_support
  LABELS "integration;simulator" TIMEOUT 120
  DEFINES TIAGO_SIM="$<TARGET_FILE:tiago_sim>" DEPENDS tiago_sim)

# tiago_planning as a process, on a configuration space the test publishes.
tiago_add_gtest(planning_integration_tests
  SOURCES integration/planning_process_test.cpp
  LIBS tiago::dds tiago::test_support tiago::eval tiago::mapping
  LABELS "integration;planning" TIMEOUT 120 SOURCE_DIR
  DEFINES TIAGO_PLANNING="$<TARGET_FILE:tiago_planning>" DEPENDS tiago_planning)

# The services and tools a test of the whole stack starts.
set(tiago_stack tiago_sim tiago_mapping tiago_planning tiago_navigation tiago_perception tiago_manipulation tiago_bt
  tiago_evaluate)

# Benchmark programs (bench_mission starts the whole stack).
add_subdirectory(bench)

# tiago_navigation driving the simulated robot, with mapping and planning,
# each a process; the test is the client.
tiago_add_gtest(navigation_integration_tests
  SOURCES integration/navigation_sim_test.cpp
  LIBS tiago::dds tiago::test_support tiago::eval tiago::mapping yaml-cpp
  LABELS "integration;navigation" TIMEOUT 400 SOURCE_DIR BUILD_DIR
  DEPENDS tiago_sim tiago_mapping tiago_planning tiago_navigation)

# tiago_perception on the simulator's camera, both processes.
tiago_add_gtest(perception_integration_tests
  SOURCES integration/perception_sim_test.cpp
  LIBS tiago::dds tiago::test_support tiago::robot tiago::sim_world yaml-cpp
  LABELS "integration;perception" TIMEOUT 120 SOURCE_DIR
  DEFINES TIAGO_SIM="$<TARGET_FILE:tiago_sim>" TIAGO_PERCEPTION="$<TARGET_FILE:tiago_perception>"
  DEPENDS tiago_sim tiago_perception)

# tiago_manipulation with tiago_perception and tiago_sim, all processes.
tiago_add_gtest(manipulation_integration_tests
  SOURCES integration/manipulation_sim_test.cpp
  LIBS tiago::dds tiago::test_support tiago::sim_world yaml-cpp
  LABELS "integration;manipulation;perception" TIMEOUT 300 SOURCE_DIR BUILD_DIR
  DEPENDS tiago_sim tiago_perception tiago_manipulation)

# Each service started with bad input: exit 2, naming the file and the key.
tiago_add_gtest(bad_input_integration_tests
  SOURCES integration/bad_input_test.cpp
  LIBS tiago::test_support tiago::mapping
  LABELS "integration;common" TIMEOUT 120
  DEFINES TIAGO_SIM="$<TARGET_FILE:tiago_sim>" TIAGO_NAVIGATION="$<TARGET_FILE:tiago_navigation>"
  TIAGO_MAPPING="$<TARGET_FILE:tiago_mapping>"
  DEPENDS tiago_sim tiago_navigation tiago_mapping)

# deploy/compose.sh up and down.
tiago_add_gtest(compose_integration_tests
  SOURCES integration/compose_test.cpp
  LIBS tiago::dds tiago::test_support
  LABELS "integration;common" TIMEOUT 120 SOURCE_DIR BUILD_DIR
  DEPENDS ${tiago_stack})

# End to end: the mapping phase through deploy/compose.sh and tiago_route.
tiago_add_gtest(exploration_e2e_tests
  SOURCES e2e/exploration_test.cpp
  LIBS tiago::test_support tiago::eval tiago::mapping
  LABELS "e2e;mapping;planning;navigation" TIMEOUT 600 SOURCE_DIR BUILD_DIR
  DEFINES TIAGO_ROUTE="$<TARGET_FILE:tiago_route>"
  DEPENDS tiago_sim tiago_mapping tiago_planning tiago_navigation tiago_route)

# End to end: the whole mission through deploy/compose.sh mission, judged
# from ground truth by tiago_evaluate.
find_package(nlohmann_json 3 REQUIRED)
tiago_add_gtest(mission_e2e_tests
  SOURCES e2e/mission_test.cpp
  LIBS tiago::test_support tiago::eval tiago::mapping yaml-cpp nlohmann_json::nlohmann_json
  LABELS "e2e;mission" TIMEOUT 600 SOURCE_DIR BUILD_DIR
  DEPENDS ${tiago_stack})

# End to end: deploy/evaluate.sh on two seeds of level 1, two jobs at once,
# and the summary of its runs.
# The mission on two hosts (network namespaces joined by a veth pair) over
# UDP and through a discovery server. Needs root (CI runs as root) and
# nftables; elsewhere it says it is skipped (exit 77). The runs with 10 %
# of the datagrams lost are not in CI: in one, a manipulate request's
# status and result never reached the tree (docs/dds.md).
add_test(NAME Multihost.TheMissionAcrossTwoHostsOverUdpAndThroughADiscoveryServer
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/e2e/multihost.sh --configs "udp discovery_client"
                 --out ${PROJECT_BINARY_DIR}/multihost)
set_tests_properties(Multihost.TheMissionAcrossTwoHostsOverUdpAndThroughADiscoveryServer PROPERTIES
  LABELS "e2e;dds;multihost" TIMEOUT 1200 SKIP_RETURN_CODE 77 ENVIRONMENT "TIAGO_BUILD_DIR=${PROJECT_BINARY_DIR}")

tiago_add_gtest(evaluate_e2e_tests
  SOURCES e2e/evaluate_test.cpp
  LIBS tiago::test_support nlohmann_json::nlohmann_json
  LABELS "e2e;mission" TIMEOUT 900 SOURCE_DIR BUILD_DIR
  DEPENDS ${tiago_stack} tiago_variants tiago_batch_summary)
