# The localization process's modules: the ball model.
add_library(eeball_modeling STATIC BallModelProvider.cpp)
target_include_directories(eeball_modeling PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_link_libraries(eeball_modeling PUBLIC eeball_framework Eigen3::Eigen)
