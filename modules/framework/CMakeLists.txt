# Blackboard, module declarations, ModuleManager, config parsing, timing.
add_library(eeball_framework STATIC Config.cpp ModuleManager.cpp)
target_include_directories(eeball_framework PUBLIC ${CMAKE_SOURCE_DIR}/modules ${TOMLPP_INCLUDE_DIR})
target_compile_definitions(eeball_framework PUBLIC TOML_HEADER_ONLY=0)
