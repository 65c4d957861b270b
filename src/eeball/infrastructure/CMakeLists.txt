# LCM in/out: image decoding and validation (the ImageReceiver module), the frame
# queue, robot states off the wire (RobotStateReceiver), and the telemetry messages.
eeball_module_library(infrastructure
  SOURCES ImageReceiver.cpp TimingPublisher.cpp MessageConversion.cpp RobotStateReceiver.cpp
  LINKS eeball_representations eeball_image eeball_kinematics eeball_messages lcm ${OpenCV_LIBS} Eigen3::Eigen Threads::Threads)
