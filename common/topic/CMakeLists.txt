# tiago::topic — the logic of the tiago_topic tool (list, echo, hz): any
# topic of a project type, decoded with the generated type objects.
tiago_library(tiago_topic_lib ALIAS topic SOURCES topic_tool.cpp PUBLIC tiago::dds)
tiago_executable(tiago_topic SOURCES main.cpp LIBS tiago::topic)
