# LCM in/out: image decoding and validation, colour conversion, the frame
# queue, and the telemetry messages.
add_library(eeball_infrastructure STATIC ImageReceiver.cpp TimingPublisher.cpp MessageConversion.cpp)
target_include_directories(eeball_infrastructure PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_link_libraries(eeball_infrastructure PUBLIC eeball_framework eeball_image_conversion spl_messages lcm ${OpenCV_LIBS} Eigen3::Eigen Threads::Threads)
