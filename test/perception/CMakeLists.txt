# Perception tests: plain executables, non-zero exit on failure.
add_executable(perception_geometry_test geometry_test.cpp)
target_link_libraries(perception_geometry_test PRIVATE eeball_perception_core)
foreach(c round_trip radius column_radius horizon invalid)
  add_test(NAME perception.geometry.${c} COMMAND perception_geometry_test ${c})
endforeach()

add_executable(perception_candidates_test candidates_test.cpp)
target_link_libraries(perception_candidates_test PRIVATE eeball_perception_core)
foreach(c balls empty boundary prediction cap scan_lines_reference nv12)
  add_test(NAME perception.candidates.${c} COMMAND perception_candidates_test ${c})
endforeach()

add_executable(perception_patches_test patches_test.cpp)
target_link_libraries(perception_patches_test PRIVATE eeball_perception_core)
foreach(c conversion inside borders nv12)
  add_test(NAME perception.patches.${c} COMMAND perception_patches_test ${c})
endforeach()

add_executable(perception_bad_pose_test bad_pose_test.cpp)
target_link_libraries(perception_bad_pose_test PRIVATE eeball_perception_core)
add_test(NAME perception.bad_pose COMMAND perception_bad_pose_test)

add_executable(perception_modules_test modules_test.cpp)
target_link_libraries(perception_modules_test PRIVATE eeball_perception eeball_framework)
target_compile_definitions(perception_modules_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
foreach(c defaults same_results config)
  add_test(NAME perception.modules.${c} COMMAND perception_modules_test ${c})
endforeach()

# EarlyExitBallDetector on hand-built candidates and patches from config/models/test_vectors.bin
add_executable(perception_detector_test detector/main.cpp detector/DetectorFixture.cpp detector/search_test.cpp
               detector/guards_test.cpp detector/parameters_test.cpp detector/batching_test.cpp)
target_link_libraries(perception_detector_test PRIVATE eeball_perception eeball_framework)
target_compile_definitions(perception_detector_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
foreach(c first_accept_ends_frame no_early_exit all_rejected no_candidates invalid_frame above_horizon thresholds
          batched_and_lazy mirror_check)
  add_test(NAME perception.detector.${c} COMMAND perception_detector_test ${c})
endforeach()

# CameraMatrixProvider: the pose from the robot state at the capture time, rejections
add_executable(perception_camera_matrix_test camera_matrix_provider_test.cpp)
target_link_libraries(perception_camera_matrix_test PRIVATE eeball_perception eeball_infrastructure eeball_kinematics
                                                            eeball_framework eeball_messages)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
target_compile_definitions(perception_camera_matrix_test PRIVATE TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
foreach(c interpolated missing_stale_invalid calibration with_image_receiver)
  add_test(NAME perception.camera_matrix.${c} COMMAND perception_camera_matrix_test ${c})
endforeach()

# the fast patch extraction (YUYV sampled straight into the patch, AVX2 where built) is byte for
# byte the former OpenCV path on random images and boxes at every side, inside and at the borders
add_test(NAME perception.patches.fast_equals_reference COMMAND frame_bench --check-patches)

# BallPredictionProvider (the ball model in the image) and the detector's threshold inside a prediction
add_executable(perception_prediction_test prediction_test.cpp)
target_link_libraries(perception_prediction_test PRIVATE eeball_perception eeball_framework)
target_compile_definitions(perception_prediction_test PRIVATE EEBALL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
foreach(c projection odometry invalid evidence detector_threshold)
  add_test(NAME perception.prediction.${c} COMMAND perception_prediction_test ${c})
endforeach()
