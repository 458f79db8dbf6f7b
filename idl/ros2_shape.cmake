# Writes the project's IDL in ROS 2's own shape, for other vendors' IDL
# compilers (Cyclone DDS's idlc, rmw's generators): every struct
# pkg::msg::Name becomes pkg::msg::dds_::Name_, and every use of it too.
# fastddsgen's -typeros2 registers those names on the wire; a compiler that
# takes the names as written (idlc) needs them written so. Constants
# modules (Name_Constants) stay where they are, as in ROS 2.
#
# Usage: cmake -DOUT=DIR -DIDL="a.idl;b.idl" -P ros2_shape.cmake
# Our IDL has no braces inside a struct's body (sequences and arrays only),
# which is what lets a regular expression find each struct's end.
if(NOT OUT OR NOT IDL)
  message(FATAL_ERROR "ros2_shape.cmake: needs -DOUT=DIR and -DIDL=\"files\"")
endif()
file(MAKE_DIRECTORY "${OUT}")
foreach(in IN LISTS IDL)
  if(in STREQUAL "")
    continue()
  endif()
  file(READ "${in}" text)
  # Uses first, while the definitions still carry their own names.
  string(REGEX REPLACE "([A-Za-z_][A-Za-z0-9_]*)::msg::([A-Za-z_][A-Za-z0-9_]*)" "\\1::msg::dds_::\\2_" text "${text}")
  string(REGEX REPLACE "struct ([A-Za-z_][A-Za-z0-9_]*) {([^}]*)};" "module dds_ { struct \\1_ {\\2}; };" text "${text}")
  get_filename_component(name "${in}" NAME)
  file(WRITE "${OUT}/${name}"
       "// Generated from ${name} by idl/ros2_shape.cmake: the same types, in ROS 2's shape. Do not edit.\n${text}")
endforeach()
