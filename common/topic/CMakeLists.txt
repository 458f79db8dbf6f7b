# tiago::topic — the logic of the tiago_topic tool (list, echo, hz): any
# topic of a project type, decoded with the generated type objects
# (cdr.cpp), found by discovery (discovery.cpp), the commands (topic_tool.cpp).
tiago_library(tiago_topic_lib ALIAS topic SOURCES cdr.cpp discovery.cpp topic_tool.cpp PUBLIC tiago::dds)
tiago_executable(tiago_topic SOURCES main.cpp LIBS tiago::topic)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(topic_unit_tests
    SOURCES test/cdr_test.cpp test/topic_tool_test.cpp
    LIBS tiago::topic
    LABELS "unit;common" TIMEOUT 60)
endif()
