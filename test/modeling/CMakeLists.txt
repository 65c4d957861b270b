add_executable(ball_model_test ball_model_test.cpp)
# eeball_infrastructure: the processes' robot_state_t decoding (eeball/processes/RobotOdometryInput.h)
target_link_libraries(ball_model_test PRIVATE eeball_modeling eeball_infrastructure eeball_messages)
target_compile_definitions(ball_model_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(c rolling outlier teleport timeout walk_towards turn_in_place rolling_to_stop stopped_stays odometry_restart
          robot_state_decode)
  add_test(NAME ball_model.${c} COMMAND ball_model_test ${c})
endforeach()
