# tiago::topic — the logic of the tiago_topic tool (list, echo, hz): any
# topic of a project type, decoded with the generated type objects.
add_library(tiago_topic_lib STATIC topic_tool.cpp)
add_library(tiago::topic ALIAS tiago_topic_lib)
target_link_libraries(tiago_topic_lib PUBLIC tiago::dds)
tiago_warnings(tiago_topic_lib)

add_executable(tiago_topic main.cpp)
target_link_libraries(tiago_topic PRIVATE tiago::topic)
tiago_warnings(tiago_topic)
