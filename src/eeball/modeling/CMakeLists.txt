# The localization process's modules: the ball model.
eeball_module_library(modeling SOURCES BallModelProvider.cpp LINKS eeball_representations Eigen3::Eigen)
