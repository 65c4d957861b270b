# The behaviour process's modules.
add_library(eeball_behaviour STATIC BallChaser.cpp)
target_include_directories(eeball_behaviour PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_link_libraries(eeball_behaviour PUBLIC eeball_framework Eigen3::Eigen)
