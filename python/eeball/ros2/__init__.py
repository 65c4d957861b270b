"""ROS 2 beside eeball, without a ROS installation: the message definitions and their CDR bytes
(schemas, cdr), the Fast DDS peer that moves those bytes over DDS (pipe: build/bin/ros2_cdr_pipe),
the simulator as a ROS 2 robot (sim_robot), MCAP bags (bag: write, play_bag: play,
evaluate_bag: evaluate). The C++ bridge build/bin/ros2_bridge is the one place that decodes what
comes in; docs/ros2.md describes the whole path."""
