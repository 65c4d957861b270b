# The ROS 2 bridge (label ros2): its decoding, transform tree and conversions without DDS, and
# (with both DDS implementations built) the bridge between Fast DDS peers and the LCM stack.
add_executable(ros2_test ros2_test.cpp)
target_link_libraries(ros2_test PRIVATE eeball_ros2)
foreach(c cdr tf_pose encodings bad_input)
  add_test(NAME ros2.${c} COMMAND ros2_test ${c})
endforeach()
add_test(NAME ros2.config COMMAND ros2_test config ${PROJECT_SOURCE_DIR})
set_tests_properties(ros2.cdr ros2.tf_pose ros2.encodings ros2.bad_input ros2.config PROPERTIES LABELS ros2)
