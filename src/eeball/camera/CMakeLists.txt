# The camera process: image_t from a V4L2 device (the NAO V6 cameras), a folder of frames or a
# video file (docs/camera.md). eeball_camera holds everything but main(), so that the tests run
# the V4L2 handling against a fake device and the process's parts on an in-process LCM (memq://).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)  # videoio: --video
add_library(eeball_camera STATIC V4l2Device.cpp V4l2Capture.cpp CameraConfig.cpp FrameSources.cpp
            CameraOptions.cpp CameraConfigSet.cpp CameraStats.cpp ImageFields.cpp FramePublisher.cpp
            FrameAcks.cpp StatePose.cpp DeviceRun.cpp RecordedRun.cpp)
target_include_directories(eeball_camera PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(eeball_camera PUBLIC eeball_framework eeball_kinematics eeball_image eeball_infrastructure eeball_commandline
                                           eeball_messages lcm ${OpenCV_LIBS})

eeball_binary(camera SOURCES camera.cpp LINKS eeball_camera)
