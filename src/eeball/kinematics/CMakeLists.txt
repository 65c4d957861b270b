# NAO V6 forward kinematics: torso and camera poses from the robot state, the state buffer that
# matches a state to an image's capture time, and the camera_matrix check.
add_library(eeball_kinematics STATIC NaoKinematics.cpp RobotStateBuffer.cpp CameraCalibrationFile.cpp RobotStateJson.cpp)
target_link_libraries(eeball_kinematics PUBLIC Eigen3::Eigen eeball_framework)
eeball_export(eeball_kinematics kinematics)

eeball_binary(camera_matrix SOURCES tools/camera_matrix.cpp LINKS eeball_kinematics eeball_commandline)
