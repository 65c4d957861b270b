# The plain structs modules exchange through the blackboard (header-only).
add_library(eeball_representations INTERFACE)
target_link_libraries(eeball_representations INTERFACE Eigen3::Eigen opencv_core)
eeball_export(eeball_representations representations)
