# The topic types: fastddsgen runs at build time, once over all files (one
# run per file would race on the shared included files), into the build
# tree. Editing any .idl regenerates and rebuilds what uses it.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(TIAGO_IDL_FILES
  builtin_interfaces std_msgs geometry_msgs sensor_msgs nav_msgs rosgraph_msgs
  tiago_robot tiago_actions tiago_mission)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_paths "")
set(gen_sources "")
set(gen_outputs "")
foreach(name IN LISTS TIAGO_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND gen_sources ${gen_dir}/${name}${suffix}.cxx)
    list(APPEND gen_outputs ${gen_dir}/${name}${suffix}.cxx ${gen_dir}/${name}${suffix}.h)
  endforeach()
endforeach()

add_custom_command(
  OUTPUT ${gen_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  # -cs: a member named `header` of type Header is legal; -typeros2: register
  # types as pkg::msg::dds_::Name_; -typeobject: tiago_topic reads any type.
  COMMAND ${FASTDDSGEN} -cs -replace -typeobject -typeros2 -d ${gen_dir}
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths} > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  DEPENDS ${idl_paths}
  COMMENT "Generating C++ for the topic types (fastddsgen)"
  VERBATIM)

add_library(tiago_msgs STATIC ${gen_sources})
add_library(tiago::msgs ALIAS tiago_msgs)
target_include_directories(tiago_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${gen_dir}>)
target_link_libraries(tiago_msgs PUBLIC fastrtps fastcdr)
set_target_properties(tiago_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code: not ours to warn about.
target_compile_options(tiago_msgs PRIVATE -w)

# The same IDL in ROS 2's own shape (pkg::msg::dds_::Name_), in
# build/idl/ros2, for other vendors' IDL compilers: Cyclone DDS's idlc takes
# the names as written, where fastddsgen's -typeros2 renames them.
set(ros2_dir ${CMAKE_CURRENT_BINARY_DIR}/ros2)
set(ros2_idl "")
foreach(name IN LISTS TIAGO_IDL_FILES)
  list(APPEND ros2_idl ${ros2_dir}/${name}.idl)
endforeach()
add_custom_command(
  OUTPUT ${ros2_idl}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ros2_dir} "-DIDL=${idl_paths}" -P ${CMAKE_CURRENT_SOURCE_DIR}/ros2_shape.cmake
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_shape.cmake
  COMMENT "Writing the topic types in ROS 2's shape (build/idl/ros2)"
  VERBATIM)
add_custom_target(tiago_idl_ros2 ALL DEPENDS ${ros2_idl})
set(TIAGO_ROS2_IDL_DIR ${ros2_dir} PARENT_SCOPE)
set(TIAGO_ROS2_IDL ${ros2_idl} PARENT_SCOPE)
