// tiago_topic: list, echo and time the DDS topics of the stack (see
// topic_tool.hpp).
#include "common/topic/topic_tool.hpp"

int main(int argc, char** argv) { return tiago::topic::run(argc, argv); }
