# The behaviour process's modules: the ball chaser.
eeball_module_library(behaviour SOURCES BallChaser.cpp LINKS eeball_representations Eigen3::Eigen)
