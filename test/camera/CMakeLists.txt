# The camera process: V4L2 against a fake device, the camera files, the folder and video sources,
# and a real device where the machine has one (skipped, exit code 77, where it has none).
add_executable(v4l2_capture_test v4l2_capture_test.cpp)
target_link_libraries(v4l2_capture_test PRIVATE eeball_camera)
foreach(c negotiation other_size unsupported nv12 controls buffer_cycle timestamps stall_reopen device_loss_reopen
          stop_during_backoff)
  add_test(NAME camera.v4l2.${c} COMMAND v4l2_capture_test ${c})
endforeach()

add_executable(camera_files_test camera_files_test.cpp)
target_link_libraries(camera_files_test PRIVATE eeball_camera)
target_compile_definitions(camera_files_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(c shipped_files scaling config_errors folder_sidecars frames_jsonl video)
  add_test(NAME camera.files.${c} COMMAND camera_files_test ${c})
endforeach()

add_executable(v4l2_device_test v4l2_device_test.cpp)
target_link_libraries(v4l2_device_test PRIVATE eeball_camera)
add_test(NAME camera.v4l2.real_device COMMAND v4l2_device_test)
set_tests_properties(camera.v4l2.real_device PROPERTIES SKIP_RETURN_CODE 77)

# the process's parts outside main(): options, camera files, image_t fields, summary, and frame ids,
# acknowledgements and poses from ROBOT_STATE on an in-process LCM (memq://)
add_executable(camera_process_test camera_process_test.cpp)
target_link_libraries(camera_process_test PRIVATE eeball_camera)
target_compile_definitions(camera_process_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(c options_sources options_ranges options_combinations config_set image_fields summary publisher_frame_ids acks
          state_pose)
  add_test(NAME camera.process.${c} COMMAND camera_process_test ${c})
endforeach()
